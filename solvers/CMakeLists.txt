# solvers/: grids, the GravitySolver interface, the FFTW layer, kernels and the backends (diskgrav::solvers),
# and the file layer shared by every harness (diskgrav::io).

add_library(diskgrav_solvers
  src/grid.cpp
  src/fftw.cpp
  src/green_kernel.cpp
  src/cloud_in_cell.cpp
  src/cartesian_solver.cpp
  src/memory.cpp
)
add_library(diskgrav::solvers ALIAS diskgrav_solvers)
set_target_properties(diskgrav_solvers PROPERTIES EXPORT_NAME solvers OUTPUT_NAME diskgrav_solvers)
target_include_directories(diskgrav_solvers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(diskgrav_solvers PUBLIC FFTW3::omp FFTW3::fftw3 OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
target_compile_options(diskgrav_solvers PRIVATE -Wall -Wextra)

add_library(diskgrav_io
  src/h5_file.cpp
  src/atomic_output.cpp
  src/provenance.cpp
  ${DISKGRAV_BUILD_INFO_CPP}
)
add_library(diskgrav::io ALIAS diskgrav_io)
set_target_properties(diskgrav_io PROPERTIES EXPORT_NAME io OUTPUT_NAME diskgrav_io)
add_dependencies(diskgrav_io diskgrav_build_info)
target_include_directories(diskgrav_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(diskgrav_io PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(diskgrav_io PUBLIC nlohmann_json::nlohmann_json PRIVATE ${HDF5_C_LIBRARIES} FFTW3::fftw3 fmt::fmt)
target_compile_options(diskgrav_io PRIVATE -Wall -Wextra)

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(solvers_tests
    SOURCES tests/test_green_kernel.cpp tests/test_cartesian_solver.cpp tests/test_cloud_in_cell.cpp
    LIBS diskgrav_solvers diskgrav_validation)
  # Counts heap allocations by interposing malloc: its own executable so the hook touches nothing else.
  diskgrav_add_gtest(solvers_alloc_tests
    SOURCES tests/test_no_allocation.cpp
    LIBS diskgrav_solvers diskgrav_validation)
  diskgrav_add_gtest(io_tests
    SOURCES tests/test_io.cpp
    LIBS diskgrav_io diskgrav_solvers)
endif()
