# diskgrav_add_gtest(NAME SOURCES ... LIBS ...): one GoogleTest executable, each TEST its own CTest
# case (so each stays well under a minute and failures are named).
function(diskgrav_add_gtest name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 120
                       ENVIRONMENT "OMP_NUM_THREADS=2")
endfunction()
