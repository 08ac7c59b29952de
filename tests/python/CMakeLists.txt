# tests/python: the Python module against the command line, run by the Python it was built for.
add_test(NAME python_module
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_test.py $<TARGET_FILE:aerosens>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_work)
set_tests_properties(python_module PROPERTIES TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:aerosens_python>;PYTHONDONTWRITEBYTECODE=1")
