include(GoogleTest)

# One executable per test file: tests/<layer>/<unit>_test.cpp, linked to that layer's library.
function(solo_add_test file library)
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file})
  target_link_libraries(${name} PRIVATE GTest::gtest_main solo_warnings ${library})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB ROBOT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/robot/*_test.cpp)
list(FILTER ROBOT_TESTS EXCLUDE REGEX "no_malloc_test")
foreach(t ${ROBOT_TESTS})
  solo_add_test(${t} solo::robot)
endforeach()
solo_add_test(robot/no_malloc_test.cpp robot_nomalloc)
