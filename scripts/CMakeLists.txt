# scripts/: tests of the study and plotting scripts (the scripts themselves run from the shell).

if(DISKGRAV_TESTS)
  # scripts/scipy_convolve.py's scipy.signal.fftconvolve equals `diskgrav potential --kernel paper` (no timing asserted).
  add_test(NAME scipy_fftconvolve_equals_cartesian_paper
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scipy_convolve.py --n 32,48 --repeats 1
                   --diskgrav $<TARGET_FILE:diskgrav>)
  # scripts/plot_pareto.py's series, winners per accuracy level, fronts and summary on hand-made rows.
  add_test(NAME plot_pareto_on_known_rows
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/plot_pareto_test.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/plot_pareto.py)
  # scripts/import_series.py and dgplot: a hand-made diagnostics.json into series.h5 and the manifest and back
  # (float64 exact, float32 within 2^-24, the stated thinning), and a tampered series.h5 fails its sha256.
  add_test(NAME series_h5_round_trip_and_manifest_sha256
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/series_round_trip_test.py ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(series_h5_round_trip_and_manifest_sha256 PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}")
  set_tests_properties(scipy_fftconvolve_equals_cartesian_paper plot_pareto_on_known_rows
                       series_h5_round_trip_and_manifest_sha256 PROPERTIES TIMEOUT 120)
  # README.md's key-table block is results/accuracy/summary.md's table (scripts/run writes the summary;
  # scripts/readme-table copies it into the README): fails while the two differ.
  add_test(NAME readme_table_equals_accuracy_summary
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme-table --check
                   --readme ${PROJECT_SOURCE_DIR}/README.md
                   --summary ${PROJECT_SOURCE_DIR}/results/accuracy/summary.md)
  set_tests_properties(readme_table_equals_accuracy_summary PROPERTIES TIMEOUT 30)
  if(DISKGRAV_MPI)
    # The performance model regenerates from the committed timings (into the build folder).
    add_test(NAME mpi_model_from_committed_timings
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi-model
                     ${PROJECT_SOURCE_DIR}/results/scaling/mpi_timings.json ${CMAKE_CURRENT_BINARY_DIR}/mpi_model)
    set_tests_properties(mpi_model_from_committed_timings PROPERTIES TIMEOUT 30
                         PASS_REGULAR_EXPRESSION "16384\\^2 cells on 256 processes")
  endif()
  # The size rule (docs/design.md "Code conventions"), one test per folder: clang-tidy's
  # readability-function-size (.clang-tidy: bodies to 60 lines) over the folder's translation units in
  # compile_commands.json, and source files to 600 lines; accepted exceptions in tests/size_exceptions.txt.
  find_program(DISKGRAV_CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
  if(DISKGRAV_CLANG_TIDY)
    set(size_folders solvers io validation sph app)
    if(DISKGRAV_BENCH)
      list(APPEND size_folders bench)
    endif()
    foreach(folder IN LISTS size_folders)
      add_test(NAME function_size_${folder}
               COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/function_size.py ${folder}
                       --source-dir ${PROJECT_SOURCE_DIR} --build-dir ${PROJECT_BINARY_DIR}
                       --exceptions ${CMAKE_CURRENT_SOURCE_DIR}/tests/size_exceptions.txt
                       --clang-tidy ${DISKGRAV_CLANG_TIDY} --jobs 2)
      set_tests_properties(function_size_${folder} PROPERTIES TIMEOUT 180 PROCESSORS 2)
    endforeach()
  else()
    message(WARNING "diskgrav: no clang-tidy-14 (scripts/deps installs it): the function_size_* tests are not registered")
  endif()
endif()
