# A researcher's own project that links the installed rcnav library.
cmake_minimum_required(VERSION 3.25)
project(rcnav_consumer LANGUAGES CXX)
find_package(rcnav CONFIG REQUIRED)
add_executable(rcnav_consumer main.cpp)
target_link_libraries(rcnav_consumer PRIVATE rcnav::engine)
