# A project outside microcomp that uses its installed CMake package.
cmake_minimum_required(VERSION 3.25)
project(microcomp_consumer LANGUAGES CXX)
find_package(microcomp REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE microcomp::lumped microcomp::pipeline)
