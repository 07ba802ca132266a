# Finds every dependency as docs/design.md says: FFTW with pkg-config and find_library, HDF5 and MPI with
# CMake's own modules. Exposes imported targets only.
find_package(PkgConfig REQUIRED)
# Double and single precision (fftw3f: the Cartesian solver's single-precision option), each with its
# OpenMP threads library.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
find_library(FFTW3_OMP_LIBRARY NAMES fftw3_omp HINTS ${FFTW3_LIBRARY_DIRS} REQUIRED)
find_library(FFTW3F_OMP_LIBRARY NAMES fftw3f_omp HINTS ${FFTW3F_LIBRARY_DIRS} REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

if(NOT TARGET FFTW3::fftw3)
  add_library(FFTW3::fftw3 INTERFACE IMPORTED)
  target_link_libraries(FFTW3::fftw3 INTERFACE PkgConfig::FFTW3 PkgConfig::FFTW3F)
  add_library(FFTW3::omp INTERFACE IMPORTED)
  target_link_libraries(FFTW3::omp INTERFACE ${FFTW3_OMP_LIBRARY} ${FFTW3F_OMP_LIBRARY} FFTW3::fftw3 OpenMP::OpenMP_CXX)
endif()

find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus QUIET)

if(DISKGRAV_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_library(FFTW3_MPI_LIBRARY NAMES fftw3_mpi HINTS ${FFTW3_LIBRARY_DIRS} REQUIRED)
endif()
if(DISKGRAV_TESTS)
  find_package(GTest REQUIRED)
endif()
if(DISKGRAV_BENCH)
  find_package(benchmark REQUIRED)
endif()
