# A project that embeds resotherm by add_subdirectory (tests/package).
cmake_minimum_required(VERSION 3.21)
project(parent LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(RESOTHERM_BUILD_APP OFF CACHE BOOL "")
add_subdirectory(${RESOTHERM_SOURCE} resotherm)
add_executable(parent_app main.cpp)
target_link_libraries(parent_app PRIVATE resotherm::calib resotherm::io)
