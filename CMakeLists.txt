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

# AddressSanitizer + UndefinedBehaviorSanitizer for every target of ours (scripts/test-sanitizers.sh):
# any UB report is fatal.
option(SOLO_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SOLO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only (third-party headers come in as SYSTEM).
add_library(solo_warnings INTERFACE)
target_compile_options(solo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The model file every layer reads (the dynamics library now, the Bullet simulation next).
set(SOLO_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/robot/models)

add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(ocp)
add_subdirectory(wbc)
add_subdirectory(experiments)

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
    target_link_libraries(${name} PRIVATE benchmark::benchmark solo_warnings)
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
