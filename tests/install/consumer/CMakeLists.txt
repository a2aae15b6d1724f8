# A project outside wayguide's tree that uses an installed wayguide, as a lab's own code would.
cmake_minimum_required(VERSION 3.21)
project(wayguide_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(wayguide 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wayguide::core wayguide::io)
