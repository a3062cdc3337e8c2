# An example project outside this repository, on the installed package (tests/package/run.sh builds and
# runs it): find the package, link a target, point the program at the package's data.
cmake_minimum_required(VERSION 3.20)
project(solo12_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(solo12 0.1 REQUIRED)
add_executable(main main.cpp)
target_link_libraries(main PRIVATE solo::experiments)
target_compile_definitions(main PRIVATE SOLO12_DATA_DIR="${solo12_DATA_DIR}")
