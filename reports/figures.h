// Builders of the report figures: each turns plain numbers into a GnuplotFigure (plot commands and
// data files) that GnuplotRunner::Render draws as SVG and PNG. The builders do not run gnuplot, so
// their scripts can be inspected in tests; all text given to them is plain text (printed literally,
// never interpreted as gnuplot enhanced-text markup). Units: as named in each field; "-" marks
// dimensionless.
//
//  (a) OAT factor: the estimators side by side over the error levels (vertical and horizontal-
//      speed wind RMSE with their confidence intervals, the estimated angle of attack or C_D
//      against its truth); estimators the factor does not reach as reference lines.
//  (b) Tornado: factors ranked by the range of one metric over their levels (largest on top).
//  (c) Heatmap: a metric over a 2-D grid of two factors' levels, with the value printed in each
//      cell.
//  (d) Sobol: first-order (S1) and total (ST) indices per factor with bootstrap confidence
//      intervals (Saltelli et al. 2010; Jansen 1999).
//  (e) Morris: mu* against sigma per factor (Morris 1991; Campolongo et al. 2007), labelled points
//      placed so labels do not overlap, with the sigma = mu* line for reference.
//  (f) Wind time series: estimated against true wind, one panel per NED component.
//  (g) Scatter: a metric against each factor, one point per design point.
//  (h) One flight over time: the wind components of the truth (total and profile) and of every
//      estimator; the estimators' angle of attack and sideslip against the truth.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/math/types.h"
#include "reports/gnuplot.h"

namespace aerosens::reports {

// (a) One OAT factor with the estimators side by side: three panels over the levels (vertical
// RMSE, horizontal-speed RMSE, the estimated angle of attack or C_D against its truth), one curve
// per estimator with its CI as error bars, and the estimators the factor does not reach as
// horizontal reference lines at their (unchanging) value.
struct OatCurve {
  std::string label;                                            // e.g. "EKF"
  std::vector<double> rmse_vertical_m_s, rmse_vertical_ci_m_s;  // ci: half-widths; may be empty
  std::vector<double> rmse_hspeed_m_s, rmse_hspeed_ci_m_s;
  std::vector<double> line_estimated;  // may be empty
};
struct OatReference {
  std::string label;  // e.g. "direct (vanes)"
  double rmse_vertical_m_s = 0.0, rmse_hspeed_m_s = 0.0;
};
struct OatComparisonData {
  std::string title;
  std::string factor, factor_unit;
  std::vector<double> levels;
  std::vector<std::string> level_labels;  // empty: LevelLabels(levels)
  std::vector<OatCurve> curves;
  std::vector<OatReference> references;
  std::string line_quantity, line_unit;  // third panel
  std::vector<double> line_true;         // may be empty
};
GnuplotFigure BuildOatComparisonFigure(const OatComparisonData& data,
                                       const std::filesystem::path& stem);

// (b) Tornado chart: per factor a bar from the smallest to the largest value of the metric over the
// factor's levels, each end labelled with the level that gave it, and the all-nominal value as a
// line.
struct TornadoBar {
  std::string factor;
  double value_low = 0.0;                   // smallest value over the levels
  double value_high = 0.0;                  // largest value over the levels
  std::string level_at_low, level_at_high;  // printed beside the bar ends ("" for none)
};
struct TornadoFigureData {
  std::string title;
  std::string metric;            // e.g. "vertical RMSE"
  std::string metric_unit;       // e.g. "m/s"
  double baseline = 0.0;         // the metric with every factor nominal
  std::vector<TornadoBar> bars;  // any order; drawn sorted by range, largest on top
};
GnuplotFigure BuildTornadoFigure(const TornadoFigureData& data, const std::filesystem::path& stem);
// The bars sorted as the chart ranks them (largest range first; bars without a finite range last).
std::vector<TornadoBar> RankTornadoBars(const TornadoFigureData& data);

// (c) Heatmap. value[iy * x_levels.size() + ix]; NaN cells are left blank.
struct HeatmapFigureData {
  std::string title;
  std::string x_factor, x_unit;
  std::string y_factor, y_unit;
  std::string metric, metric_unit;
  std::vector<double> x_levels, y_levels;
  std::vector<double> value;
};
GnuplotFigure BuildHeatmapFigure(const HeatmapFigureData& data, const std::filesystem::path& stem);

// (d) Sobol indices with confidence bounds.
struct SobolBar {
  std::string factor;
  double s1 = 0.0, s1_low = 0.0, s1_high = 0.0;
  double st = 0.0, st_low = 0.0, st_high = 0.0;
};
struct SobolFigureData {
  std::string title;
  double confidence_level = 0.95;  // of the bounds (for the legend)
  std::vector<SobolBar> bars;
};
GnuplotFigure BuildSobolFigure(const SobolFigureData& data, const std::filesystem::path& stem);

// (g) Scatter: one metric against each factor, one panel per factor (up to three per row), one
// point per design point (NaN points left out).
struct ScatterFigureData {
  std::string title;
  std::string metric, metric_unit;
  std::vector<std::string> factors, factor_units;  // one per panel
  std::vector<std::vector<double>> x;              // [factor][point]
  std::vector<double> y;                           // [point]
};
GnuplotFigure BuildScatterFigure(const ScatterFigureData& data, const std::filesystem::path& stem);

// (e) Morris screening.
struct MorrisPoint {
  std::string factor;
  double mu_star = 0.0;
  double sigma = 0.0;
};
struct MorrisFigureData {
  std::string title;
  std::string metric, metric_unit;  // mu* and sigma carry the metric's unit
  std::vector<MorrisPoint> points;
};
GnuplotFigure BuildMorrisFigure(const MorrisFigureData& data, const std::filesystem::path& stem);

// (f) Wind estimates against truth. Every series has one sample per entry of t_s.
struct WindSeries {
  std::string label;  // e.g. "EKF"
  std::vector<Vec3d> wind_ned_m_s;
};
struct WindFigureData {
  std::string title;
  std::vector<double> t_s;
  std::vector<Vec3d> true_wind_ned_m_s;
  std::vector<WindSeries> estimates;
  std::size_t max_points = 3000;  // samples drawn per series (evenly thinned beyond this)
};
GnuplotFigure BuildWindFigure(const WindFigureData& data, const std::filesystem::path& stem);

// (h) One flight over time: the three wind components of the truth (the total wind and its
// deterministic profile) and of every estimator (BuildFlightWindFigure), and the estimators' angle
// of attack and sideslip against the truth (BuildFlightAirDataFigure, in degrees). Every series has
// its own times (an estimator starts when it is initialised; the truth has the log's rate). Each
// series is one data file <stem>_<label>.dat holding its values as given (SI units; the script
// converts radians to degrees), so the files can be checked against the CSVs they came from; a
// series of more than max_points samples is thinned evenly. An empty series is left out.
struct FlightSeries {
  std::string label;  // e.g. "ekf"; a file-name-safe word
  std::vector<double> t_s;
  std::vector<double> wn_m_s, we_m_s, wd_m_s;  // NED wind
  std::vector<double> alpha_rad, beta_rad;     // may be empty
};
struct FlightTruth {
  std::vector<double> t_s;                     // empty: no truth (a real flight)
  std::vector<double> wn_m_s, we_m_s, wd_m_s;  // total wind
  std::vector<double> wn_profile_m_s, we_profile_m_s, wd_profile_m_s;  // deterministic profile
  std::vector<double> alpha_rad, beta_rad;
};
struct FlightFigureData {
  std::string title;  // what was flown, e.g. the estimates file's name (after "wind over time: ")
  FlightTruth truth;
  std::vector<FlightSeries> estimators;
  std::size_t max_points = 20000;  // per series
};
GnuplotFigure BuildFlightWindFigure(const FlightFigureData& data,
                                    const std::filesystem::path& stem);
GnuplotFigure BuildFlightAirDataFigure(const FlightFigureData& data,
                                       const std::filesystem::path& stem);

}  // namespace aerosens::reports
