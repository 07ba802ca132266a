# validation/: analytic disks, direct summation, the accuracy harness, and the `diskgrav` program.

diskgrav_library(diskgrav_validation validation
  src/analytic_disk.cpp
  src/direct_sum.cpp
  src/accuracy.cpp
  src/stability.cpp
)
target_link_libraries(diskgrav_validation PUBLIC diskgrav_solvers nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

add_executable(diskgrav
  src/main.cpp
  src/potential_command.cpp
  src/accuracy_command.cpp
  src/stability_command.cpp
  src/world.cpp
  src/sph_command.cpp
)
target_link_libraries(diskgrav PRIVATE diskgrav_sph diskgrav_validation diskgrav_io diskgrav_solvers CLI11::CLI11 fmt::fmt)
if(DISKGRAV_MPI)
  target_link_libraries(diskgrav PRIVATE diskgrav_mpi)
  target_compile_definitions(diskgrav PRIVATE DISKGRAV_HAVE_MPI)
endif()
target_compile_options(diskgrav PRIVATE -Wall -Wextra)

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(validation_tests
    SOURCES tests/test_analytic_disk.cpp tests/test_kernel_orders.cpp tests/test_solver_agreement.cpp tests/test_stability.cpp
            tests/test_accuracy_warm.cpp
    LIBS diskgrav_validation diskgrav_solvers)
  # The command line end to end: bad inputs, atomic output, an independent direct sum.
  add_test(NAME cli_bad_input
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_bad_input.py $<TARGET_FILE:diskgrav>)
  add_test(NAME cli_potential_equals_direct_sum
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_direct_sum.py $<TARGET_FILE:diskgrav>)
  set_tests_properties(cli_bad_input cli_potential_equals_direct_sum PROPERTIES TIMEOUT 120)
  if(DISKGRAV_MPI)
    # `mpirun -np K diskgrav potential` against the serial run, and its refusals.
    diskgrav_add_mpi_test(cli_potential_mpi RANKS 1 2 3 4
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_mpi.py $<TARGET_FILE:diskgrav> @MPIRUN@)
    # The performance model regenerates from the committed timings (into the build folder).
    add_test(NAME mpi_model_from_committed_timings
             COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/mpi-model
                     ${PROJECT_SOURCE_DIR}/results/scaling/mpi_timings.json ${CMAKE_CURRENT_BINARY_DIR}/mpi_model)
    set_tests_properties(mpi_model_from_committed_timings PROPERTIES TIMEOUT 30
                         PASS_REGULAR_EXPRESSION "16384\\^2 cells on 256 processes")
  endif()
  # scripts/scipy_convolve.py's scipy.signal.fftconvolve equals `diskgrav potential --kernel paper` (no timing asserted).
  add_test(NAME scipy_fftconvolve_equals_cartesian_paper
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/scipy_convolve.py --n 32,48 --repeats 1
                   --diskgrav $<TARGET_FILE:diskgrav>)
  # scripts/plot_pareto.py's series, winners per accuracy level, fronts and summary on hand-made rows.
  add_test(NAME plot_pareto_on_known_rows
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/plot_pareto_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/plot_pareto.py)
  set_tests_properties(cli_bad_input cli_potential_equals_direct_sum scipy_fftconvolve_equals_cartesian_paper
                       plot_pareto_on_known_rows PROPERTIES TIMEOUT 120)
endif()
if(DISKGRAV_TESTS)
  target_compile_definitions(validation_tests PRIVATE DISKGRAV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests")
endif()
if(DISKGRAV_TESTS)
  add_test(NAME install_and_find_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_consumer.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 180)
endif()
