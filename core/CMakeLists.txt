# aerosens::core — math, atmosphere, aircraft model, dynamics, wind, sensors, simulation, estimation,
# metrics, flight log and configuration. Each sub-folder lists its own sources with target_sources.
add_library(aerosens_core)
add_library(aerosens::core ALIAS aerosens_core)
set_target_properties(aerosens_core PROPERTIES EXPORT_NAME core)
# Consumers include "core/...", in the tree and installed (under include/aerosens/).
target_include_directories(aerosens_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${AEROSENS_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${AEROSENS_INSTALL_INCLUDEDIR}>)
# Eigen (core/math/types.h) and yaml-cpp (core/config/config_node.h) appear in public headers;
# Ceres only in core/estimation/ekf_model.cc (ceres::Jet), so it is private.
target_link_libraries(aerosens_core
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE Ceres::ceres $<BUILD_INTERFACE:aerosens_warnings>)
if(AEROSENS_SANITIZE)
  # A consumer of the installed sanitized libraries must link the sanitizer runtimes too.
  target_link_options(aerosens_core INTERFACE
    $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
endif()
# Public generated header: the version as macros (included by core/common/version.h).
configure_file(common/version_number.h.in
               ${AEROSENS_GENERATED_INCLUDE_DIR}/core/common/version_number.h @ONLY)
# Only this generated file changes with the revision, so a new commit rebuilds one file.
configure_file(common/version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
target_sources(aerosens_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/version.cc)

add_subdirectory(common)
add_subdirectory(config)
add_subdirectory(math)
add_subdirectory(atmosphere)
add_subdirectory(aircraft)
add_subdirectory(dynamics)
add_subdirectory(flight_log)
add_subdirectory(wind)
add_subdirectory(sensors)
add_subdirectory(sim)
add_subdirectory(estimation)
add_subdirectory(metrics)
add_subdirectory(evaluation)
add_subdirectory(ulog)
