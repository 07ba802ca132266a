# validation/: a library of analytic disks, direct summation, reference solutions and the accuracy and
# stability harnesses (diskgrav::validation).

diskgrav_library(diskgrav_validation validation
  src/gauss_rule.cpp
  src/special_functions.cpp
  src/radial_profile.cpp
  src/profile_cubature.cpp
  src/composed_disk.cpp
  src/disk_registry.cpp
  src/rotated_disk.cpp
  src/analytic_disk.cpp
  src/direct_sum.cpp
  src/reference.cpp
  src/warm_start.cpp
  src/accuracy.cpp
  src/study_support.cpp
  src/study_cylinder.cpp
  src/omega_study.cpp
  src/warm_start_cases.cpp
  src/warm_start_run.cpp
  src/warm_start_study.cpp
  src/direct_sum_boundary.cpp
  src/boundary_study.cpp
)
target_link_libraries(diskgrav_validation PUBLIC diskgrav_solvers nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

if(DISKGRAV_TESTS)
  diskgrav_add_gtest(validation_tests
    SOURCES tests/analytic_test_support.cpp tests/test_analytic_potential.cpp tests/test_analytic_mass.cpp
            tests/test_cell_average.cpp tests/test_sector_average.cpp tests/test_disk_catalogue.cpp
            tests/test_kernel_orders.cpp tests/test_solver_agreement.cpp tests/test_stability.cpp
            tests/test_accuracy_warm.cpp
    LIBS diskgrav_validation diskgrav_solvers)
  target_compile_definitions(validation_tests PRIVATE DISKGRAV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests")
endif()
