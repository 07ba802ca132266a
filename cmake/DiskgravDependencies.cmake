# Finds every dependency as docs/design.md "Dependencies" says: FFTW with pkg-config and find_library,
# OpenMP, MPI and HDF5 with CMake's own modules. Exposes imported targets only. Included by the build and
# by the installed package config (diskgravConfig.cmake sets DISKGRAV_PACKAGE_CONFIG): the libraries'
# dependencies come first and need only the CXX language; HDF5 and the program's and tests' packages
# are the build's alone (diskgrav_io links HDF5 PRIVATE, so a user links its library files, never
# finds HDF5, whose C bindings would need the C language).
if(DISKGRAV_PACKAGE_CONFIG)
  include(CMakeFindDependencyMacro)
  macro(diskgrav_find_package)
    find_dependency(${ARGV})  # on failure: diskgrav_FOUND false, and the config returns
  endmacro()
else()
  macro(diskgrav_find_package)
    find_package(${ARGV} REQUIRED)
  endmacro()
endif()

diskgrav_find_package(PkgConfig)
# Double and single precision (fftw3f: the Cartesian solver's single-precision option), each with its
# OpenMP threads library.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
find_library(FFTW3_OMP_LIBRARY NAMES fftw3_omp HINTS ${FFTW3_LIBRARY_DIRS} REQUIRED)
find_library(FFTW3F_OMP_LIBRARY NAMES fftw3f_omp HINTS ${FFTW3F_LIBRARY_DIRS} REQUIRED)
diskgrav_find_package(OpenMP COMPONENTS CXX)

if(NOT TARGET FFTW3::fftw3)
  add_library(FFTW3::fftw3 INTERFACE IMPORTED)
  target_link_libraries(FFTW3::fftw3 INTERFACE PkgConfig::FFTW3 PkgConfig::FFTW3F)
  add_library(FFTW3::omp INTERFACE IMPORTED)
  target_link_libraries(FFTW3::omp INTERFACE ${FFTW3_OMP_LIBRARY} ${FFTW3F_OMP_LIBRARY} FFTW3::fftw3 OpenMP::OpenMP_CXX)
endif()

diskgrav_find_package(nlohmann_json 3)
diskgrav_find_package(fmt)

if(DISKGRAV_MPI)
  diskgrav_find_package(MPI COMPONENTS CXX)
  find_library(FFTW3_MPI_LIBRARY NAMES fftw3_mpi HINTS ${FFTW3_LIBRARY_DIRS} REQUIRED)
endif()

if(DISKGRAV_PACKAGE_CONFIG)
  return()
endif()

find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus QUIET)
if(DISKGRAV_TESTS)
  find_package(GTest REQUIRED)
endif()
if(DISKGRAV_BENCH)
  find_package(benchmark REQUIRED)
endif()
