# A user's project, written as a user writes it: only the CXX language, no C++ standard set (the
# package's targets require C++20 themselves); finds an installed diskgrav and links its solvers, its
# file layer and, where it was built, its MPI layer (app/tests/install_consumer.sh).
cmake_minimum_required(VERSION 3.20)
project(diskgrav_consumer CXX)
find_package(diskgrav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE diskgrav::solvers diskgrav::io)
if(TARGET diskgrav::mpi)
  target_link_libraries(consumer PRIVATE diskgrav::mpi)
  target_compile_definitions(consumer PRIVATE CONSUMER_HAS_MPI)
endif()
