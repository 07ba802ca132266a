# sph/: 2D thin-disk SPH coupled to any GravitySolver (diskgrav::sph), run by `diskgrav sph` (app/).

# The default scene is compiled in from scenes/default.toml (one source of truth for its keys).
set(default_scene ${PROJECT_SOURCE_DIR}/scenes/default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_scene})
file(READ ${default_scene} DISKGRAV_DEFAULT_SCENE)
configure_file(src/default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

diskgrav_library(diskgrav_sph sph
  src/particles.cpp
  src/neighbours.cpp
  src/hydro.cpp
  src/gravity_coupling.cpp
  src/integrator.cpp
  src/boundary_rings.cpp
  src/phase_timers.cpp
  src/scene.cpp
  src/initial_conditions.cpp
  src/glass.cpp
  src/diagnostics.cpp
  src/snapshot.cpp
  src/simulation.cpp
  src/time_series.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
)
target_link_libraries(diskgrav_sph PUBLIC diskgrav_solvers diskgrav_io nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
                      PRIVATE fmt::fmt)
if(TARGET tomlplusplus::tomlplusplus)
  target_link_libraries(diskgrav_sph PRIVATE tomlplusplus::tomlplusplus)
endif()

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(sph_tests
    SOURCES tests/test_kernel.cpp tests/test_scene.cpp tests/test_sod.cpp tests/test_gravity_coupling.cpp
            tests/test_disk.cpp tests/test_glass.cpp tests/test_hydro_forces.cpp tests/test_diagnostics.cpp
            tests/test_nan_guard.cpp
    LIBS diskgrav_sph diskgrav_validation)
  add_test(NAME sph_wave_growth
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/wave_growth.py $<TARGET_FILE:diskgrav>
                   ${PROJECT_SOURCE_DIR}/scenes ${PROJECT_SOURCE_DIR}/scripts)
  set_tests_properties(sph_wave_growth PROPERTIES TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=2")
endif()
if(DISKGRAV_TESTS)
  target_compile_definitions(sph_tests PRIVATE DISKGRAV_SCENES="${PROJECT_SOURCE_DIR}/scenes")
endif()

# Fuzzing the scene reader (sph/fuzz/): the target replayed over its seed corpus (scenes/*.toml, some
# with --set items; make_corpus.py) and the regression inputs in every test build, and built for
# libFuzzer (clang-14, -fsanitize=fuzzer,address,undefined) with DISKGRAV_FUZZ=ON. The libFuzzer build
# compiles the scene sources itself, so that the fuzzer's coverage and the sanitizers reach them:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DDISKGRAV_FUZZ=ON
#   cmake --build build-fuzz --target fuzz_scene_reader
#   build-fuzz/sph/fuzz_scene_reader -max_total_time=60 NEW_CORPUS sph/fuzz/corpus/scene
if(DISKGRAV_TESTS)
  add_executable(sph_fuzz_replay ${PROJECT_SOURCE_DIR}/io/fuzz/replay_main.cpp fuzz/fuzz_scene_reader.cpp)
  target_link_libraries(sph_fuzz_replay PRIVATE diskgrav_sph)
  add_test(NAME sph_fuzz_replay_scene
           COMMAND sph_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/scene
                   ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/scene)
  set_tests_properties(sph_fuzz_replay_scene PROPERTIES TIMEOUT 60)
endif()
if(DISKGRAV_FUZZ)
  add_executable(fuzz_scene_reader fuzz/fuzz_scene_reader.cpp src/scene.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
  target_link_libraries(fuzz_scene_reader PRIVATE diskgrav_sph fmt::fmt)
  if(TARGET tomlplusplus::tomlplusplus)
    target_link_libraries(fuzz_scene_reader PRIVATE tomlplusplus::tomlplusplus)
  endif()
  target_compile_options(fuzz_scene_reader PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_scene_reader PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
