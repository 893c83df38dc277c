# Install the headers and a relocatable, architecture-independent CMake package.
include(CMakePackageConfigHelpers)
set(FEELER_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/feeler)

install(DIRECTORY include/feeler DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS feeler EXPORT feelerTargets)
install(EXPORT feelerTargets NAMESPACE feeler:: DESTINATION ${FEELER_CMAKE_DIR})

configure_package_config_file(cmake/feelerConfig.cmake.in
  ${PROJECT_BINARY_DIR}/feelerConfig.cmake INSTALL_DESTINATION ${FEELER_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/feelerConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/feelerConfig.cmake ${PROJECT_BINARY_DIR}/feelerConfigVersion.cmake
  DESTINATION ${FEELER_CMAKE_DIR})
install(FILES LICENSE package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/feeler)
