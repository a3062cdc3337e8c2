# sim: the Bullet simulation of the Solo-12 (a robot::RobotInterface) and the SUNDIALS centroidal plant.
# Depends on robot (and link: the board emulator speaks the wire protocol); Bullet and SUNDIALS kept private.
find_package(Bullet CONFIG REQUIRED CONFIGS BulletConfig-float64.cmake)
find_package(SUNDIALS 6.4 REQUIRED)

# Debian's BulletConfig-float64 exports bare library names and a relative include dir.
add_library(solo_bullet INTERFACE)
target_include_directories(solo_bullet SYSTEM INTERFACE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(solo_bullet INTERFACE BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)
target_link_directories(solo_bullet INTERFACE ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS})
target_compile_definitions(solo_bullet INTERFACE BT_USE_DOUBLE_PRECISION)

solo_add_layer(sim
  SOURCES src/bullet_simulation.cpp src/board_emulator.cpp src/centroidal_plant.cpp
  PUBLIC solo::robot solo::link
  PRIVATE solo_bullet SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared)

add_executable(solo12_board_emulator tools/board_emulator.cpp)
target_link_libraries(solo12_board_emulator PRIVATE sim solo::realtime solo_warnings solo_allocator)
