# A program outside the tree that uses the installed Linework package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/where/linework/went
cmake_minimum_required(VERSION 3.25)
project(linework_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(linework 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE linework::linework)
