# The performance-regression comparison on recorded Google Benchmark JSON (no timing here): it reports a
# doctored baseline and a changed SOR count, passes honest recordings, refuses bad input; and the
# committed baseline covers the live perf set (docs/perf-check.md).
set(perf_compare_cases
  doctored_twice_as_fast_fails
  same_distribution_passes
  faster_machine_passes
  below_effect_threshold_passes
  changed_count_fails
  bad_input_refused)
foreach(case ${perf_compare_cases})
  add_test(NAME perf_compare_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_perf_compare.py ${case})
  set_tests_properties(perf_compare_${case} PROPERTIES TIMEOUT 120 LABELS perf)
endforeach()
add_test(NAME perf_baseline_covers_perf_set
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/perf_compare.py compare
                 --baseline ${PROJECT_SOURCE_DIR}/results/baseline --current ${PROJECT_SOURCE_DIR}/results/baseline)
set_tests_properties(perf_baseline_covers_perf_set PROPERTIES TIMEOUT 120 LABELS perf)
