# diskgrav: benchmark suite for self-gravity solvers of thin gas disks (see README.md, docs/).
cmake_minimum_required(VERSION 3.20)
project(diskgrav VERSION 0.1.0 LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "diskgrav: in-source builds are refused; use e.g. cmake -B build")
endif()

option(DISKGRAV_MPI "Build the distributed-memory (FFTW-MPI) solvers" ON)
option(DISKGRAV_BENCH "Build the Google Benchmark executables" ON)
option(DISKGRAV_TESTS "Build the GoogleTest suites and register them with CTest" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # build/compile_commands.json: clang-tidy's function-size tests (scripts/tests/function_size.py)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(DiskgravDependencies)   # imported targets FFTW3::fftw3, FFTW3::omp, HDF5, OpenMP, ...
include(DiskgravProvenance)     # generated build_info.cpp: git commit, flags, compiler
include(DiskgravTesting)        # diskgrav_add_gtest()
include(DiskgravLibrary)        # diskgrav_library()

if(DISKGRAV_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(solvers)      # diskgrav::solvers (and diskgrav::mpi): grids, the interface, the backends
add_subdirectory(io)           # diskgrav::io: HDF5, atomic output, provenance
add_subdirectory(validation)   # diskgrav::validation: analytic disks, references, accuracy and stability
add_subdirectory(sph)          # diskgrav::sph: the SPH disk coupled to any solver
add_subdirectory(app)          # the diskgrav program
add_subdirectory(scripts)      # tests of the study and plotting scripts
add_subdirectory(python)       # the diskgrav Python package (skipped without pybind11 and NumPy headers)
if(DISKGRAV_BENCH)
  add_subdirectory(bench)
endif()

include(DiskgravInstall)

message(STATUS "diskgrav ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}")
message(STATUS "  DISKGRAV_MPI   = ${DISKGRAV_MPI}")
message(STATUS "  DISKGRAV_BENCH = ${DISKGRAV_BENCH}")
message(STATUS "  DISKGRAV_TESTS = ${DISKGRAV_TESTS}")
message(STATUS "  FFTW ${FFTW3_VERSION}, HDF5 ${HDF5_VERSION}")
