# core/metrics: wind-estimation accuracy metrics of one run.
target_sources(aerosens_core PRIVATE metric_table.cc metrics.cc)
