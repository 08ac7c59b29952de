# tests/core/config
aerosens_add_test(test_core_config SOURCES config_node_test.cc config_files_test.cc)
