# A downstream robot project that only classifies: find_package(cbostm) and the components it
# uses (the one-frame API and the frame reader), not the map, the simulator or the peers.
cmake_minimum_required(VERSION 3.20)
project(cbostm_consumer LANGUAGES CXX)
find_package(cbostm 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cbostm::inspect cbostm::io)
