# solvers/: grids, the GravitySolver interface, the FFTW layer, kernels and the backends (diskgrav::solvers).

diskgrav_library(diskgrav_solvers solvers
  src/grid.cpp
  src/fftw.cpp
  src/green_kernel.cpp
  src/cloud_in_cell.cpp
  src/cartesian_solver.cpp
  src/cartesian_differences.cpp
  src/harmonic_exchange.cpp
  src/cylindrical_cic.cpp
  src/multipole_boundary.cpp
  src/harmonic_lines.cpp
  src/omega_estimate.cpp
  src/direct_harmonic_solve.cpp
  src/cylindrical_differences.cpp
  src/cylindrical_solver.cpp
  src/cylindrical_harmonics.cpp
  src/cylindrical_load_readback.cpp
  src/solver_factory.cpp
  src/memory.cpp
  src/polar_grid.cpp
  src/polar_kernel.cpp
  src/polar_cic.cpp
  src/polar_differences.cpp
  src/polar_harmonic_operator.cpp
  src/log_polar_convolution.cpp
  src/polar_solver.cpp
  src/polar_load_readback.cpp
)
target_link_libraries(diskgrav_solvers PUBLIC FFTW3::omp FFTW3::fftw3 OpenMP::OpenMP_CXX PRIVATE fmt::fmt)

# Distributed memory (docs/mpi.md): the FFTW-MPI Cartesian solver, harmonics over ranks, the MPI session.
if(DISKGRAV_MPI)
  diskgrav_library(diskgrav_mpi mpi
    src/mpi_session.cpp
    src/mpi_cartesian_solver.cpp
    src/mpi_harmonic_exchange.cpp
  )
  target_link_libraries(diskgrav_mpi PUBLIC diskgrav_solvers MPI::MPI_CXX ${FFTW3_MPI_LIBRARY} PRIVATE fmt::fmt)
endif()

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(solvers_tests
    SOURCES tests/test_green_kernel.cpp tests/test_cartesian_solver.cpp tests/test_cloud_in_cell.cpp
            tests/test_cylindrical_accuracy.cpp tests/test_cylindrical_iteration.cpp
            tests/test_multipole_boundary.cpp tests/test_cylindrical_cic.cpp tests/test_cylindrical_input.cpp
            tests/test_solver_factory.cpp
    LIBS diskgrav_solvers diskgrav_validation)
  # The polar convolution solver: its kernel against independent quadratures, the solver against a direct
  # sum of the same kernel, exact potentials and bad input.
  diskgrav_add_gtest(polar_tests
    SOURCES tests/test_polar_kernel.cpp tests/test_polar_solver.cpp
    LIBS diskgrav_solvers diskgrav_validation)
  # Counts heap allocations by interposing malloc: its own executable so the hook touches nothing else
  # (not in a sanitizer build, whose allocator it would contradict).
  if(NOT DISKGRAV_SANITIZE)
    diskgrav_add_gtest(solvers_alloc_tests
      SOURCES tests/test_no_allocation.cpp
      LIBS diskgrav_solvers diskgrav_validation)
  endif()
endif()

if(DISKGRAV_TESTS AND DISKGRAV_MPI)
  # Distributed solvers at 1 to 4 ranks, each against the serial one in the same process.
  diskgrav_add_mpi_gtest(mpi_cartesian_tests
    SOURCES tests/test_mpi_cartesian_solver.cpp
    LIBS diskgrav_solvers diskgrav_validation
    RANKS 1 2 3 4)
  diskgrav_add_mpi_gtest(mpi_cylindrical_tests
    SOURCES tests/test_mpi_cylindrical_solver.cpp
    LIBS diskgrav_solvers diskgrav_validation
    RANKS 1 2 3 4)
endif()
