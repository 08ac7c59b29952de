target_sources(aerosens_core PRIVATE flight_log_csv.cc flight_segments.cc log_air_density.cc)
