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
  src/sph_command.cpp
)
target_link_libraries(diskgrav PRIVATE diskgrav_sph diskgrav_validation diskgrav_io diskgrav_solvers CLI11::CLI11 fmt::fmt)
target_compile_options(diskgrav PRIVATE -Wall -Wextra)

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(validation_tests
    SOURCES tests/test_analytic_disk.cpp tests/test_kernel_orders.cpp tests/test_solver_agreement.cpp tests/test_stability.cpp
    LIBS diskgrav_validation diskgrav_solvers)
  # The command line end to end: bad inputs, atomic output, an independent direct sum.
  add_test(NAME cli_bad_input
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_bad_input.py $<TARGET_FILE:diskgrav>)
  add_test(NAME cli_potential_equals_direct_sum
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_direct_sum.py $<TARGET_FILE:diskgrav>)
  set_tests_properties(cli_bad_input cli_potential_equals_direct_sum PROPERTIES TIMEOUT 120)
endif()
if(DISKGRAV_TESTS)
  target_compile_definitions(validation_tests PRIVATE DISKGRAV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests")
endif()
if(DISKGRAV_TESTS)
  add_test(NAME install_and_find_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_consumer.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 180)
endif()
