# ocp: the centroidal OCP written once (formulation), its DDP transcription (penalty form) and our
# FDDP solver, the gait, reference and footstep planners, and the MPC around them. Depends on robot.
add_library(ocp
  src/gait.cpp
  src/reference.cpp
  src/formulation.cpp
  src/ddp.cpp
  src/shooting.cpp
  src/mpc.cpp)
add_library(solo::ocp ALIAS ocp)
target_include_directories(ocp PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ocp PUBLIC solo::robot PRIVATE solo_warnings)
