# tests/core/flight_log: the flight-log CSV reader and writer, airborne segments, the metadata density.
aerosens_add_test(test_core_flight_log SOURCES flight_log_csv_test.cc flight_segments_test.cc
                  log_air_density_test.cc)
