# bench/: Google Benchmark executables (timings are measured here, never in unit tests).
add_executable(bench_cartesian bench_cartesian.cpp)
target_link_libraries(bench_cartesian PRIVATE diskgrav_solvers benchmark::benchmark)
# One SPH step on the paper's disk (issue 4 "Speed": particle updates per second).
add_executable(bench_sph bench_sph.cpp)
target_link_libraries(bench_sph PRIVATE diskgrav_sph benchmark::benchmark)
