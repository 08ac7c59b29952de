# tests/core/estimation
aerosens_add_test(test_core_estimation SOURCES
  ekf_model_test.cc
  ekf_test.cc
  ekf_reformulation_test.cc
  covariance_kernels_test.cc
  amae_test.cc
  direct_test.cc
  run_estimators_test.cc
  estimator_options_test.cc
  estimates_csv_test.cc
  nis_consistency_test.cc
  offsets_test.cc
  LIBS Ceres::ceres)  # ekf_model_test checks the Jacobians with ceres::Jet
