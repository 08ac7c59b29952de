# tests/core/flight_log: the flight-log CSV reader and writer.
aerosens_add_test(test_core_flight_log SOURCES flight_log_csv_test.cc)
