# wbc: the whole-body control (swing-foot trajectories and the small dense QP so far). Depends on robot, ocp.
function(solo_wbc_library name robot_library ocp_library)
  add_library(${name} ${ARGN}
    src/swing.cpp
    src/qp.cpp)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(${name} PUBLIC ${robot_library} ${ocp_library} PRIVATE solo_warnings)
endfunction()

solo_wbc_library(wbc solo::robot solo::ocp)
add_library(solo::wbc ALIAS wbc)

if(SOLO_BUILD_TESTS)  # the same sources with Eigen's allocation guard, for the no-malloc test
  solo_wbc_library(wbc_nomalloc robot_nomalloc ocp_nomalloc STATIC EXCLUDE_FROM_ALL)
endif()
