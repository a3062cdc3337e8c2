solo_add_benchmark(robot_bench robot_bench.cpp)
target_link_libraries(robot_bench PRIVATE solo::robot)
