# python/: the diskgrav Python package on the solver library (docs/python.md), for /usr/bin/python3 and
# its NumPy: the pybind11 extension _diskgrav beside the package's .py and .pyi files in
# build/python/diskgrav/, so that PYTHONPATH=build/python imports it from the build tree. Links the
# solvers and the analytic disks only: no HDF5 (a user's h5py brings its own libhdf5) and no MPI.

set(DISKGRAV_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter the diskgrav module is built for")
set(Python3_EXECUTABLE ${DISKGRAV_PYTHON})
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "diskgrav: Python module skipped (needs ${DISKGRAV_PYTHON} with NumPy and its headers, and "
                 "pybind11: scripts/deps installs python3-dev, pybind11-dev, python3-pybind11)")
  return()
endif()

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/diskgrav)
pybind11_add_module(diskgrav_python MODULE NO_EXTRAS  # NO_EXTRAS: no LTO (the libraries are not LTO objects)
  src/module.cpp
  src/arrays.cpp
  src/solver.cpp
  src/solver_options.cpp
  src/cartesian.cpp
  src/cylindrical.cpp
  src/polar.cpp
  src/disks.cpp
  src/make_solver.cpp
)
target_link_libraries(diskgrav_python PRIVATE diskgrav_validation diskgrav_solvers)
target_compile_options(diskgrav_python PRIVATE -Wall -Wextra)
set_target_properties(diskgrav_python PROPERTIES OUTPUT_NAME _diskgrav LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python part of the package, copied beside the extension at build time.
set(package_files __init__.py __init__.pyi disks.py disks.pyi py.typed)
foreach(file ${package_files})
  add_custom_command(TARGET diskgrav_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/diskgrav/${file}
                             ${package_dir}/${file})
endforeach()

# Where Debian's python3 looks under the prefix: lib/python3/dist-packages.
set(DISKGRAV_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Install folder of the diskgrav package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS diskgrav_python LIBRARY DESTINATION ${DISKGRAV_PYTHON_INSTALL_DIR}/diskgrav)
list(TRANSFORM package_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/diskgrav/)
install(FILES ${package_files} DESTINATION ${DISKGRAV_PYTHON_INSTALL_DIR}/diskgrav)

if(DISKGRAV_TESTS)
  # pytest exits 5 when it collects nothing: then the test fails too (no PASS hides a missing suite).
  add_test(NAME python_module
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
                   DISKGRAV_PROGRAM=$<TARGET_FILE:diskgrav> MPLBACKEND=Agg
                   ${DISKGRAV_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_module PROPERTIES TIMEOUT 120 ENVIRONMENT "OMP_WAIT_POLICY=passive;PYTHONDONTWRITEBYTECODE=1")
endif()
