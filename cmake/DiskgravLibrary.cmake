# diskgrav_library(NAME EXPORT SOURCES...): one library of the suite, aliased diskgrav::EXPORT (the name
# find_package users link), its public headers in include/ beside the CMakeLists that adds it, and C++20
# as a usage requirement (the headers use std::span and std::numbers), so a user's project that sets no
# standard compiles them.
function(diskgrav_library name export)
  add_library(${name} ${ARGN})
  add_library(diskgrav::${export} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export} OUTPUT_NAME ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()
