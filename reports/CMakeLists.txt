# aerosens::reports — tables (Markdown, CSV, LaTeX), figures (gnuplot) and report assembly.
add_library(aerosens_reports
  table.cc
  gnuplot.cc
  figures.cc
  flight_figures.cc
  study_reader.cc
  results_table.cc
  report.cc)
add_library(aerosens::reports ALIAS aerosens_reports)
set_target_properties(aerosens_reports PROPERTIES EXPORT_NAME reports)
target_link_libraries(aerosens_reports
  PUBLIC aerosens::core
  PRIVATE $<BUILD_INTERFACE:aerosens_warnings>)
