# Exported CMake package: another project does
#   find_package(microcomp REQUIRED)
#   target_link_libraries(app PRIVATE microcomp::fem)
include(CMakePackageConfigHelpers)
set(MICROCOMP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/microcomp)
install(EXPORT microcompTargets NAMESPACE microcomp:: DESTINATION ${MICROCOMP_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/microcompConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/microcompConfig.cmake INSTALL_DESTINATION ${MICROCOMP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/microcompConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/microcompConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/microcompConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/MicrocompDependencies.cmake
        DESTINATION ${MICROCOMP_CMAKE_DIR})
