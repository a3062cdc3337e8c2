include(GoogleTest)

# One executable per test file: tests/<layer>/<unit>_test.cpp → <layer>_<unit>_test, linked to that
# layer's library.
function(solo_add_test layer file)  # libraries follow
  get_filename_component(unit ${file} NAME_WE)
  set(name ${layer}_${unit})
  add_executable(${name} ${file})
  target_link_libraries(${name} PRIVATE GTest::gtest_main solo_warnings solo_allocator ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} TEST_PREFIX "${layer}." DISCOVERY_TIMEOUT 60)
endfunction()

function(solo_add_layer_tests layer)  # libraries follow
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  list(FILTER tests EXCLUDE REGEX "no_malloc_test")
  foreach(t ${tests})
    solo_add_test(${layer} ${t} ${ARGN})
  endforeach()
endfunction()

solo_add_layer_tests(robot solo::robot)
solo_add_test(robot robot/no_malloc_test.cpp robot_nomalloc)
solo_add_layer_tests(sim solo::sim)
solo_add_layer_tests(ocp solo::ocp solo::sim)  # sim: the CVODE plant for the closed-loop tests
solo_add_test(ocp ocp/no_malloc_test.cpp ocp_nomalloc)
solo_add_layer_tests(wbc solo::wbc)
solo_add_layer_tests(experiments solo::experiments)
target_compile_definitions(experiments_sweep_test PRIVATE SOLO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/experiments/data"
                           SOLO_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" SOLO_NOTEBOOKS_DIR="${CMAKE_SOURCE_DIR}/notebooks-export")
add_dependencies(experiments_sweep_test solo12_walk)
solo_add_test(wbc wbc/no_malloc_test.cpp wbc_nomalloc)

# The Slurm path for real: munge, slurmctld and slurmd on localhost, a job array submitted, waited for and
# merged (needs root; skipped otherwise).
add_test(NAME experiments.SlurmJobArray COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/test-slurm.sh ${CMAKE_BINARY_DIR})
set_tests_properties(experiments.SlurmJobArray PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

# valgrind's memcheck on a short walk: no use of uninitialised memory, no invalid access
add_test(NAME experiments.MemcheckOfAShortWalk COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/test-memcheck.sh ${CMAKE_BINARY_DIR})
set_tests_properties(experiments.MemcheckOfAShortWalk PROPERTIES TIMEOUT 600)

# every tool prints its usage and exits 0 on --help
foreach(tool solo12_walk solo12_experiment solo12_offline_trajectory solo12_model_summary solo12_run
             solo12_board_emulator)
  add_test(NAME tools.${tool}.Help COMMAND bash -c "out=$($<TARGET_FILE:${tool}> --help) && grep -q '^usage: ' <<< \"$out\"")
endforeach()

# a bad heap prefault is an error naming the value (before any planning)
add_test(NAME tools.solo12_offline_trajectory.RejectsABadPrefault
         COMMAND bash -c "out=$($<TARGET_FILE:solo12_offline_trajectory> --prefault-mb 12x 2>&1); test $? -eq 1 && grep -q \"^error: --prefault-mb '12x' is not a number\" <<< \"$out\" && ! grep -q planning <<< \"$out\" && out=$($<TARGET_FILE:solo12_offline_trajectory> --prefault-mb 2.5 2>&1); test $? -eq 1 && grep -q '^error: --prefault-mb 2.5: must be a whole number' <<< \"$out\"")

# Every tool that solves with Ipopt: Ipopt's task timers are ours (ocp/src/ipopt_timers.cpp), exported by
# the executable, where libipopt's calls bind; and (not in sanitizer builds) it allocates through tcmalloc
# (solo_allocator): the dynamic linker binds its malloc there
foreach(tool solo12_walk solo12_experiment solo12_offline_trajectory solo12_run)
  add_test(NAME tools.${tool}.ExportsIpoptsTaskTimers
           COMMAND bash -c "nm -D --defined-only $<TARGET_FILE:${tool}> | grep -q ' T _ZN5Ipopt7CpuTimeEv$'")
  if(NOT SOLO_SANITIZE)
    add_test(NAME tools.${tool}.AllocatesThroughTcmalloc
             COMMAND bash -c "LD_DEBUG=bindings $<TARGET_FILE:${tool}> --help 2>&1 >/dev/null | grep -q \"to [^ ]*libtcmalloc_minimal[^ ]* .*symbol \\`malloc'\"")
  endif()
endforeach()

# The CMake package: installed into a fresh prefix, an outside project built against it and run (not
# in a sanitizer build: the outside project does not link the sanitizers' runtime)
if(NOT SOLO_SANITIZE)
  add_test(NAME package.AnOutsideProjectBuildsAgainstTheInstalledPackage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(package.AnOutsideProjectBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 600)
endif()

# The Python bindings with pytest (Debian's python3-pytest), on the module of this build
if(SOLO_BUILD_PYTHON)
  add_test(NAME python.Pytest COMMAND ${SOLO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python.Pytest PROPERTIES ENVIRONMENT "PYTHONPATH=${SOLO_PYTHON_PATH};SOLO_TEST_SCRATCH=${CMAKE_BINARY_DIR}/test-scratch"
                       TIMEOUT 600)
endif()

# The 3-D replay page in headless Chromium (Debian's chromium; screenshots read with python3-pil)
add_test(NAME viewer.ReplayPageDrawsTheRobotAndScrubs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/replay_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_BINARY_DIR}/test-scratch/viewer)
set_tests_properties(viewer.ReplayPageDrawsTheRobotAndScrubs PROPERTIES TIMEOUT 600)

# Real-time runs over loopback: solo12_run against solo12_board_emulator, processes started and stopped
# by the test (pytest). Serial: a real-time test does not share the machine with another test.
foreach(case ten_second_real_time_walk_over_loopback five_percent_packet_loss the_board_damps_within_50_ms
             link_falls_silent fuzzed_packets_are_refused fuzz_at_both_ends)
  add_test(NAME realtime.${case}
           COMMAND /usr/bin/python3 -m pytest -q -s -p no:cacheprovider -k ${case} ${CMAKE_CURRENT_SOURCE_DIR}/realtime/loopback_test.py)
  set_tests_properties(realtime.${case} PROPERTIES RUN_SERIAL TRUE TIMEOUT 300
                       ENVIRONMENT "SOLO_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};SOLO_TEST_SCRATCH=${CMAKE_BINARY_DIR}/test-scratch/realtime")
endforeach()
