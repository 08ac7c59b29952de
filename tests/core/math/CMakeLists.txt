# tests/core/math
aerosens_add_test(test_core_math SOURCES random_test.cc rotations_test.cc)
