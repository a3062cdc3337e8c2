solo_add_benchmark(ocp_bench ocp_bench.cpp)
target_link_libraries(ocp_bench PRIVATE solo::ocp solo::sim)
target_include_directories(ocp_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support/centroidal_loop.hpp
