# tests/format: the sources are formatted as .clang-format says.
add_test(NAME format_check COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
