# A project outside mvr's tree that uses an installed mvr (tests/install runs it): find_package
# must find every target and dependency, and a frame must render.
cmake_minimum_required(VERSION 3.25)
project(mvr_consumer LANGUAGES CXX)

find_package(mvr CONFIG REQUIRED)
add_executable(mvr_consumer main.cpp)
target_link_libraries(mvr_consumer PRIVATE mvr::render)
