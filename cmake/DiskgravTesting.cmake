# diskgrav_add_gtest(NAME SOURCES ... LIBS ...): one GoogleTest executable, each TEST its own CTest
# case (so each stays well under a minute and failures are named).
function(diskgrav_add_gtest name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main)
  math(EXPR timeout "120 * ${DISKGRAV_TIMEOUT_SCALE}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT ${timeout}
                       ENVIRONMENT "OMP_NUM_THREADS=2")
endfunction()

# diskgrav_add_mpi_test(NAME RANKS k... COMMAND exe args...): the same command at each rank count as
# CTest cases NAME_npK, under mpiexec with one thread per rank, passive OpenMP waiting, the shared-memory
# transport (btl self,vader), oversubscription allowed (so 4 ranks run on 2 cores) and Open MPI's
# consent to run as root. A command that starts mpiexec itself (a script comparing runs) takes the
# launcher as one argument where it writes @MPIRUN@, split on spaces.
function(diskgrav_add_mpi_test name)
  cmake_parse_arguments(arg "" "" "RANKS;COMMAND" ${ARGN})
  foreach(k IN LISTS arg_RANKS)
    set(launcher ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${k} --oversubscribe --bind-to none
                 --mca btl self,vader ${MPIEXEC_PREFLAGS})
    list(JOIN launcher " " launcher_text)
    list(FIND arg_COMMAND "@MPIRUN@" at)
    if(at EQUAL -1)
      set(command ${launcher} ${arg_COMMAND})
    else()
      set(command ${arg_COMMAND})
      list(TRANSFORM command REPLACE "^@MPIRUN@$" "${launcher_text}")
    endif()
    add_test(NAME ${name}_np${k} COMMAND ${command})
    math(EXPR timeout "60 * ${DISKGRAV_TIMEOUT_SCALE}")
    set_tests_properties(${name}_np${k} PROPERTIES TIMEOUT ${timeout} PROCESSORS ${k} ENVIRONMENT
      "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
endfunction()

# diskgrav_add_mpi_gtest(NAME SOURCES ... LIBS ... RANKS ...): a GoogleTest executable with the MPI
# session's main, all its tests run in one mpiexec per rank count.
function(diskgrav_add_mpi_gtest name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS;RANKS" ${ARGN})
  add_executable(${name} ${arg_SOURCES} ${PROJECT_SOURCE_DIR}/solvers/tests/mpi_test_main.cpp)
  target_link_libraries(${name} PRIVATE ${arg_LIBS} diskgrav_mpi GTest::gtest)
  diskgrav_add_mpi_test(${name} RANKS ${arg_RANKS} COMMAND $<TARGET_FILE:${name}>)
endfunction()

# DISKGRAV_SANITIZE (scripts/test --sanitize, docs/reliability.md): every target built with AddressSanitizer
# and UBSan. solvers_alloc_tests is left out there by design: it replaces malloc to prove the solve
# allocates nothing, which the sanitizer's own allocator contradicts.
option(DISKGRAV_SANITIZE "Build with -fsanitize=address,undefined (scripts/test --sanitize)" OFF)
set(DISKGRAV_TIMEOUT_SCALE 1)  # the gtest and MPI cases' time limits, scaled in the slower sanitizer build
if(DISKGRAV_SANITIZE)
  set(DISKGRAV_TIMEOUT_SCALE 5)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
