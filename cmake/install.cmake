# `cmake --install BUILD --prefix P` (docs/library.md): the libraries as the exported targets
# aerosens::core, ::sweeps, ::identification and ::reports with P/lib/cmake/aerosens/
# aerosensConfig.cmake, their headers under P/include/aerosens/ (the project's include paths, e.g.
# "core/estimation/ekf.h"), the aerosens program, the shipped configs in P/share/aerosens/configs
# and the documentation in P/share/doc/aerosens. Nothing installed names the build or source tree.
include(CMakePackageConfigHelpers)

# What the install copies, for `make install` to build just that (the tests are not installed).
add_custom_target(aerosens_installed)
add_dependencies(aerosens_installed aerosens)
if(AEROSENS_PYTHON)
  add_dependencies(aerosens_installed aerosens_python)
endif()

install(TARGETS aerosens_core aerosens_sweeps aerosens_identification aerosens_reports
  EXPORT aerosensTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS aerosens RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Public headers: every .h of the four libraries (apps/ is the program's own), then the generated.
foreach(module IN ITEMS core sweeps identification reports)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/
          DESTINATION ${AEROSENS_INSTALL_INCLUDEDIR}/${module}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY ${AEROSENS_GENERATED_INCLUDE_DIR}/ DESTINATION ${AEROSENS_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")

install(EXPORT aerosensTargets NAMESPACE aerosens:: DESTINATION ${AEROSENS_INSTALL_CMAKEDIR})
# The config finds what the exported targets name: Eigen3 and yaml-cpp (public headers), Ceres
# (identification's headers; core links it), TBB (sweeps links it) and MPI when this build used it.
# Static libraries carry their private dependencies to the consumer's link line, hence all of them.
set(AEROSENS_CONFIG_WITH_MPI ${AEROSENS_MPI})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aerosensConfig.cmake.in
  ${PROJECT_BINARY_DIR}/aerosensConfig.cmake
  INSTALL_DESTINATION ${AEROSENS_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_DATADIR CMAKE_INSTALL_DOCDIR)
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aerosensConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aerosensConfig.cmake
              ${PROJECT_BINARY_DIR}/aerosensConfigVersion.cmake
        DESTINATION ${AEROSENS_INSTALL_CMAKEDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/aerosens/configs)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
