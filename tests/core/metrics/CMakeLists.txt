# tests/core/metrics
aerosens_add_test(test_core_metrics SOURCES metrics_test.cc)
aerosens_add_test(test_core_metric_table SOURCES metric_table_test.cc)
