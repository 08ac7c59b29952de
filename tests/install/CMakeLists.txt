# tests/install: `cmake --install` of this build and examples/consumer built against it; the
# Makefile targets.
add_test(NAME install_consumer
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer_work
          ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} "${CMAKE_GENERATOR}" ${CMAKE_INSTALL_LIBDIR}
          $<$<BOOL:${AEROSENS_PYTHON}>:${Python3_EXECUTABLE}>)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
# The Makefile: `make demo` and `make install` build only what they need, `make test` everything.
add_test(NAME make_targets
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/make_targets_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(make_targets PROPERTIES TIMEOUT 60)
