# aerosens::identification — refits the aerodynamic model (and the wind) from flight logs with Ceres:
# data preparation and flight-path reconstruction, residual functors, the fit, covariance, identifiability,
# validation and the fit report.
add_library(aerosens_identification
  fit_options.cc
  fit_data.cc
  flight_path_reconstruction.cc
  residuals.cc
  covariance.cc
  identifiability.cc
  fit_problem.cc
  fit.cc
  fit_report.cc
  fit_job.cc
  fit_run.cc)
add_library(aerosens::identification ALIAS aerosens_identification)
set_target_properties(aerosens_identification PROPERTIES EXPORT_NAME identification)
# Ceres is public: identification/fit_problem.h includes ceres/ceres.h.
target_link_libraries(aerosens_identification
  PUBLIC aerosens::core Ceres::ceres
  PRIVATE $<BUILD_INTERFACE:aerosens_warnings>)
