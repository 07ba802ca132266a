# validation/: a library of analytic disks, direct summation, reference solutions and the accuracy and
# stability harnesses (diskgrav::validation).

diskgrav_library(diskgrav_validation validation
  src/analytic_disk.cpp
  src/direct_sum.cpp
  src/accuracy.cpp
  src/stability.cpp
)
target_link_libraries(diskgrav_validation PUBLIC diskgrav_solvers nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(validation_tests
    SOURCES tests/test_analytic_disk.cpp tests/test_kernel_orders.cpp tests/test_solver_agreement.cpp tests/test_stability.cpp
            tests/test_accuracy_warm.cpp
    LIBS diskgrav_validation diskgrav_solvers)
  target_compile_definitions(validation_tests PRIVATE DISKGRAV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests")
endif()
