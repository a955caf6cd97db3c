# Installing uavsim as a CMake package (docs/architecture.md, "Installing"): the program in bin/,
# the libraries in lib/, their headers in include/uavsim/, the package files in
# lib/cmake/uavsim/ (find_package(uavsim) gives uavsim::core, uavsim::render, ...) and the data
# (assets, the report script) in share/uavsim/, where the program finds it from its own path.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(UAVSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/uavsim)
set(UAVSIM_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/uavsim)

# uavsim_export_library(<target>): <target> (named uavsim_<name>) becomes uavsim::<name> of the
# package; its include/ folder is public, from the source tree while building and from
# <prefix>/include once installed, and is installed with it.
function(uavsim_export_library target)
  string(REGEX REPLACE "^uavsim_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  install(TARGETS ${target} EXPORT uavsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# The package files and the data; called once every library is declared.
function(uavsim_install_package)
  install(EXPORT uavsimTargets NAMESPACE uavsim:: DESTINATION ${UAVSIM_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/uavsimConfig.cmake.in
    ${PROJECT_BINARY_DIR}/uavsimConfig.cmake
    INSTALL_DESTINATION ${UAVSIM_INSTALL_CMAKEDIR}
    PATH_VARS UAVSIM_INSTALL_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/uavsimConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/uavsimConfig.cmake ${PROJECT_BINARY_DIR}/uavsimConfigVersion.cmake
    DESTINATION ${UAVSIM_INSTALL_CMAKEDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/models ${PROJECT_SOURCE_DIR}/assets/textures
    ${PROJECT_SOURCE_DIR}/assets/scenarios ${PROJECT_SOURCE_DIR}/assets/schedulers
    DESTINATION ${UAVSIM_INSTALL_DATADIR}/assets)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/train-scheduler DESTINATION ${UAVSIM_INSTALL_DATADIR}/scripts)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/report DESTINATION ${UAVSIM_INSTALL_DATADIR}/scripts)
endfunction()
