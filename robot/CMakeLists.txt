# robot: the Solo-12 model (URDF → immutable Model), our rigid-body algorithms, the estimator, statics and
# the RobotInterface. Beside it, in their own folders and targets: config/ (strict YAML configs and the
# command line, below everything), link/ (the wire protocol and the UDP link to a board) and realtime/
# (memory locking, real-time scheduling, absolute sleeps).
find_package(Threads REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # urdfdom's XML parser, for error locations

add_subdirectory(config)

solo_add_layer(robot NOMALLOC
  SOURCES src/spatial.cpp src/model.cpp src/kinematics.cpp src/dynamics.cpp src/centroidal.cpp src/configuration.cpp
          src/solo12.cpp src/statics.cpp src/interface.cpp src/estimator.cpp
  PUBLIC Eigen3::Eigen solo::config
  PRIVATE urdfdom::urdfdom_model ${console_bridge_LIBRARIES} PkgConfig::TINYXML ${CMAKE_DL_LIBS})
# The data (URDF, configs): share/solo12 beside an installed binary's bin/, else the source tree while it
# exists (robot::solo12::dataDirectory(), which locates its own binary with dladdr).
foreach(target robot robot_nomalloc)
  if(TARGET ${target})
    target_compile_definitions(${target} PRIVATE SOLO_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}"
                                                 SOLO_INSTALL_DATA_DIR="${SOLO_INSTALL_DATA_DIR}"
                                                 SOLO_INSTALL_RELATIVE_DATA_DIR="${SOLO_INSTALL_RELATIVE_DATA_DIR}")
  endif()
endforeach()

add_subdirectory(link)
add_subdirectory(realtime)

add_executable(solo12_model_summary tools/model_summary.cpp)
target_link_libraries(solo12_model_summary PRIVATE robot solo_warnings solo_allocator)
