// The figures of one flight, for `aerosens run -o DIR` and `aerosens plot`: the wind over time
// (BuildFlightWindFigure of reports/figures.h) and the angle of attack and sideslip over time
// (BuildFlightAirDataFigure), read from the files of the run: an estimates CSV
// (docs/file-formats.md, "Estimates CSV") and, when given, the flight log whose truth they are
// drawn against (a flight-log CSV with its truth columns, or a PX4 ULog: then no truth). What is
// drawn is what the files hold, value for value.
#pragma once

#include <filesystem>
#include <vector>

#include "reports/figures.h"
#include "reports/gnuplot.h"

namespace aerosens::reports {

// Every estimator of the CSV with an estimate (a group `<name>_wn_m_s`, ... with a `<name>_status`
// line that is not "unavailable"), each with the rows where its group is filled; the log's truth when `log` is not
// empty and has one. InputError naming the file, line and column on a bad file, or when the
// estimates CSV has no estimator at all.
FlightFigureData ReadFlightFigureData(const std::filesystem::path& estimates,
                                      const std::filesystem::path& log = {},
                                      const std::filesystem::path& ulog_map = {});

// Draws <dir>/wind.{svg,png} and <dir>/air_data.{svg,png} with their scripts and data files
// (GnuplotRunner::Render; creates `dir`). JobError when gnuplot fails.
std::vector<FigureFiles> DrawFlightFigures(const FlightFigureData& data,
                                           const std::filesystem::path& dir,
                                           const GnuplotRunner& gnuplot);

}  // namespace aerosens::reports
