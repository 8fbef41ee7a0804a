# A downstream robot project: all it needs is find_package(cbostm) and cbostm::cbostm.
cmake_minimum_required(VERSION 3.20)
project(cbostm_consumer LANGUAGES CXX)
find_package(cbostm 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cbostm::cbostm)
