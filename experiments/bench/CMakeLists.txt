solo_add_benchmark(loop_bench loop_bench.cpp)
target_link_libraries(loop_bench PRIVATE solo::wbc solo::sim)
