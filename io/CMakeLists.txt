# io/: the file layer every harness shares (diskgrav::io): HDF5 fields and attributes, atomic output
# (temporary name, fsync, rename) and the provenance every result file carries.

diskgrav_library(diskgrav_io io
  src/h5_file.cpp
  src/atomic_output.cpp
  src/temp_registry.cpp
  src/provenance.cpp
  ${DISKGRAV_BUILD_INFO_CPP}
)
add_dependencies(diskgrav_io diskgrav_build_info)
target_include_directories(diskgrav_io PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(diskgrav_io PUBLIC diskgrav_solvers nlohmann_json::nlohmann_json
                      PRIVATE ${HDF5_C_LIBRARIES} FFTW3::fftw3 fmt::fmt)

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(io_tests
    SOURCES tests/test_io.cpp tests/test_atomic_output.cpp
    LIBS diskgrav_io diskgrav_solvers)
endif()

# Fuzzing (docs/reliability.md "Fuzzing"): the density reader's fuzz target, replayed over its seed corpus
# and the regression inputs in every test build, and built for libFuzzer (clang, -fsanitize=fuzzer) by
# scripts/fuzz with DISKGRAV_FUZZ=ON. The target compiles the file layer's sources itself, so that the
# sanitizer covers them.
set(DISKGRAV_FUZZ_SOURCES fuzz/fuzz_density_reader.cpp src/h5_file.cpp src/atomic_output.cpp src/temp_registry.cpp
    ${PROJECT_SOURCE_DIR}/solvers/src/memory.cpp)
function(diskgrav_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE include ${PROJECT_SOURCE_DIR}/solvers/include ${HDF5_C_INCLUDE_DIRS}
                             ${HDF5_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE ${HDF5_C_LIBRARIES} fmt::fmt)
endfunction()
if(DISKGRAV_TESTS)
  diskgrav_fuzz_target(io_fuzz_replay fuzz/replay_main.cpp ${DISKGRAV_FUZZ_SOURCES})
  add_test(NAME io_fuzz_replay_density
           COMMAND io_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/density
                   ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/density)
  set_tests_properties(io_fuzz_replay_density PROPERTIES TIMEOUT 60)
endif()
option(DISKGRAV_FUZZ "Build the libFuzzer targets (clang only; scripts/fuzz)" OFF)
if(DISKGRAV_FUZZ)
  diskgrav_fuzz_target(fuzz_density_reader ${DISKGRAV_FUZZ_SOURCES})
  target_compile_options(fuzz_density_reader PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_density_reader PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
