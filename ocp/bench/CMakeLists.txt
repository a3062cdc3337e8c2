solo_add_benchmark(ocp_bench ocp_bench.cpp)
target_link_libraries(ocp_bench PRIVATE solo::ocp solo::sim)
