# bench/: Google Benchmark executables (timings are measured here, never in unit tests).
add_library(diskgrav_bench_support STATIC bench_support.cpp)
target_link_libraries(diskgrav_bench_support PUBLIC diskgrav_solvers diskgrav_io diskgrav_validation benchmark::benchmark)
foreach(name bench_cartesian bench_cylindrical bench_polar)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE diskgrav_bench_support)
endforeach()
# The C++ equivalent of one Python solve(sigma, out=phi): load, solve, copy out (python/bench_python.py).
add_executable(bench_python_equivalent bench_python_equivalent.cpp)
target_link_libraries(bench_python_equivalent PRIVATE diskgrav_bench_support)
# One SPH step on the paper's disk (issue 4 "Speed": particle updates per second).
add_executable(bench_sph bench_sph.cpp)
target_link_libraries(bench_sph PRIVATE diskgrav_sph benchmark::benchmark)
if(DISKGRAV_TESTS)
  add_subdirectory(tests)  # the perf-check comparison on recorded JSON (bench/tests/CMakeLists.txt)
endif()
