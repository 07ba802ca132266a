# Install rules and a package config, so a user's code can find_package(diskgrav) and link
# diskgrav::solvers (and diskgrav::io, diskgrav::validation, and diskgrav::mpi where it was built).
include(CMakePackageConfigHelpers)
set(diskgrav_installed diskgrav_solvers diskgrav_io diskgrav_validation)
if(DISKGRAV_MPI)
  list(APPEND diskgrav_installed diskgrav_mpi)
endif()
install(TARGETS ${diskgrav_installed} EXPORT diskgravTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS diskgrav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/solvers/include/ ${PROJECT_SOURCE_DIR}/io/include/
                  ${PROJECT_SOURCE_DIR}/validation/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT diskgravTargets NAMESPACE diskgrav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/diskgrav)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/diskgravConfig.cmake.in
  ${PROJECT_BINARY_DIR}/diskgravConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/diskgrav)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/diskgravConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/diskgravConfig.cmake ${PROJECT_BINARY_DIR}/diskgravConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/DiskgravDependencies.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/diskgrav)
