# config: strict YAML configuration of plain structs (robot/config.hpp) and the tools' command line
# (robot/cli.hpp). Header-only; the bottom of every layer.
add_library(config INTERFACE)
add_library(solo::config ALIAS config)
target_include_directories(config INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(config INTERFACE Eigen3::Eigen yaml-cpp)
