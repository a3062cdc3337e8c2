# ocp: the centroidal OCP written once (formulation), its DDP transcription (penalty form) and our
# FDDP solver, the gait, reference and footstep planners, and the MPC around them. Depends on robot.
find_package(PkgConfig REQUIRED)
# Debian's Ipopt has no CMake config; pkg-config supplies -DHAVE_CSTDDEF (needed by IpSmartPtr.hpp).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# SuiteSparse's AMD (libsuitesparse-dev): the fill-reducing order of our sparse LDLT.
find_path(AMD_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)

function(solo_ocp_library name robot_library)
  add_library(${name} ${ARGN}
    src/gait.cpp
    src/reference.cpp
    src/formulation.cpp
    src/ddp.cpp
    src/shooting.cpp
    src/mpc.cpp
    src/centroidal_nlp.cpp
    src/ipopt_mpc.cpp
    src/offline.cpp
    src/sparse_ldlt.cpp
    src/ipopt_linear_solver.cpp
    src/ipopt_timers.cpp)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(${name} PRIVATE ${AMD_INCLUDE_DIR})
  target_link_libraries(${name} PUBLIC ${robot_library} PRIVATE PkgConfig::IPOPT ${AMD_LIBRARY} $<BUILD_INTERFACE:solo_warnings>)
  target_compile_definitions(${name} PUBLIC $<BUILD_INTERFACE:SOLO_OCP_CONFIGS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/configs">)
  # Ipopt's task timers are ours (src/ipopt_timers.cpp), referenced by libipopt alone: every binary
  # linking this library pulls them in.
  target_link_options(${name} INTERFACE "LINKER:--undefined=_ZN5Ipopt7CpuTimeEv" "LINKER:--undefined=_ZN5Ipopt7SysTimeEv")
endfunction()

solo_ocp_library(ocp solo::robot)
add_library(solo::ocp ALIAS ocp)

if(SOLO_BUILD_TESTS)  # the same sources with Eigen's allocation guard, for the no-malloc test
  solo_ocp_library(ocp_nomalloc robot_nomalloc STATIC EXCLUDE_FROM_ALL)
endif()

add_executable(solo12_offline_trajectory tools/offline_trajectory.cpp)
target_link_libraries(solo12_offline_trajectory PRIVATE solo::ocp solo_warnings solo_allocator)
