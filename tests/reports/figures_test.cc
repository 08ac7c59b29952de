// Figures: every figure type is drawn by the real gnuplot into valid, non-empty SVG and PNG files
// (checked by the SVG root element and the 8-byte PNG signature of the PNG specification,
// section 5.2), with its script and data beside it; gnuplot failures and a missing gnuplot are
// clear JobErrors that leave no figure behind.
#include "reports/figures.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/common/error.h"
#include "reports/gnuplot.h"

namespace aerosens::reports {
namespace {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class FiguresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("aerosens_figures_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Renders and checks the outputs; returns the SVG text.
  std::string RenderAndCheck(const GnuplotRunner& runner, const GnuplotFigure& figure) {
    const FigureFiles files = runner.Render(figure);
    const std::string svg = ReadAll(files.svg);
    const std::string png = ReadAll(files.png);
    EXPECT_TRUE(LooksLikeSvg(svg)) << files.svg;
    EXPECT_GT(svg.size(), 1000u);
    EXPECT_TRUE(LooksLikePng(png)) << files.png;
    EXPECT_GT(png.size(), 1000u);
    EXPECT_TRUE(std::filesystem::exists(files.script));
    for (const auto& data : files.data) EXPECT_GT(std::filesystem::file_size(data), 0u) << data;
    // Only the figure's own files: no temporary output left.
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
    }
    return svg;
  }

  std::filesystem::path dir_;
};

OatComparisonData Oat() {
  OatComparisonData d;
  d.title = "CL0 error: the estimators side by side";
  d.factor = "CL0 error";
  d.levels = {-0.15, -0.09, -0.03, 0.0, 0.03, 0.09, 0.15};
  OatCurve ekf;
  ekf.label = "EKF";
  ekf.rmse_vertical_m_s = {1.4, 0.9, 0.35, 0.2, 0.36, 0.92, 1.45};
  ekf.rmse_vertical_ci_m_s = {0.1, 0.08, 0.05, 0.04, 0.05, 0.08, 0.1};
  ekf.rmse_hspeed_m_s = {0.6, 0.45, 0.3, 0.28, 0.31, 0.47, 0.62};
  ekf.rmse_hspeed_ci_m_s = {0.05, 0.04, 0.03, 0.03, 0.03, 0.04, std::nan("")};
  ekf.line_estimated = {7.9, 6.5, 5.1, 4.4, 3.7, 2.3, 0.9};
  OatCurve amae = ekf;
  amae.label = "EKF+AMAE";
  for (double& v : amae.rmse_vertical_m_s) v += 0.1;
  d.curves = {ekf, amae};
  d.references = {{"direct", 0.48, 0.8}};
  d.line_quantity = "mean alpha";
  d.line_unit = "deg";
  d.line_true = {4.4, 4.4, 4.4, 4.4, 4.4, 4.4, 4.4};
  return d;
}

TEST_F(FiguresTest, OatFigure) {
  const GnuplotRunner runner;
  const GnuplotFigure figure = BuildOatComparisonFigure(Oat(), dir_ / "oat_CL0");
  const std::string svg = RenderAndCheck(runner, figure);
  EXPECT_NE(svg.find("vertical RMSE (m/s)"), std::string::npos);
  EXPECT_NE(svg.find("horizontal speed RMSE (m/s)"), std::string::npos);
  EXPECT_NE(svg.find("mean alpha (deg)"), std::string::npos);
  EXPECT_NE(svg.find("CL0 error (-)"), std::string::npos);
  EXPECT_NE(svg.find("EKF+AMAE"), std::string::npos);
  EXPECT_NE(svg.find("direct (not reached)"), std::string::npos);
  // The reference is a constant line at its value in each RMSE panel.
  EXPECT_NE(figure.commands.find("0.48 with lines dt 2"), std::string::npos) << figure.commands;
  EXPECT_NE(figure.commands.find("0.8 with lines dt 2"), std::string::npos) << figure.commands;
}

TEST_F(FiguresTest, FiguresWithMissingValues) {
  // One seed per level: no confidence intervals at all; one level without a value; no truth.
  OatComparisonData d = Oat();
  for (OatCurve& c : d.curves) {
    c.rmse_vertical_ci_m_s.assign(d.levels.size(), std::nan(""));
    c.rmse_hspeed_ci_m_s.clear();
    c.rmse_vertical_m_s[2] = std::nan("");
  }
  d.line_true.assign(d.levels.size(), std::nan(""));
  const GnuplotFigure figure = BuildOatComparisonFigure(d, dir_ / "oat_missing");
  RenderAndCheck(GnuplotRunner(), figure);
  EXPECT_EQ(figure.commands.find("yerror"), std::string::npos) << figure.commands;
  EXPECT_EQ(figure.commands.find("title 'true'"), std::string::npos) << figure.commands;
  // Nothing finite to draw: an invalid_argument the report turns into a note.
  for (OatCurve& c : d.curves) {
    c.rmse_vertical_m_s.assign(d.levels.size(), std::nan(""));
    c.rmse_hspeed_m_s.assign(d.levels.size(), std::nan(""));
    c.line_estimated.clear();
  }
  d.references.clear();
  EXPECT_THROW(BuildOatComparisonFigure(d, dir_ / "oat_none"), std::invalid_argument);
  SobolFigureData sobol;
  sobol.bars = {
      {"CL0", std::nan(""), std::nan(""), std::nan(""), std::nan(""), std::nan(""), std::nan("")}};
  EXPECT_THROW(BuildSobolFigure(sobol, dir_ / "sobol_none"), std::invalid_argument);
  MorrisFigureData morris;
  morris.points = {{"CL0", std::nan(""), 0.1}};
  EXPECT_THROW(BuildMorrisFigure(morris, dir_ / "morris_none"), std::invalid_argument);
  TornadoFigureData tornado;
  tornado.bars = {{"CL0", std::nan(""), 0.2, "", ""}};
  EXPECT_THROW(BuildTornadoFigure(tornado, dir_ / "tornado_none"), std::invalid_argument);
}

TEST_F(FiguresTest, LongTickLabelsAreSlanted) {
  SobolFigureData d;
  d.title = "long names";
  for (const char* name :
       {"scenario.sensors.ins.accel_noise_m_s2", "estimator.ekf.q_wind_m_s2[2]", "CL0"}) {
    d.bars.push_back({name, 0.3, 0.2, 0.4, 0.35, 0.3, 0.4});
  }
  const GnuplotFigure figure = BuildSobolFigure(d, dir_ / "sobol_long");
  EXPECT_NE(figure.commands.find("set xtics rotate by 30 right"), std::string::npos);
  EXPECT_NE(figure.commands.find("set bmargin"), std::string::npos);
  RenderAndCheck(GnuplotRunner(), figure);
}

TEST_F(FiguresTest, TornadoFigure) {
  TornadoFigureData d;
  d.title = "Effect on vertical RMSE";
  d.metric = "vertical RMSE";
  d.metric_unit = "m/s";
  d.baseline = 0.2;
  d.bars = {{"CD0", 0.25, 0.3, "-0.01", "+0.01"},
            {"T_p", std::nan(""), 0.2, "", ""},
            {"CL0", 0.2, 1.45, "0", "+0.15"},
            {"CLalpha", 0.3, 0.6, "+4", "-1"}};
  const std::vector<TornadoBar> ranked = RankTornadoBars(d);
  ASSERT_EQ(ranked.size(), 4u);
  EXPECT_EQ(ranked[0].factor, "CL0");      // range 1.25
  EXPECT_EQ(ranked[1].factor, "CLalpha");  // range 0.3
  EXPECT_EQ(ranked[2].factor, "CD0");      // range 0.05
  EXPECT_EQ(ranked[3].factor, "T_p");      // no finite range: last
  const std::string svg = RenderAndCheck(GnuplotRunner(), BuildTornadoFigure(d, dir_ / "tornado"));
  EXPECT_NE(svg.find("vertical RMSE (m/s)"), std::string::npos);
  EXPECT_NE(svg.find("+0.15"), std::string::npos);  // level at the bar's end
}

// A metric that no factor moves (the direct estimator's RMSE under errors of the EKF's model): every
// bar has zero width at the baseline. gnuplot would warn "empty x range" (and the runner treats
// warnings as errors) without the figure's explicit range around the value.
TEST_F(FiguresTest, TornadoFigureOfAMetricNoFactorMoves) {
  TornadoFigureData d;
  d.title = "direct: effect on vertical RMSE";
  d.metric = "vertical RMSE";
  d.metric_unit = "m/s";
  d.baseline = 0.477233;
  d.bars = {{"CL0", 0.477233, 0.477233, "-0.1", "+0.1"},
            {"accel_noise", 0.477233, 0.477233, "0", "1"}};
  const std::string svg =
      RenderAndCheck(GnuplotRunner(), BuildTornadoFigure(d, dir_ / "tornado_flat"));
  EXPECT_NE(svg.find("accel_noise"), std::string::npos);
}

TEST_F(FiguresTest, HeatmapFigure) {
  HeatmapFigureData d;
  d.title = "vertical RMSE over CL0 x CD0 error";
  d.x_factor = "CL0 error";
  d.y_factor = "CD0 error";
  d.metric = "vertical RMSE";
  d.metric_unit = "m/s";
  d.x_levels = {-0.1, 0.0, 0.1};
  d.y_levels = {-0.01, 0.0, 0.01};
  d.value = {1.0, 0.5, 1.1, 0.9, 0.2, 0.95, std::nan(""), 0.6, 1.2};
  const std::string svg = RenderAndCheck(GnuplotRunner(), BuildHeatmapFigure(d, dir_ / "heatmap"));
  EXPECT_NE(svg.find("CD0 error (-)"), std::string::npos);
}

TEST_F(FiguresTest, SobolFigure) {
  SobolFigureData d;
  d.title = "Sobol indices of vertical RMSE";
  d.bars = {{"CL0", 0.55, 0.5, 0.6, 0.6, 0.52, 0.68},
            {"CD_alpha", 0.1, 0.02, 0.18, 0.2, 0.12, 0.3},
            {"noise", -0.01, -0.05, 0.03, 0.01, 0.0, 0.02}};
  const std::string svg = RenderAndCheck(GnuplotRunner(), BuildSobolFigure(d, dir_ / "sobol"));
  EXPECT_NE(svg.find("S1 (first order)"), std::string::npos);
  // Factor names are printed literally (an underscore is not a subscript).
  EXPECT_NE(svg.find("CD_alpha"), std::string::npos);
}

TEST_F(FiguresTest, MorrisFigure) {
  MorrisFigureData d;
  d.title = "Morris screening of vertical RMSE";
  d.metric = "vertical RMSE";
  d.metric_unit = "m/s";
  d.points = {{"CL0", 1.2, 0.3},
              {"CLalpha", 0.5, 0.45},
              {"CD0", 0.1, 0.02},
              {"CDalpha", 0.11, 0.03},
              {"Cm0", 0.02, 0.01}};
  const std::string svg = RenderAndCheck(GnuplotRunner(), BuildMorrisFigure(d, dir_ / "morris"));
  EXPECT_NE(svg.find("CDalpha"), std::string::npos);
}

TEST_F(FiguresTest, WindFigure) {
  WindFigureData d;
  d.title = "Steady wind";
  for (int i = 0; i <= 500; ++i) {
    const double t = 0.1 * i;
    d.t_s.push_back(t);
    d.true_wind_ned_m_s.push_back(Vec3d(5.0, -3.0, 0.5));
  }
  WindSeries ekf{"EKF", {}};
  for (double t : d.t_s)
    ekf.wind_ned_m_s.push_back(Vec3d(5.0 - 4.0 * std::exp(-t), -3.0 + std::exp(-t), 0.4));
  d.estimates.push_back(ekf);
  d.max_points = 100;
  const GnuplotFigure figure = BuildWindFigure(d, dir_ / "wind");
  // 501 samples thinned with stride 6 to 84 rows plus the header line.
  std::size_t lines = 0;
  for (char c : figure.data.at(0).content) lines += c == '\n';
  EXPECT_EQ(lines, 1u + 84u);
  const std::string svg = RenderAndCheck(GnuplotRunner(), figure);
  EXPECT_NE(svg.find("north wind (m/s)"), std::string::npos);
  EXPECT_NE(svg.find("time (s)"), std::string::npos);
}

TEST_F(FiguresTest, FlightFiguresOneDataFilePerSeriesOnItsOwnTimes) {
  FlightFigureData d;
  d.title = "A flight";
  for (int i = 0; i <= 400; ++i) {  // truth at 100 Hz, a wind step at 2 s
    const double t = i / 100.0;
    d.truth.t_s.push_back(t);
    d.truth.wn_m_s.push_back(t < 2.0 ? 5.0 : 7.0);
    d.truth.we_m_s.push_back(-3.0);
    d.truth.wd_m_s.push_back(0.5);
    d.truth.wn_profile_m_s.push_back(5.0);
    d.truth.we_profile_m_s.push_back(-3.0);
    d.truth.wd_profile_m_s.push_back(0.0);
    d.truth.alpha_rad.push_back(0.05);
    d.truth.beta_rad.push_back(0.0);
  }
  FlightSeries ekf{"ekf",     {1.0, 2.0, 3.0},    {4.0, 5.0, 6.0}, {-3, -3, -3},
                   {0, 0, 0}, {0.04, 0.05, 0.06}, {0, 0.01, 0}};
  FlightSeries none{"direct", {}, {}, {}, {}, {}, {}};  // no estimate: left out
  d.estimators = {ekf, none};
  d.max_points = 100;
  const GnuplotFigure wind = BuildFlightWindFigure(d, dir_ / "wind");
  ASSERT_EQ(wind.data.size(), 2u);
  EXPECT_EQ(wind.data[0].file_name, "wind_truth.dat");
  EXPECT_EQ(wind.data[1].file_name, "wind_ekf.dat");
  EXPECT_EQ(wind.data[1].content,
            "# t_s\twn_m_s\twe_m_s\twd_m_s\n1\t4\t-3\t0\n2\t5\t-3\t0\n3\t6\t-3\t0\n");
  // 401 truth samples thinned with stride 5 to 81 rows, the last one (t = 4 s) included.
  std::size_t lines = 0;
  for (char c : wind.data[0].content) lines += c == '\n';
  EXPECT_EQ(lines, 1u + 81u);
  EXPECT_NE(wind.data[0].content.find("\n4\t7\t-3\t0.5\t5\t-3\t0\n"), std::string::npos);
  EXPECT_EQ(wind.commands.find("direct"), std::string::npos);
  const GnuplotFigure air = BuildFlightAirDataFigure(d, dir_ / "air_data");
  ASSERT_EQ(air.data.size(), 2u);
  EXPECT_EQ(air.data[1].content,
            "# t_s\talpha_rad\tbeta_rad\n1\t0.04\t0\n2\t0.05\t0.01\n3\t0.06\t0\n");
  const std::string svg = RenderAndCheck(GnuplotRunner(), wind);
  EXPECT_NE(svg.find("down wind (m/s)"), std::string::npos);
  EXPECT_NE(RenderAndCheck(GnuplotRunner(), air).find("sideslip (deg)"), std::string::npos);
  // Nothing to draw in a panel is an error, not an empty figure.
  FlightFigureData empty;
  empty.estimators = {none};
  empty.truth.t_s = {0.0, 1.0};
  empty.truth.wn_m_s = empty.truth.we_m_s = empty.truth.wd_m_s = {std::nan(""), std::nan("")};
  EXPECT_THROW(BuildFlightWindFigure(empty, dir_ / "empty"), std::invalid_argument);
}

TEST_F(FiguresTest, PlainPngTerminalAlsoWorks) {
  GnuplotOptions options;
  options.png_terminal = "png";
  const GnuplotRunner runner(options);
  EXPECT_EQ(runner.png_terminal(), "png");
  RenderAndCheck(runner, BuildOatComparisonFigure(Oat(), dir_ / "oat_png"));
}

TEST_F(FiguresTest, PrefersPngCairo) {
  // Debian's gnuplot-nox 5.4 is built with cairo: the auto choice must find it.
  EXPECT_EQ(GnuplotRunner().png_terminal(), "pngcairo");
}

TEST_F(FiguresTest, MissingGnuplotIsAClearError) {
  GnuplotOptions options;
  options.executable = "/nonexistent/bin/gnuplot";
  try {
    GnuplotRunner runner(options);
    FAIL() << "expected a JobError";
  } catch (const JobError& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  options.executable = "gnuplot";
  options.png_terminal = "jpeg2000";
  EXPECT_THROW(GnuplotRunner{options}, InputError);
}

TEST_F(FiguresTest, GnuplotErrorIsReportedAndLeavesNoFigure) {
  GnuplotFigure figure;
  figure.stem = dir_ / "broken";
  figure.title = "broken";
  figure.commands = "plot 'missing_file.dat' using 1:2 with lines\n";
  try {
    GnuplotRunner().Render(figure);
    FAIL() << "expected a JobError";
  } catch (const JobError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("broken.gp"), std::string::npos) << message;
    EXPECT_NE(message.find("missing_file.dat"), std::string::npos) << message;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "broken.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "broken.png"));
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(GnuplotQuoteTest, EscapesQuotesAndEnhancedText) {
  EXPECT_EQ(GnuplotQuote("it's"), "'it''s'");
  EXPECT_EQ(GnuplotQuote("C_D^2 @{x}&~"), "'C\\_D\\^2 \\@\\{x\\}\\&\\~'");
  EXPECT_EQ(GnuplotQuote("C_D", false), "'C_D'");
}

TEST(MagicBytesTest, SvgAndPng) {
  EXPECT_TRUE(LooksLikePng(std::string("\x89PNG\r\n\x1a\n\x00\x00", 10)));
  EXPECT_FALSE(LooksLikePng("GIF89a......"));
  EXPECT_TRUE(LooksLikeSvg("<?xml version=\"1.0\"?>\n<svg width=\"1\"></svg>"));
  EXPECT_FALSE(LooksLikeSvg("<?xml version=\"1.0\"?>\n<html></html>"));
  EXPECT_FALSE(LooksLikeSvg(""));
}

}  // namespace
}  // namespace aerosens::reports
