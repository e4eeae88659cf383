# A project outside stereocast that uses its installed CMake package.
cmake_minimum_required(VERSION 3.25)
project(stereocast_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(stereocast 0.1 REQUIRED)
add_executable(library_example ../../samples/library_example.cpp)
target_link_libraries(library_example PRIVATE stereocast::encoder stereocast::bitstream
                      stereocast::decoder)
