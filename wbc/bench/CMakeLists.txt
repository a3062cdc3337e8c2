solo_add_benchmark(wbc_bench wbc_bench.cpp)
target_link_libraries(wbc_bench PRIVATE solo::wbc)
