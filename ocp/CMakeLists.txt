# ocp: the centroidal OCP written once (formulation), its DDP transcription (penalty form) and our
# FDDP solver, the gait, reference and footstep planners, and the MPC around them. Depends on robot.
find_package(PkgConfig REQUIRED)
# Debian's Ipopt has no CMake config; pkg-config supplies -DHAVE_CSTDDEF (needed by IpSmartPtr.hpp).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# SuiteSparse's AMD (libsuitesparse-dev): the fill-reducing order of our sparse LDLT.
find_path(AMD_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)

solo_add_layer(ocp NOMALLOC
  SOURCES src/gait.cpp src/reference.cpp src/formulation.cpp src/ddp.cpp src/shooting.cpp src/mpc.cpp src/al_ddp.cpp
          src/centroidal_nlp.cpp src/ipopt_mpc.cpp src/offline.cpp src/sparse_ldlt.cpp src/ipopt_linear_solver.cpp
          src/ipopt_timers.cpp
  PUBLIC solo::robot
  PRIVATE PkgConfig::IPOPT ${AMD_LIBRARY})
foreach(target ocp ocp_nomalloc)
  if(TARGET ${target})
    target_include_directories(${target} PRIVATE ${AMD_INCLUDE_DIR})
    # Ipopt's task timers are ours (src/ipopt_timers.cpp), referenced by libipopt alone: every binary
    # linking this library pulls them in.
    target_link_options(${target} INTERFACE "LINKER:--undefined=_ZN5Ipopt7CpuTimeEv" "LINKER:--undefined=_ZN5Ipopt7SysTimeEv")
  endif()
endforeach()

add_executable(solo12_offline_trajectory tools/offline_trajectory.cpp)
target_link_libraries(solo12_offline_trajectory PRIVATE solo::ocp solo::realtime solo_warnings solo_allocator)
