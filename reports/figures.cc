#include "reports/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "core/common/csv.h"
#include "reports/table.h"

namespace aerosens::reports {
namespace {

// Okabe & Ito (2008) colour-blind-safe palette.
constexpr const char* kBlue = "'#0072B2'";
constexpr const char* kOrange = "'#E69F00'";
constexpr const char* kVermillion = "'#D55E00'";
constexpr const char* kGreen = "'#009E73'";
constexpr const char* kSky = "'#56B4E9'";
constexpr const char* kPurple = "'#CC79A7'";

constexpr const char* kCommonStyle =
    "set datafile missing 'nan'\n"
    "set border lw 1 lc rgb '#404040'\n"
    "set tics out nomirror\n"
    "set grid lc rgb '#dddddd' lt 1 lw 1\n";

// A value as gnuplot data: shortest exact text, "nan" for anything not finite.
GnuplotFigure MakeFigure(const std::filesystem::path& stem, const std::string& title,
                         std::string commands, GnuplotData data, int width_px, int height_px) {
  GnuplotFigure figure;
  figure.stem = stem;
  figure.title = title;
  figure.commands = std::move(commands);
  figure.data.push_back(std::move(data));
  figure.width_px = width_px;
  figure.height_px = height_px;
  return figure;
}

std::string Num(double v) { return std::isfinite(v) ? FormatDouble(v) : std::string("nan"); }

// Text as one tab-separated data field in double quotes (gnuplot strips them).
std::string DataText(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += (c == '"' || c == '\t' || c == '\n' || c == '\r') ? '\'' : c;
  return out + "\"";
}

std::string AxisLabel(const std::string& quantity, const std::string& unit) {
  return quantity + " (" + (unit.empty() ? std::string("-") : unit) + ")";
}

std::string Q(const std::string& text) { return GnuplotQuote(text, true); }

std::string DataFileName(const std::filesystem::path& stem, const std::string& suffix = "") {
  return stem.filename().string() + suffix + ".dat";
}

void RequireSize(std::size_t n, const std::vector<double>& v, const char* what,
                 bool may_be_empty = false) {
  if (v.size() != n && !(may_be_empty && v.empty())) {
    throw std::invalid_argument(std::string("figure data: '") + what + "' has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n));
  }
}

double At(const std::vector<double>& v, std::size_t i) {
  return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
}

// x tic labels written into the script: set xtics ('a' 0, 'b' 1, ...).
std::string TicList(const std::vector<std::string>& labels) {
  std::string out = "(";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (i > 0) out += ", ";
    out += GnuplotQuote(labels[i], false) + " " + std::to_string(i);
  }
  return out + ")";
}

bool AnyFinite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool AnyFinitePair(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) return true;
  }
  return false;
}

// A plot command from clauses that each name their data source. gnuplot warns (and the runner
// fails) on a clause without a single valid point, so callers only pass clauses that have one.
std::string Plot(const std::vector<std::string>& clauses, const char* figure) {
  if (clauses.empty())
    throw std::invalid_argument(std::string(figure) + " figure: no finite value to draw");
  std::string out = "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) out += (i ? ", \\\n     " : "") + clauses[i];
  return out + "\n";
}

// Rotates the x tic labels when the longest would not fit its slot of the plot width.
// The bottom margin then makes room (in character heights) for the slanted labels, the x label and
// a key below the plot, which gnuplot's own estimate leaves too little of.
std::string XticRotation(const std::vector<std::string>& labels, int figure_width_px,
                         bool has_xlabel, bool key_below) {
  std::size_t longest = 0;
  for (const auto& label : labels) longest = std::max(longest, label.size());
  const double slot_px =
      0.8 * figure_width_px / static_cast<double>(std::max<std::size_t>(1, labels.size()));
  if (7.0 * static_cast<double>(longest) <= 0.9 * slot_px) return "";
  const double margin = 1.0 + std::ceil(0.3 * static_cast<double>(longest)) +
                        (has_xlabel ? 1.5 : 0.0) + (key_below ? 2.5 : 0.0);
  return "set xtics rotate by 30 right\nset bmargin " +
         FormatNumber(margin, NumberFormat::General(3)) + "\n";
}

}  // namespace

GnuplotFigure BuildOatComparisonFigure(const OatComparisonData& d,
                                       const std::filesystem::path& stem) {
  const std::size_t n = d.levels.size();
  if (n == 0) throw std::invalid_argument("OAT comparison figure: no levels");
  if (d.curves.empty() && d.references.empty())
    throw std::invalid_argument("OAT comparison figure: no estimator");
  if (!d.level_labels.empty() && d.level_labels.size() != n)
    throw std::invalid_argument("figure data: 'level_labels' has the wrong size");
  RequireSize(n, d.line_true, "line_true", true);
  for (const OatCurve& k : d.curves) {
    RequireSize(n, k.rmse_vertical_m_s, "rmse_vertical_m_s");
    RequireSize(n, k.rmse_hspeed_m_s, "rmse_hspeed_m_s");
    RequireSize(n, k.rmse_vertical_ci_m_s, "rmse_vertical_ci_m_s", true);
    RequireSize(n, k.rmse_hspeed_ci_m_s, "rmse_hspeed_ci_m_s", true);
    RequireSize(n, k.line_estimated, "line_estimated", true);
  }
  const std::vector<std::string> labels =
      d.level_labels.empty() ? LevelLabels(d.levels) : d.level_labels;
  const bool categorical = !d.level_labels.empty() && d.factor_unit.empty();
  // Columns: 1 label, 2 index, 3 level, 4 true line, then per curve 5 columns from 5 + 5 k:
  // vertical, its CI, horizontal speed, its CI, estimated line.
  GnuplotData data{DataFileName(stem), "# label\tindex\tlevel\ttrue"};
  for (const OatCurve& k : d.curves) {
    const std::string name = DataText(k.label);
    data.content += "\tvertical " + name + "\tci\thspeed " + name + "\tci\testimated " + name;
  }
  data.content += "\n";
  for (std::size_t i = 0; i < n; ++i) {
    data.content += DataText(labels[i]) + "\t" + std::to_string(i) + "\t" + Num(d.levels[i]) +
                    "\t" + Num(At(d.line_true, i));
    for (const OatCurve& k : d.curves) {
      for (double v : {k.rmse_vertical_m_s[i], At(k.rmse_vertical_ci_m_s, i), k.rmse_hspeed_m_s[i],
                       At(k.rmse_hspeed_ci_m_s, i), At(k.line_estimated, i)}) {
        data.content += "\t" + Num(v);
      }
    }
    data.content += "\n";
  }
  const std::string file = GnuplotQuote(data.file_name, false);
  static constexpr const char* kColours[] = {kBlue, kOrange, kGreen, kPurple, kSky, kVermillion};
  auto colour = [](std::size_t k) { return std::string(kColours[k % 6]); };
  const int width_px = 1500;
  std::string c = kCommonStyle;
  c += "set multiplot layout 1,3 title " + Q(d.title) + "\n";
  c += "set xlabel " + Q(categorical ? d.factor : AxisLabel(d.factor, d.factor_unit)) + "\n";
  c += "set xrange [-0.4:" + std::to_string(n) + "-0.6]\n";
  c += "set xtics " + TicList(labels) + "\n";
  const std::string rotation = XticRotation(labels, width_px / 3, true, true);
  c += rotation.empty() ? "set bmargin 8\n" : rotation;
  c += "set grid noxtics ytics\n";
  c += "set key below center horizontal Left reverse samplen 2 height 0.6 font ',10'\n";
  const std::string curve_style =
      categorical ? " with yerrorbars pt 7 ps 1.1 lw 1.5" : " with yerrorlines pt 7 ps 1.0 lw 1.8";
  const std::string plain_style =
      categorical ? " with points pt 7 ps 1.1" : " with linespoints pt 7 ps 1.0 lw 1.8";
  // One panel of an RMSE: column offset 0 (vertical) or 2 (horizontal speed).
  auto rmse_panel = [&](const std::string& quantity, int offset, bool vertical) {
    std::string p = "set title " + Q(quantity) + "\nset ylabel " + Q(AxisLabel(quantity, "m/s")) +
                    "\nset yrange [0:*]\n";
    std::vector<std::string> clauses;
    for (std::size_t k = 0; k < d.curves.size(); ++k) {
      const OatCurve& cv = d.curves[k];
      const auto& mean = vertical ? cv.rmse_vertical_m_s : cv.rmse_hspeed_m_s;
      const auto& ci = vertical ? cv.rmse_vertical_ci_m_s : cv.rmse_hspeed_ci_m_s;
      if (!AnyFinite(mean)) continue;
      const int col = 5 + 5 * static_cast<int>(k) + offset;
      clauses.push_back(
          file + " using 2:" + std::to_string(col) +
          (AnyFinitePair(mean, ci) ? ":" + std::to_string(col + 1) + curve_style : plain_style) +
          " lc rgb " + colour(k) + " title " + Q(cv.label));
    }
    for (const OatReference& r : d.references) {
      const double v = vertical ? r.rmse_vertical_m_s : r.rmse_hspeed_m_s;
      if (!std::isfinite(v)) continue;
      clauses.push_back(Num(v) + " with lines dt 2 lw 1.5 lc rgb '#404040' title " +
                        Q(r.label + " (not reached)"));
    }
    return p + Plot(clauses, "OAT comparison");
  };
  c += rmse_panel("vertical RMSE", 0, true);
  c += rmse_panel("horizontal speed RMSE", 2, false);
  std::vector<std::string> line_clauses;
  for (std::size_t k = 0; k < d.curves.size(); ++k) {
    if (!AnyFinite(d.curves[k].line_estimated)) continue;
    line_clauses.push_back(file + " using 2:" + std::to_string(9 + 5 * static_cast<int>(k)) +
                           plain_style + " lc rgb " + colour(k) + " title " + Q(d.curves[k].label));
  }
  if (AnyFinite(d.line_true)) {
    line_clauses.push_back(file + " using 2:4 with " +
                           (categorical ? "points pt 6 ps 1.6 lw 2" : "lines lw 2 dt 2") +
                           " lc rgb '#000000' title 'true'");
  }
  if (!line_clauses.empty()) {
    c += "set title " + Q(d.line_quantity + ", estimated and true") + "\nset ylabel " +
         Q(AxisLabel(d.line_quantity, d.line_unit)) + "\nset yrange [*:*]\n";
    c += Plot(line_clauses, "OAT comparison");
  }
  c += "unset multiplot\n";
  return MakeFigure(stem, d.title, std::move(c), std::move(data), width_px, 560);
}

std::vector<TornadoBar> RankTornadoBars(const TornadoFigureData& d) {
  std::vector<TornadoBar> bars = d.bars;
  auto range = [](const TornadoBar& b) {
    const double r = std::abs(b.value_high - b.value_low);
    return std::isfinite(r) ? r : -1.0;
  };
  std::stable_sort(bars.begin(), bars.end(),
                   [&](const TornadoBar& a, const TornadoBar& b) { return range(a) > range(b); });
  return bars;
}

GnuplotFigure BuildTornadoFigure(const TornadoFigureData& d, const std::filesystem::path& stem) {
  if (d.bars.empty()) throw std::invalid_argument("tornado figure: no factors");
  const std::vector<TornadoBar> bars = RankTornadoBars(d);
  const std::size_t n = bars.size();
  GnuplotData data{DataFileName(stem),
                   "# factor\ty\tvalue_low\tvalue_high\tbaseline\tlevel_at_low\tlevel_at_high\n"};
  std::vector<std::string> labels(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t y = n - 1 - i;  // largest range on top
    const TornadoBar& b = bars[i];
    labels[y] = b.factor;
    data.content += DataText(b.factor) + "\t" + std::to_string(y) + "\t" +
                    Num(std::min(b.value_low, b.value_high)) + "\t" +
                    Num(std::max(b.value_low, b.value_high)) + "\t" + Num(d.baseline) + "\t" +
                    DataText(b.value_low <= b.value_high ? b.level_at_low : b.level_at_high) +
                    "\t" +
                    DataText(b.value_low <= b.value_high ? b.level_at_high : b.level_at_low) + "\n";
  }
  const std::string file = GnuplotQuote(data.file_name, false);
  std::string c = kCommonStyle;
  c += "set title " + Q(d.title) + "\n";
  c += "set xlabel " + Q(AxisLabel(d.metric, d.metric_unit)) + "\n";
  c += "set yrange [-0.6:" + std::to_string(n) + "-0.4]\n";
  c += "set ytics " + TicList(labels) + " noenhanced\n";
  c += "set grid xtics noytics\n";
  c += "set key below center horizontal reverse Left samplen 3 height 0.6\n";
  c += "set style fill solid 0.9 border lc rgb '#303030'\n";
  if (std::isfinite(d.baseline)) {
    c += "set arrow 1 from " + Num(d.baseline) + ", graph 0 to " + Num(d.baseline) +
         ", graph 1 nohead dt 2 lw 1.5 lc rgb '#000000' front\n";
  }
  bool any_bar = false, any_low_label = false, any_high_label = false;
  for (const TornadoBar& b : bars) {
    if (!std::isfinite(b.value_low) || !std::isfinite(b.value_high)) continue;
    any_bar = true;
    any_low_label = any_low_label || !b.level_at_low.empty();
    any_high_label = any_high_label || !b.level_at_high.empty();
  }
  if (!any_bar) throw std::invalid_argument("tornado figure: no factor with a finite range");
  // An explicit x range, so that a metric no factor moves (every bar of zero width at one value)
  // still has an axis instead of gnuplot's "empty x range".
  double lo = std::isfinite(d.baseline) ? d.baseline : std::numeric_limits<double>::infinity();
  double hi = std::isfinite(d.baseline) ? d.baseline : -std::numeric_limits<double>::infinity();
  for (const TornadoBar& b : bars) {
    for (double v : {b.value_low, b.value_high}) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  const double pad = hi > lo ? 0.3 * (hi - lo) : std::max(0.05 * std::abs(lo), 1e-3);
  c += "set xrange [" + Num(lo - pad) + ":" + Num(hi + pad) + "]\n";
  std::vector<std::string> clauses = {
      file + " using (($3+$4)/2):2:3:4:($2-0.3):($2+0.3) with boxxyerror lc rgb " +
      std::string(kBlue) + " title 'range over the levels'"};
  // Both ends' labels come from columns 6 and 7 (already swapped when value_low > value_high).
  if (any_low_label || any_high_label) {
    clauses.push_back(file +
                      " using 3:2:6 with labels right offset -0.6,0 font ',10' noenhanced notitle");
    clauses.push_back(file +
                      " using 4:2:7 with labels left offset 0.6,0 font ',10' noenhanced notitle");
  }
  if (std::isfinite(d.baseline)) {
    clauses.push_back("NaN with lines dt 2 lw 1.5 lc rgb '#000000' title " +
                      Q("all nominal: " + FormatNumber(d.baseline, NumberFormat::General(4)) +
                        (d.metric_unit.empty() ? "" : " " + d.metric_unit)));
  }
  c += Plot(clauses, "tornado");

  return MakeFigure(stem, d.title, std::move(c), std::move(data), 900,
                    static_cast<int>(std::max<std::size_t>(380, 170 + 46 * n)));
}

GnuplotFigure BuildHeatmapFigure(const HeatmapFigureData& d, const std::filesystem::path& stem) {
  const std::size_t nx = d.x_levels.size(), ny = d.y_levels.size();
  if (nx == 0 || ny == 0) throw std::invalid_argument("heatmap figure: empty grid");
  RequireSize(nx * ny, d.value, "value");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : d.value) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) throw std::invalid_argument("heatmap figure: no finite value");
  const bool show_values = nx * ny <= 196;
  const NumberFormat value_format = NumberFormat::General(3);
  GnuplotData data{DataFileName(stem), "# ix\tiy\tx\ty\tvalue\ttext\ttext_color\n"};
  GnuplotData missing{DataFileName(stem, "_missing"), "# ix\tiy\n"};
  bool any_missing = false;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const double v = d.value[iy * nx + ix];
      if (!std::isfinite(v)) {
        missing.content += std::to_string(ix) + "\t" + std::to_string(iy) + "\n";
        any_missing = true;
        continue;
      }
      const double t = hi > lo ? (v - lo) / (hi - lo) : 0.0;
      data.content += std::to_string(ix) + "\t" + std::to_string(iy) + "\t" + Num(d.x_levels[ix]) +
                      "\t" + Num(d.y_levels[iy]) + "\t" + Num(v) + "\t" +
                      DataText(FormatNumber(v, value_format)) + "\t" +
                      (t > 0.62 ? "16777215" : "0") + "\n";
    }
  }
  const std::vector<std::string> x_labels = LevelLabels(d.x_levels),
                                 y_labels = LevelLabels(d.y_levels);
  const std::string file = GnuplotQuote(data.file_name, false);
  std::string c = kCommonStyle;
  c += "unset grid\n";
  c += "set title " + Q(d.title) + "\n";
  c += "set xlabel " + Q(AxisLabel(d.x_factor, d.x_unit)) + "\n";
  c += "set ylabel " + Q(AxisLabel(d.y_factor, d.y_unit)) + "\n";
  c += "set cblabel " + Q(AxisLabel(d.metric, d.metric_unit)) + "\n";
  c += "set xrange [-0.5:" + std::to_string(nx) + "-0.5]\nset yrange [-0.5:" + std::to_string(ny) +
       "-0.5]\n";
  const int width_px = static_cast<int>(std::clamp<std::size_t>(260 + 70 * nx, 700, 1200));
  c += "set xtics " + TicList(x_labels) + "\nset ytics " + TicList(y_labels) + "\n";
  c += XticRotation(x_labels, width_px, true, false);
  c += "set cbrange [" + Num(lo) + ":" + Num(hi > lo ? hi : lo + 1.0) + "]\n";
  c += "set cbtics out nomirror\n";
  // ColorBrewer YlOrRd (Brewer 2003), sequential: light = low, dark = high.
  c += "set palette defined (0 '#ffffcc', 0.2 '#fed976', 0.4 '#feb24c', 0.6 '#fd8d3c', 0.8 "
       "'#f03b20', 1 '#bd0026')\n";
  c += "set style fill solid 1.0 noborder\n";
  c += "unset key\n";
  std::vector<std::string> clauses = {
      file + " using 1:2:(0.5):(0.5):5 with boxxyerror lc palette notitle"};
  if (show_values) {
    clauses.push_back(file + " using 1:2:6:7 with labels tc rgb variable font '," +
                      std::string(nx > 8 ? "9" : "11") + "' noenhanced notitle");
  }
  if (any_missing) {
    // Cells without a value (no successful run) are grey and marked "n/a".
    const std::string missing_file = GnuplotQuote(missing.file_name, false);
    clauses.push_back(missing_file +
                      " using 1:2:(0.5):(0.5) with boxxyerror fc rgb '#d0d0d0' notitle");
    clauses.push_back(missing_file +
                      " using 1:2:('n/a') with labels tc rgb '#404040' font ',10' notitle");
  }
  c += Plot(clauses, "heatmap");

  GnuplotFigure figure =
      MakeFigure(stem, d.title, std::move(c), std::move(data), width_px,
                 static_cast<int>(std::clamp<std::size_t>(180 + 50 * ny, 520, 1000)));
  if (any_missing) figure.data.push_back(std::move(missing));
  return figure;
}

GnuplotFigure BuildScatterFigure(const ScatterFigureData& d, const std::filesystem::path& stem) {
  const std::size_t k = d.factors.size(), n = d.y.size();
  if (k == 0 || n == 0) throw std::invalid_argument("scatter figure: no factor or no point");
  if (d.x.size() != k || d.factor_units.size() != k)
    throw std::invalid_argument("figure data: one x vector and unit per factor needed");
  for (const auto& x : d.x) RequireSize(n, x, "x");
  if (!AnyFinite(d.y)) throw std::invalid_argument("scatter figure: no finite value to draw");
  GnuplotData data{DataFileName(stem), "# y"};
  for (const auto& f : d.factors) data.content += "\t" + DataText(f);
  data.content += "\n";
  for (std::size_t p = 0; p < n; ++p) {
    data.content += Num(d.y[p]);
    for (std::size_t f = 0; f < k; ++f) data.content += "\t" + Num(d.x[f][p]);
    data.content += "\n";
  }
  const std::string file = GnuplotQuote(data.file_name, false);
  const std::size_t columns = std::min<std::size_t>(k, 3), rows = (k + columns - 1) / columns;
  std::string c = kCommonStyle;
  c += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns) + " title " +
       Q(d.title) + "\n";
  c += "set ylabel " + Q(AxisLabel(d.metric, d.metric_unit)) + "\nunset key\n";
  for (std::size_t f = 0; f < k; ++f) {
    c += "set xlabel " + Q(AxisLabel(d.factors[f], d.factor_units[f])) + "\n";
    c += Plot({file + " using " + std::to_string(f + 2) + ":1 with points pt 7 ps 0.6 lc rgb " +
               std::string(kBlue) + " notitle"},
              "scatter");
  }
  c += "unset multiplot\n";
  return MakeFigure(stem, d.title, std::move(c), std::move(data),
                    static_cast<int>(420 * columns + 80), static_cast<int>(340 * rows + 60));
}

GnuplotFigure BuildSobolFigure(const SobolFigureData& d, const std::filesystem::path& stem) {
  const std::size_t n = d.bars.size();
  if (n == 0) throw std::invalid_argument("Sobol figure: no factors");
  GnuplotData data{DataFileName(stem),
                   "# factor\tindex\tS1\tS1_low\tS1_high\tST\tST_low\tST_high\n"};
  double y_lo = 0.0, y_hi = 0.0;
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < n; ++i) {
    const SobolBar& b = d.bars[i];
    labels.push_back(b.factor);
    for (double v : {b.s1, b.s1_low, b.s1_high, b.st, b.st_low, b.st_high}) {
      if (!std::isfinite(v)) continue;
      y_lo = std::min(y_lo, v);
      y_hi = std::max(y_hi, v);
    }
    data.content += DataText(b.factor) + "\t" + std::to_string(i) + "\t" + Num(b.s1) + "\t" +
                    Num(b.s1_low) + "\t" + Num(b.s1_high) + "\t" + Num(b.st) + "\t" +
                    Num(b.st_low) + "\t" + Num(b.st_high) + "\n";
  }
  y_hi = std::max(y_hi, 0.05);
  const double pad = 0.08 * (y_hi - y_lo);
  const std::string file = GnuplotQuote(data.file_name, false);
  const std::string ci =
      FormatNumber(100.0 * d.confidence_level, NumberFormat::General(3)) + "% CI";
  std::string c = kCommonStyle;
  c += "set title " + Q(d.title) + "\n";
  c += "set ylabel " + Q(AxisLabel("Sobol index", "")) + "\n";
  c += "set xrange [-0.6:" + std::to_string(n) + "-0.4]\n";
  c += "set yrange [" + Num(y_lo < 0 ? y_lo - pad : 0.0) + ":" + Num(y_hi + pad) + "]\n";
  const int width_px = static_cast<int>(std::clamp<std::size_t>(300 + 90 * n, 700, 1400));
  c += "set xtics " + TicList(labels) + " noenhanced\n";
  c += XticRotation(labels, width_px, false, true);
  c += "set grid noxtics ytics\n";
  c += "set xzeroaxis lt 1 lc rgb '#404040'\n";
  c += "set key below center horizontal reverse Left samplen 3 height 0.6\n";
  c += "set style fill solid 0.9 border lc rgb '#303030'\n";
  c += "set boxwidth 0.36 absolute\n";
  std::vector<double> s1, s1_low, s1_high, st, st_low, st_high;
  for (const SobolBar& b : d.bars) {
    s1.push_back(b.s1);
    s1_low.push_back(b.s1_low);
    s1_high.push_back(b.s1_high);
    st.push_back(b.st);
    st_low.push_back(b.st_low);
    st_high.push_back(b.st_high);
  }
  std::vector<std::string> clauses;
  const std::string vectors = " with vectors heads size screen 0.006,90 lw 1 lc rgb '#202020' ";
  if (AnyFinite(s1)) {
    clauses.push_back(file + " using ($2-0.19):3 with boxes lc rgb " + std::string(kBlue) +
                      " title 'S1 (first order)'");
  }
  if (AnyFinite(st)) {
    clauses.push_back(file + " using ($2+0.19):6 with boxes lc rgb " + std::string(kOrange) +
                      " title 'ST (total)'");
  }
  if (clauses.empty()) throw std::invalid_argument("Sobol figure: no finite index to draw");
  std::string ci_title = "title " + Q(ci);
  if (AnyFinitePair(s1_low, s1_high)) {
    clauses.push_back(file + " using ($2-0.19):4:(0):($5-$4)" + vectors + ci_title);
    ci_title = "notitle";
  }
  if (AnyFinitePair(st_low, st_high))
    clauses.push_back(file + " using ($2+0.19):7:(0):($8-$7)" + vectors + ci_title);
  c += Plot(clauses, "Sobol");

  return MakeFigure(stem, d.title, std::move(c), std::move(data), width_px, 540);
}

namespace {

struct Box {
  double x0, y0, x1, y1;
  double Overlap(const Box& o) const {
    const double w = std::min(x1, o.x1) - std::max(x0, o.x0);
    const double h = std::min(y1, o.y1) - std::max(y0, o.y0);
    return (w > 0 && h > 0) ? w * h : 0.0;
  }
};

}  // namespace

GnuplotFigure BuildMorrisFigure(const MorrisFigureData& d, const std::filesystem::path& stem) {
  const std::size_t n = d.points.size();
  if (n == 0) throw std::invalid_argument("Morris figure: no factors");
  double x_max = 0.0, y_max = 0.0;
  for (const auto& p : d.points) {
    if (std::isfinite(p.mu_star)) x_max = std::max(x_max, p.mu_star);
    if (std::isfinite(p.sigma)) y_max = std::max(y_max, p.sigma);
  }
  if (std::none_of(d.points.begin(), d.points.end(), [](const MorrisPoint& p) {
        return std::isfinite(p.mu_star) && std::isfinite(p.sigma);
      })) {
    throw std::invalid_argument("Morris figure: no factor with finite mu* and sigma");
  }
  if (x_max <= 0.0) x_max = 1.0;
  if (y_max <= 0.0) y_max = 1.0;
  x_max *= 1.18;
  y_max *= 1.18;

  // Fixed plot area (screen fractions) so that label boxes can be laid out in pixels.
  const int width = 900, height = 620;
  const double left = 0.11, right = 0.97, bottom = 0.14, top = 0.90;
  const double area_w = (right - left) * width, area_h = (top - bottom) * height;
  auto to_px = [&](double x, double y) {
    return std::pair<double, double>{x / x_max * area_w, y / y_max * area_h};
  };
  const double char_w = 6.6, text_h = 14.0, marker = 6.0, gap = 11.0;

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::hypot(d.points[a].mu_star, d.points[a].sigma) >
           std::hypot(d.points[b].mu_star, d.points[b].sigma);
  });
  std::vector<Box> obstacles;
  for (const auto& p : d.points) {
    if (!std::isfinite(p.mu_star) || !std::isfinite(p.sigma)) continue;
    const auto [px, py] = to_px(p.mu_star, p.sigma);
    obstacles.push_back({px - marker, py - marker, px + marker, py + marker});
  }
  // Greedy label placement (largest effects first): beside the point if there is room, else further
  // out on rings of 12 directions with a leader line; a label that cannot be placed without
  // touching another label, a point or the plot border is left out, and the figure says how many
  // were.
  struct Candidate {
    double dx, dy;        // px from the point to the label anchor
    const char* justify;  // left | right | center
    bool leader;
  };
  std::vector<Candidate> candidates = {{gap, 0, "left", false},
                                       {-gap, 0, "right", false},
                                       {0, text_h, "center", false},
                                       {0, -text_h, "center", false},
                                       {gap, text_h * 0.8, "left", false},
                                       {gap, -text_h * 0.8, "left", false},
                                       {-gap, text_h * 0.8, "right", false},
                                       {-gap, -text_h * 0.8, "right", false}};
  for (int ring = 1; ring <= 5; ++ring) {
    const double r = gap + 22.0 * ring;
    for (int k = 0; k < 12; ++k) {
      const double angle = 2.0 * kPi * k / 12.0;
      const double cx = std::cos(angle), cy = std::sin(angle);
      const char* justify = cx > 0.3 ? "left" : cx < -0.3 ? "right" : "center";
      candidates.push_back({r * cx, r * cy, justify, true});
    }
  }
  const Box area{0, 0, area_w, area_h};
  std::string labels;
  int label_id = 1;
  std::size_t unlabelled = 0;
  for (std::size_t idx : order) {
    const MorrisPoint& p = d.points[idx];
    if (!std::isfinite(p.mu_star) || !std::isfinite(p.sigma)) continue;
    const auto [px, py] = to_px(p.mu_star, p.sigma);
    const double w = char_w * static_cast<double>(p.factor.size());
    const Candidate* chosen = nullptr;
    Box chosen_box{};
    for (const Candidate& cand : candidates) {
      const double ax = px + cand.dx, ay = py + cand.dy;
      const double x0 = cand.justify[0] == 'l' ? ax : cand.justify[0] == 'r' ? ax - w : ax - w / 2;
      const Box box{x0 - 3.0, ay - text_h / 2 - 1.0, x0 + w + 3.0, ay + text_h / 2 + 1.0};
      bool free = area.Overlap(box) >= 0.999 * (box.x1 - box.x0) * (box.y1 - box.y0);
      for (std::size_t o = 0; free && o < obstacles.size(); ++o)
        free = obstacles[o].Overlap(box) <= 0.0;
      if (free) {
        chosen = &cand;
        chosen_box = box;
        break;
      }
    }
    if (chosen == nullptr) {
      ++unlabelled;
      continue;
    }
    obstacles.push_back(chosen_box);
    auto to_data = [&](double x_px, double y_px) {
      return Num(x_px / area_w * x_max) + ", " + Num(y_px / area_h * y_max);
    };
    labels += "set label " + std::to_string(label_id++) + " " + GnuplotQuote(p.factor, false) +
              " at " + to_data(px + chosen->dx, py + chosen->dy) + " " + chosen->justify +
              " front noenhanced font ',11'\n";
    if (chosen->leader) {
      const double len = std::hypot(chosen->dx, chosen->dy);
      const double ux = chosen->dx / len, uy = chosen->dy / len;
      labels += "set arrow from " + to_data(px + 6.0 * ux, py + 6.0 * uy) + " to " +
                to_data(px + chosen->dx - 3.0 * ux, py + chosen->dy - 3.0 * uy) +
                " nohead lw 0.8 lc rgb '#909090' back\n";
    }
  }
  if (unlabelled > 0) {
    labels += "set label " + std::to_string(label_id++) + " " +
              GnuplotQuote(std::to_string(unlabelled) + " crowded factor" +
                               (unlabelled > 1 ? "s" : "") + " not labelled: see the table",
                           false) +
              " at screen " + Num(right) +
              ", screen 0.025 right noenhanced font ',10' tc rgb '#505050'\n";
  }

  GnuplotData data{DataFileName(stem), "# factor\tmu_star\tsigma\n"};
  for (const auto& p : d.points)
    data.content += DataText(p.factor) + "\t" + Num(p.mu_star) + "\t" + Num(p.sigma) + "\n";
  const std::string file = GnuplotQuote(data.file_name, false);
  std::string c = kCommonStyle;
  c += "set title " + Q(d.title) + "\n";
  c += "set xlabel " + Q(AxisLabel("\u03bc* of " + d.metric, d.metric_unit)) + "\n";
  c += "set ylabel " + Q(AxisLabel("\u03c3 of " + d.metric, d.metric_unit)) + "\n";
  c += "set lmargin at screen " + Num(left) + "\nset rmargin at screen " + Num(right) + "\n";
  c += "set bmargin at screen " + Num(bottom) + "\nset tmargin at screen " + Num(top) + "\n";
  c += "set xrange [0:" + Num(x_max) + "]\nset yrange [0:" + Num(y_max) + "]\n";
  c += "unset key\n";
  // The sigma = mu* reference line, labelled where it leaves the plot.
  const double diag_end = std::min(x_max, y_max);
  c += "set label " + std::to_string(label_id) + " " + GnuplotQuote("\u03c3 = \u03bc*", false) +
       " at " + Num(diag_end * 0.97) + ", " + Num(diag_end * 0.97) +
       " right offset -0.5,0 tc rgb '#707070' font ',10'\n";
  c += labels;
  c += "plot x with lines dt 2 lw 1.5 lc rgb '#808080' notitle, \\\n";
  c += "     " + file + " using 2:3 with points pt 7 ps 1.3 lc rgb " + std::string(kBlue) +
       " notitle\n";

  return MakeFigure(stem, d.title, std::move(c), std::move(data), width, height);
}

GnuplotFigure BuildWindFigure(const WindFigureData& d, const std::filesystem::path& stem) {
  const std::size_t n = d.t_s.size();
  if (n < 2) throw std::invalid_argument("wind figure: fewer than two samples");
  if (d.true_wind_ned_m_s.size() != n)
    throw std::invalid_argument("wind figure: truth length differs from time");
  for (const auto& e : d.estimates) {
    if (e.wind_ned_m_s.size() != n)
      throw std::invalid_argument("wind figure: '" + e.label + "' length differs");
  }
  const std::size_t stride =
      std::max<std::size_t>(1, (n + d.max_points - 1) / std::max<std::size_t>(1, d.max_points));
  GnuplotData data{DataFileName(stem), "# t_s\ttrue_n\ttrue_e\ttrue_d"};
  for (const auto& e : d.estimates)
    data.content += "\t" + e.label + "_n\t" + e.label + "_e\t" + e.label + "_d";
  data.content += "\n";
  for (std::size_t i = 0; i < n; i += stride) {
    data.content += Num(d.t_s[i]);
    for (int k = 0; k < 3; ++k) data.content += "\t" + Num(d.true_wind_ned_m_s[i](k));
    for (const auto& e : d.estimates) {
      for (int k = 0; k < 3; ++k) data.content += "\t" + Num(e.wind_ned_m_s[i](k));
    }
    data.content += "\n";
  }
  const char* colors[] = {kVermillion, kBlue, kGreen, kOrange, kPurple, kSky};
  const char* components[] = {"north wind", "east wind", "down wind"};
  const std::string file = GnuplotQuote(data.file_name, false);
  std::string c = kCommonStyle;
  c += "set multiplot title " + Q(d.title) + "\n";
  c += "set lmargin at screen 0.10\nset rmargin at screen 0.97\n";
  c += "set xrange [" + Num(d.t_s.front()) + ":" + Num(d.t_s.back()) + "]\n";
  c += "set key at screen 0.97, screen 0.945 right top horizontal reverse Left samplen 3 width 2\n";
  c += "set offsets 0, 0, graph 0.06, graph 0.06\nset ytics 5\nset autoscale y\nset ytics "
       "autofreq\n";
  const double top = 0.89, bottom = 0.09, gap = 0.025;
  const double h = (top - bottom - 2 * gap) / 3.0;
  for (int k = 0; k < 3; ++k) {
    const double panel_top = top - k * (h + gap);
    c += "set tmargin at screen " + Num(panel_top) + "\nset bmargin at screen " +
         Num(panel_top - h) + "\n";
    // The y label at a fixed screen position, so that the three panels' labels line up.
    c += "unset label\nset label 1 " + Q(AxisLabel(components[k], "m/s")) +
         " at screen 0.025, screen " + Num(panel_top - h / 2) + " center rotate by 90\n";
    if (k < 2) {
      c += "set format x ''\nunset xlabel\n";
    } else {
      c += "set format x '%g'\nset xlabel " + Q(AxisLabel("time", "s")) + "\n";
    }
    if (k == 1) c += "unset key\n";
    // Only the rows written (every stride-th) count.
    std::vector<double> truth, series;
    for (std::size_t i = 0; i < n; i += stride) truth.push_back(d.true_wind_ned_m_s[i](k));
    if (!AnyFinite(truth)) throw std::invalid_argument("wind figure: no finite true wind");
    std::vector<std::string> clauses = {file + " using 1:" + std::to_string(2 + k) +
                                        " with lines lw 1.6 lc rgb '#000000' title 'true'"};
    for (std::size_t e = 0; e < d.estimates.size(); ++e) {
      series.clear();
      for (std::size_t i = 0; i < n; i += stride)
        series.push_back(d.estimates[e].wind_ned_m_s[i](k));
      if (!AnyFinite(series)) continue;
      clauses.push_back(file + " using 1:" + std::to_string(5 + 3 * e + k) +
                        " with lines lw 1.3 lc rgb " + colors[e % 6] + " title " +
                        Q(d.estimates[e].label));
    }
    c += Plot(clauses, "wind");
  }
  c += "unset multiplot\n";

  return MakeFigure(stem, d.title, std::move(c), std::move(data), 900, 780);
}

namespace {

// Every stride-th index of n samples so that at most max_points are kept (the last one included).
std::vector<std::size_t> ThinnedIndices(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const std::size_t stride =
      max_points == 0 ? 1 : std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  for (std::size_t i = 0; i < n; i += stride) out.push_back(i);
  if (out.back() != n - 1) out.push_back(n - 1);
  return out;
}

// A data file of columns (t first), rows at `rows`; the header names them.
GnuplotData SeriesData(const std::filesystem::path& stem, const std::string& label,
                       const std::vector<std::string>& names,
                       const std::vector<const std::vector<double>*>& columns,
                       std::size_t max_points) {
  GnuplotData data{DataFileName(stem, "_" + label), "#"};
  for (std::size_t c = 0; c < names.size(); ++c) data.content += (c ? "\t" : " ") + names[c];
  data.content += "\n";
  const std::size_t n = columns.front()->size();
  for (std::size_t i : ThinnedIndices(n, max_points)) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      data.content += (c ? "\t" : "") + Num((*columns[c])[i]);
    }
    data.content += "\n";
  }
  return data;
}

void CheckFlightSeries(const FlightFigureData& d) {
  const FlightTruth& t = d.truth;
  const std::size_t n = t.t_s.size();
  for (const auto* v : {&t.wn_m_s, &t.we_m_s, &t.wd_m_s}) RequireSize(n, *v, "truth wind");
  for (const auto* v : {&t.wn_profile_m_s, &t.we_profile_m_s, &t.wd_profile_m_s})
    RequireSize(n, *v, "truth wind profile", true);
  for (const auto* v : {&t.alpha_rad, &t.beta_rad}) RequireSize(n, *v, "truth air data", true);
  for (const FlightSeries& e : d.estimators) {
    const std::size_t m = e.t_s.size();
    for (const auto* v : {&e.wn_m_s, &e.we_m_s, &e.wd_m_s}) RequireSize(m, *v, e.label.c_str());
    for (const auto* v : {&e.alpha_rad, &e.beta_rad}) RequireSize(m, *v, e.label.c_str(), true);
  }
}

// The time range of every series, for a common x axis.
std::pair<double, double> FlightTimeRange(const FlightFigureData& d) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](const std::vector<double>& t) {
    for (double v : t) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  };
  take(d.truth.t_s);
  for (const FlightSeries& e : d.estimators) take(e.t_s);
  if (!(hi > lo)) throw std::invalid_argument("flight figure: fewer than two distinct times");
  return {lo, hi};
}

// The finite values a panel draws (scaled), for its y range.
struct PanelValues {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(const std::vector<double>& v, double scale) {
    for (double x : v) {
      if (!std::isfinite(x)) continue;
      lo = std::min(lo, x * scale);
      hi = std::max(hi, x * scale);
    }
  }
  // gnuplot's autoscale, except for a constant panel, which gnuplot would warn about ("empty y
  // range"): a range of +-1 (or 5 %) about the value.
  std::string Range() const {
    if (!(hi - lo > 1e-12 * std::max(1.0, std::fabs(hi)))) {
      const double half = std::max(1.0, 0.05 * std::fabs(hi));
      return "set yrange [" + Num(hi - half) + ":" + Num(hi + half) + "]\n";
    }
    return "set autoscale y\n";
  }
};

// Stacked panels sharing the time axis: panel k gets `clauses[k]`, its y range from `values[k]`.
std::string StackedPanels(const FlightFigureData& d, const std::string& title,
                          const std::vector<std::string>& ylabels,
                          const std::vector<std::vector<std::string>>& clauses,
                          const std::vector<PanelValues>& values, const char* figure) {
  const auto [t0, t1] = FlightTimeRange(d);
  std::string c = kCommonStyle;
  c += "set multiplot title " + Q(title) + "\n";
  c += "set lmargin at screen 0.10\nset rmargin at screen 0.97\n";
  c += "set xrange [" + Num(t0) + ":" + Num(t1) + "]\n";
  c += "set key at screen 0.97, screen 0.945 right top horizontal reverse Left samplen 3 width 2\n";
  c += "set offsets 0, 0, graph 0.06, graph 0.06\nset ytics autofreq\n";
  const std::size_t panels = ylabels.size();
  const double top = 0.89, bottom = 0.09, gap = 0.025;
  const double h =
      (top - bottom - static_cast<double>(panels - 1) * gap) / static_cast<double>(panels);
  for (std::size_t k = 0; k < panels; ++k) {
    const double panel_top = top - static_cast<double>(k) * (h + gap);
    c += "set tmargin at screen " + Num(panel_top) + "\nset bmargin at screen " +
         Num(panel_top - h) + "\n";
    c += "unset label\nset label 1 " + Q(ylabels[k]) + " at screen 0.025, screen " +
         Num(panel_top - h / 2) + " center rotate by 90\n";
    if (k + 1 < panels) {
      c += "set format x ''\nunset xlabel\n";
    } else {
      c += "set format x '%g'\nset xlabel " + Q(AxisLabel("time", "s")) + "\n";
    }
    if (k == 1) c += "unset key\n";
    c += values[k].Range();
    c += Plot(clauses[k], figure);
  }
  c += "unset multiplot\n";
  return c;
}

const char* const kSeriesColors[] = {kVermillion, kBlue, kGreen, kOrange, kPurple, kSky};

// The clauses and y ranges of stacked panels, filled one data file at a time.
struct Panels {
  std::vector<std::vector<std::string>> clauses;
  std::vector<PanelValues> values;
  explicit Panels(std::size_t n) : clauses(n), values(n) {}

  // For each panel k whose series[k] has a finite value: the clause plotting column
  // first_column + k of `file` with `style` (gnuplot's "lw ... lc ... title ..."), in degrees
  // (the column is in radians) when `degrees`.
  void Add(const std::string& file, const std::vector<const std::vector<double>*>& series,
           std::size_t first_column, bool degrees, const std::string& style) {
    for (std::size_t k = 0; k < series.size(); ++k) {
      if (!AnyFinite(*series[k])) continue;
      const std::string column = std::to_string(first_column + k);
      values[k].Add(*series[k], degrees ? 180.0 / kPi : 1.0);
      clauses[k].push_back(
          file + (degrees ? " using 1:(column(" + column + ") * 180 / pi)" : " using 1:" + column) +
          " with lines " + style);
    }
  }
};

// Adds the data file of `label` (columns `names` of `columns`, time first) to the figure and
// returns its quoted name for the plot clauses.
std::string AddSeriesFile(GnuplotFigure* figure, const FlightFigureData& d,
                          const std::filesystem::path& stem, const std::string& label,
                          const std::vector<std::string>& names,
                          const std::vector<const std::vector<double>*>& columns) {
  figure->data.push_back(SeriesData(stem, label, names, columns, d.max_points));
  return GnuplotQuote(figure->data.back().file_name, false);
}

// The style of the e-th estimator's line.
std::string EstimatorStyle(std::size_t e, const std::string& label) {
  return std::string("lw 1.2 lc rgb ") + kSeriesColors[e % 6] + " title " + Q(label);
}

}  // namespace

GnuplotFigure BuildFlightWindFigure(const FlightFigureData& d, const std::filesystem::path& stem) {
  CheckFlightSeries(d);
  GnuplotFigure figure;
  figure.stem = stem;
  figure.title = "wind over time: " + d.title;
  figure.width_px = 900;
  figure.height_px = 780;
  Panels panels(3);
  const FlightTruth& t = d.truth;
  if (!t.t_s.empty()) {
    const bool profile = !t.wn_profile_m_s.empty();
    std::vector<std::string> names = {"t_s", "wn_m_s", "we_m_s", "wd_m_s"};
    std::vector<const std::vector<double>*> cols = {&t.t_s, &t.wn_m_s, &t.we_m_s, &t.wd_m_s};
    if (profile) {
      names.insert(names.end(), {"wn_profile_m_s", "we_profile_m_s", "wd_profile_m_s"});
      cols.insert(cols.end(), {&t.wn_profile_m_s, &t.we_profile_m_s, &t.wd_profile_m_s});
    }
    const std::string file = AddSeriesFile(&figure, d, stem, "truth", names, cols);
    panels.Add(file, {&t.wn_m_s, &t.we_m_s, &t.wd_m_s}, 2, false,
               "lw 1.6 lc rgb '#000000' title 'true (total)'");
    if (profile) {
      panels.Add(file, {&t.wn_profile_m_s, &t.we_profile_m_s, &t.wd_profile_m_s}, 5, false,
                 "lw 1.6 dt 2 lc rgb '#808080' title 'true (profile)'");
    }
  }
  for (std::size_t e = 0; e < d.estimators.size(); ++e) {
    const FlightSeries& s = d.estimators[e];
    if (s.t_s.empty()) continue;
    const std::string file =
        AddSeriesFile(&figure, d, stem, s.label, {"t_s", "wn_m_s", "we_m_s", "wd_m_s"},
                      {&s.t_s, &s.wn_m_s, &s.we_m_s, &s.wd_m_s});
    panels.Add(file, {&s.wn_m_s, &s.we_m_s, &s.wd_m_s}, 2, false, EstimatorStyle(e, s.label));
  }
  figure.commands = StackedPanels(d, figure.title,
                                  {AxisLabel("north wind", "m/s"), AxisLabel("east wind", "m/s"),
                                   AxisLabel("down wind", "m/s")},
                                  panels.clauses, panels.values, "flight wind");
  return figure;
}

GnuplotFigure BuildFlightAirDataFigure(const FlightFigureData& d,
                                       const std::filesystem::path& stem) {
  CheckFlightSeries(d);
  GnuplotFigure figure;
  figure.stem = stem;
  figure.title = "angle of attack and sideslip over time: " + d.title;
  figure.width_px = 900;
  figure.height_px = 620;
  Panels panels(2);
  const FlightTruth& t = d.truth;
  if (!t.t_s.empty() && !t.alpha_rad.empty()) {
    const std::string file =
        AddSeriesFile(&figure, d, stem, "truth", {"t_s", "alpha_rad", "beta_rad"},
                      {&t.t_s, &t.alpha_rad, &t.beta_rad});
    panels.Add(file, {&t.alpha_rad, &t.beta_rad}, 2, true, "lw 1.6 lc rgb '#000000' title 'true'");
  }
  for (std::size_t e = 0; e < d.estimators.size(); ++e) {
    const FlightSeries& s = d.estimators[e];
    if (s.t_s.empty() || s.alpha_rad.empty()) continue;
    const std::string file =
        AddSeriesFile(&figure, d, stem, s.label, {"t_s", "alpha_rad", "beta_rad"},
                      {&s.t_s, &s.alpha_rad, &s.beta_rad});
    panels.Add(file, {&s.alpha_rad, &s.beta_rad}, 2, true, EstimatorStyle(e, s.label));
  }
  figure.commands = StackedPanels(
      d, figure.title, {AxisLabel("angle of attack", "deg"), AxisLabel("sideslip", "deg")},
      panels.clauses, panels.values, "flight air data");
  return figure;
}

}  // namespace aerosens::reports
