# app/: the `diskgrav` program (one file per subcommand), its command-line tests and the install test.

add_executable(diskgrav
  main.cpp
  potential_command.cpp
  accuracy_command.cpp
  stability_command.cpp
  sph_command.cpp
  run_folder.cpp
  world.cpp
)
target_link_libraries(diskgrav PRIVATE diskgrav_sph diskgrav_validation diskgrav_io diskgrav_solvers CLI11::CLI11 fmt::fmt)
if(DISKGRAV_MPI)
  target_link_libraries(diskgrav PRIVATE diskgrav_mpi)
  target_compile_definitions(diskgrav PRIVATE DISKGRAV_HAVE_MPI)
endif()
target_compile_options(diskgrav PRIVATE -Wall -Wextra)

if(DISKGRAV_TESTS)
  # The command line end to end: bad inputs, atomic output, an independent direct sum, the SPH runner.
  add_test(NAME cli_bad_input
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_bad_input.py $<TARGET_FILE:diskgrav>)
  add_test(NAME cli_potential_equals_direct_sum
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_direct_sum.py $<TARGET_FILE:diskgrav>)
  # --method polar on a cylindrical density: exact on a uniform disk, bad input refused (docs/polar-solver.md).
  add_test(NAME cli_polar
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_polar.py $<TARGET_FILE:diskgrav>)
  add_test(NAME sph_cli_bad_input
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_sph.py $<TARGET_FILE:diskgrav>
                   ${PROJECT_SOURCE_DIR}/scenes)
  set_tests_properties(cli_bad_input cli_potential_equals_direct_sum PROPERTIES TIMEOUT 120)
  set_tests_properties(sph_cli_bad_input PROPERTIES TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=2")
  if(DISKGRAV_MPI)
    # `mpirun -np K diskgrav potential` against the serial run, and its refusals.
    diskgrav_add_mpi_test(cli_potential_mpi RANKS 1 2 3 4
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_mpi.py $<TARGET_FILE:diskgrav> @MPIRUN@)
  endif()
  # accuracy and stability write the files they checked before the run (app/tests/cli_outputs.py).
  add_test(NAME cli_accuracy_and_stability_write_outputs
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_outputs.py $<TARGET_FILE:diskgrav>)
  set_tests_properties(cli_accuracy_and_stability_write_outputs PROPERTIES TIMEOUT 60)
  # `diskgrav --version` prints each provenance field (app/tests/cli_version.py).
  add_test(NAME cli_version_fields
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_version.py $<TARGET_FILE:diskgrav>
                   ${PROJECT_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_COMPILER_ID} ${DISKGRAV_MPI})
  set_tests_properties(cli_version_fields PROPERTIES TIMEOUT 60)
  # A user's project built against the installed package (tests/install_consumer.sh).
  add_test(NAME install_and_find_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_consumer.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 180)
endif()

if(DISKGRAV_TESTS)
  # Reliability (docs/reliability.md): a full disk by fault injection (the enospc_shim library, preloaded)
  # and on a small tmpfs where mounting one works; real signals mid-write; thread counts above the cores.
  add_library(enospc_shim MODULE tests/enospc_shim.c)
  target_link_libraries(enospc_shim PRIVATE ${CMAKE_DL_LIBS})
  set_target_properties(enospc_shim PROPERTIES PREFIX "" C_STANDARD 11)
  add_test(NAME cli_full_disk
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_full_disk.py $<TARGET_FILE:diskgrav>
                   $<TARGET_FILE:enospc_shim> ${PROJECT_SOURCE_DIR}/scenes)
  add_test(NAME cli_signals
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_signals.py $<TARGET_FILE:diskgrav>
                   ${PROJECT_SOURCE_DIR}/scenes)
  add_test(NAME cli_threads
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_threads.py $<TARGET_FILE:diskgrav>
                   ${PROJECT_SOURCE_DIR}/scenes)
  set_tests_properties(cli_full_disk cli_signals cli_threads PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=2")
  if(DISKGRAV_MPI)
    # Rank 0's disk fills under mpirun: exit 1 from the job, one line from rank 0, nothing left.
    diskgrav_add_mpi_test(cli_full_disk_mpi RANKS 2
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_full_disk.py $<TARGET_FILE:diskgrav>
              $<TARGET_FILE:enospc_shim> ${PROJECT_SOURCE_DIR}/scenes @MPIRUN@)
  endif()
  # Options refused as docs/cli.md states (tolerance, omega, sweeps, --output onto an input, the other
  # grid's options, usage errors, oversized grids); the SPH output folder (earlier run, --replace, lock,
  # mpirun, scene paths and names) and restarts (non-finite snapshots, --set keys).
  add_test(NAME cli_options
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_options.py $<TARGET_FILE:diskgrav>)
  add_test(NAME sph_cli_folder
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_sph_folder.py $<TARGET_FILE:diskgrav>
                   ${PROJECT_SOURCE_DIR}/scenes)
  set_tests_properties(cli_options sph_cli_folder PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=2")
endif()
