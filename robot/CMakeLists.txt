# robot: the Solo-12 model (URDF → immutable Model) and our rigid-body algorithms.
# The bottom layer: depends on Eigen and urdfdom only (and POSIX sockets and threads for the network link).
find_package(Threads REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # urdfdom's XML parser, for error locations

function(solo_robot_library name)
  add_library(${name} ${ARGN}
    src/spatial.cpp
    src/model.cpp
    src/kinematics.cpp
    src/dynamics.cpp
    src/centroidal.cpp
    src/configuration.cpp
    src/solo12.cpp
    src/statics.cpp
    src/interface.cpp
    src/estimator.cpp
    src/wire.cpp
    src/udp.cpp
    src/udp_robot.cpp
    src/realtime.cpp)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name}
    PUBLIC Eigen3::Eigen yaml-cpp Threads::Threads
    PRIVATE urdfdom::urdfdom_model ${console_bridge_LIBRARIES} PkgConfig::TINYXML $<BUILD_INTERFACE:solo_warnings>)
  target_compile_definitions(${name} PRIVATE SOLO_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}"
                                             SOLO_INSTALL_DATA_DIR="${SOLO_INSTALL_DATA_DIR}")
endfunction()

solo_robot_library(robot)
add_library(solo::robot ALIAS robot)

# The same sources with Eigen's run-time allocation guard compiled in, for the no-malloc test.
if(SOLO_BUILD_TESTS)
  solo_robot_library(robot_nomalloc STATIC EXCLUDE_FROM_ALL)
  # The guard is an eigen_assert, compiled out by NDEBUG: keep the asserts on (and Eigen's bounds checks).
  target_compile_definitions(robot_nomalloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(robot_nomalloc PUBLIC -UNDEBUG)
endif()

add_executable(solo12_model_summary tools/model_summary.cpp)
target_link_libraries(solo12_model_summary PRIVATE robot solo_warnings solo_allocator)
