# A tiny downstream project: consumes an installed quadlab through find_package.
cmake_minimum_required(VERSION 3.25)
project(quadlab_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(quadlab 0.1 CONFIG REQUIRED)
add_executable(downstream main.cc)
target_link_libraries(downstream PRIVATE quadlab::quadlab)
