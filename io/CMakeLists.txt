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
