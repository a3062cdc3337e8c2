solo_add_benchmark(ocp_bench ocp_bench.cpp)
target_link_libraries(ocp_bench PRIVATE solo::ocp solo::sim)
target_include_directories(ocp_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support/centroidal_loop.hpp
target_include_directories(ocp_bench PRIVATE /usr/include/mumps_seq)  # MUMPS beside ours (Ipopt's dependency)
target_link_libraries(ocp_bench PRIVATE dmumps_seq)
