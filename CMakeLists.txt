cmake_minimum_required(VERSION 3.20)
project(solo12_control VERSION 0.1.0 LANGUAGES CXX)

# Release unless asked otherwise: the benchmarks and the closed loop are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SOLO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SOLO_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(SOLO_BUILD_PYTHON "Build the Python bindings (pybind11)" ON)
# The libraries are static and linked into the Python module too: position-independent code.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# No fused multiply-add in our code: a multiply and an add round apart on every machine. aarch64's
# compilers fuse them by default (the Raspberry Pi 4 of the paper); x86-64 without -mfma has no FMA, so
# this changes nothing here. (An Eigen template instantiated in several of our files is one symbol at
# link time: the flag holds for all of them, or the linker's choice decides.)
add_compile_options(-ffp-contract=off)

# AddressSanitizer + UndefinedBehaviorSanitizer for every target of ours (scripts/test-sanitizers.sh):
# any UB report is fatal.
option(SOLO_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SOLO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Our executables allocate through tcmalloc (Debian's libtcmalloc-minimal4): Ipopt allocates and frees its
# vectors on every iteration, and with tcmalloc's per-thread caches an MPC update is 1.08–1.12× faster
# than with glibc's malloc. Linked by the executables alone (target solo_allocator): not into the Python
# module (an allocator cannot be loaded into a running process) nor into sanitizer builds (ASan has its own).
add_library(solo_allocator INTERFACE)
if(NOT SOLO_SANITIZE)
  find_library(SOLO_TCMALLOC NAMES tcmalloc_minimal libtcmalloc_minimal.so.4 REQUIRED)
  target_link_libraries(solo_allocator INTERFACE "-Wl,--push-state,--no-as-needed" ${SOLO_TCMALLOC} "-Wl,--pop-state")
endif()

# Warnings for our own targets only (third-party headers come in as SYSTEM).
add_library(solo_warnings INTERFACE)
target_compile_options(solo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The data (the URDF, the configs): an installed tool reads share/solo12 beside its bin/, a build-tree one
# the source tree (robot::solo12::dataDirectory()).
include(GNUInstallDirs)
set(SOLO_INSTALL_DATA_DIR ${CMAKE_INSTALL_FULL_DATADIR}/solo12)
file(RELATIVE_PATH SOLO_INSTALL_RELATIVE_DATA_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${SOLO_INSTALL_DATA_DIR})

include(cmake/SoloLayer.cmake)

add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(ocp)
add_subdirectory(wbc)
add_subdirectory(experiments)
if(SOLO_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# `cmake --install build --prefix P`: the libraries, headers, tools and data, and P/lib/cmake/solo12 with
# the exported targets solo::config, solo::robot, solo::link, solo::realtime, solo::sim, solo::ocp,
# solo::wbc, solo::experiments.
install(TARGETS config robot link realtime sim ocp wbc experiments solo_bullet EXPORT solo12Targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS solo12_walk solo12_experiment solo12_offline_trajectory solo12_model_summary solo12_run
                solo12_board_emulator
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer robot robot/config robot/link robot/realtime sim ocp wbc experiments)
  install(DIRECTORY ${layer}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${layer}/configs DESTINATION ${CMAKE_INSTALL_DATADIR}/solo12/${layer} OPTIONAL)
endforeach()
install(DIRECTORY robot/models DESTINATION ${CMAKE_INSTALL_DATADIR}/solo12/robot)
install(EXPORT solo12Targets NAMESPACE solo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/solo12)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/solo12Config.cmake.in ${CMAKE_BINARY_DIR}/solo12Config.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/solo12
                              PATH_VARS SOLO_INSTALL_DATA_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/solo12ConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/solo12Config.cmake ${CMAKE_BINARY_DIR}/solo12ConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/solo12)

if(SOLO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SOLO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # `cmake --build build --target bench` runs every benchmark and writes build/bench/*.json.
  add_custom_target(bench)
  function(solo_add_benchmark name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE benchmark::benchmark solo_warnings solo_allocator)
    add_custom_target(run_${name}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/bench
      COMMAND $<TARGET_FILE:${name}> --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
              --benchmark_out=${CMAKE_BINARY_DIR}/bench/${name}.json --benchmark_out_format=json
      DEPENDS ${name} USES_TERMINAL)
    add_dependencies(bench run_${name})
  endfunction()
  add_subdirectory(robot/bench)
  add_subdirectory(sim/bench)
  add_subdirectory(ocp/bench)
  add_subdirectory(wbc/bench)
  add_subdirectory(experiments/bench)
endif()
