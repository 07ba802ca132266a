# bench/: Google Benchmark executables (timings are measured here, never in unit tests).
add_executable(bench_cartesian bench_cartesian.cpp)
target_link_libraries(bench_cartesian PRIVATE diskgrav_solvers benchmark::benchmark)
