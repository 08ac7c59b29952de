# tests/core/ulog
aerosens_add_test(ulog_reader_test SOURCES ulog_reader_test.cc)
aerosens_add_test(ulog_convert_test SOURCES ulog_convert_test.cc)
aerosens_add_test(flight_log_ulog_test SOURCES flight_log_ulog_test.cc)
