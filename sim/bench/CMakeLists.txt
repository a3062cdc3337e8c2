solo_add_benchmark(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE solo::sim)
