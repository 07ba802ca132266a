# A user's project: finds an installed diskgrav and links its solvers (tests/install_consumer.sh).
cmake_minimum_required(VERSION 3.20)
project(diskgrav_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(diskgrav REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE diskgrav::solvers)
