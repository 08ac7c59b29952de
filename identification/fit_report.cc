#include "identification/fit_report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/common/version.h"
#include "identification/identifiability.h"

namespace aerosens::identification {
namespace {

std::string F(const char* fmt, double v) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

std::string Pad(const std::string& s, std::size_t w) {
  return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

double Sigmas(const EstimatedQuantity& q) {
  if (std::isnan(q.truth) || !(q.std_error > 0.0)) return kNaN;
  return (q.estimate - q.truth) / q.std_error;
}

std::string Status(const EstimatedQuantity& q) {
  std::string s = q.identified ? "ok" : "NOT IDENTIFIED";
  if (q.at_bound) s += " (at bound)";
  return s;
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// Runs gnuplot on a script; returns an empty string or a note describing the failure.
std::string RunGnuplot(const std::filesystem::path& script) {
  const std::string cmd = "gnuplot " + ShellQuote(script.string()) + " > " +
                          ShellQuote(script.string() + ".log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    return "gnuplot failed on " + script.string() + " (exit status " + std::to_string(rc) +
           "; see " + script.string() + ".log)";
  std::error_code ec;
  std::filesystem::remove(script.string() + ".log", ec);
  return "";
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path, text);
}

std::string SeriesData(const ResidualSeries& s, const ChannelSet& ch) {
  std::string out = "# t_s";
  for (int c : ch.Active())
    out += std::string(" ") + kFitChannelNames[static_cast<std::size_t>(c)] + "_measured " +
           kFitChannelNames[static_cast<std::size_t>(c)] + "_predicted";
  out += "\n";
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    out += FormatDouble(s.t_s[i]);
    for (int c : ch.Active()) {
      out += " " + FormatDouble(s.measured[static_cast<std::size_t>(c)][i]) + " " +
             FormatDouble(s.predicted[static_cast<std::size_t>(c)][i]);
    }
    out += "\n";
  }
  return out;
}

std::string ResidualScript(const std::string& data, const std::string& png, const ChannelSet& ch,
                           const std::string& title) {
  const std::vector<int> active = ch.Active();
  std::ostringstream g;
  g << "set terminal pngcairo size 1100," << 220 * active.size() + 60 << " font 'Sans,9'\n";
  g << "set output '" << png << "'\nset termoption noenhanced\n";
  g << "set multiplot layout " << active.size() << ",1 title '" << title << "'\n";
  g << "set grid\nset key off\nset lmargin 12\n";
  for (std::size_t i = 0; i < active.size(); ++i) {
    const int c = active[i];
    const std::size_t col = 2 + 2 * i;
    g << "set ylabel '" << kFitChannelNames[static_cast<std::size_t>(c)] << " residual ["
      << kFitChannelUnits[static_cast<std::size_t>(c)] << "]'\n";
    g << (i + 1 == active.size() ? "set xlabel 't [s]'\n" : "unset xlabel\n");
    g << "plot '" << data << "' using 1:($" << col + 1 << "-$" << col
      << ") with lines lw 1 lc rgb '#1f77b4'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

std::string OverlayScript(const std::string& data, const std::string& png, const ChannelSet& ch) {
  const std::vector<int> active = ch.Active();
  std::ostringstream g;
  g << "set terminal pngcairo size 1100," << 220 * active.size() + 60 << " font 'Sans,9'\n";
  g << "set output '" << png << "'\nset termoption noenhanced\n";
  g << "set multiplot layout " << active.size() << ",1 title 'measured (grey) and model (blue)'\n";
  g << "set grid\nset key off\nset lmargin 12\n";
  for (std::size_t i = 0; i < active.size(); ++i) {
    const int c = active[i];
    const std::size_t col = 2 + 2 * i;
    g << "set ylabel '" << kFitChannelNames[static_cast<std::size_t>(c)] << " ["
      << kFitChannelUnits[static_cast<std::size_t>(c)] << "]'\n";
    g << (i + 1 == active.size() ? "set xlabel 't [s]'\n" : "unset xlabel\n");
    g << "plot '" << data << "' using 1:" << col
      << " with lines lc rgb '#aaaaaa', '' using 1:" << col + 1
      << " with lines lw 1.5 lc rgb '#1f77b4'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

}  // namespace

std::string FormatEstimateTable(const FitResult& r) {
  std::ostringstream o;
  o << Pad("quantity", 16) << Pad("unit", 8) << Pad("prior", 13) << Pad("estimate", 13)
    << Pad("std.error", 12) << Pad("truth", 13) << Pad("(est-truth)/se", 15) << "status\n";
  for (const auto& q : r.quantities) {
    o << Pad(q.name, 16) << Pad(q.unit, 8) << Pad(F("%.6g", q.prior), 13)
      << Pad(F("%.6g", q.estimate), 13) << Pad(F("%.3g", q.std_error), 12)
      << Pad(F("%.6g", q.truth), 13) << Pad(F("%+.2f", Sigmas(q)), 15) << Status(q) << "\n";
  }
  return o.str();
}

std::string FormatIssues(const FitResult& r) {
  if (r.issues.empty()) {
    return "identifiability: every estimated quantity is determined by the data (no rank "
           "deficiency, no |correlation| above the "
           "threshold, no large relative error)\n";
  }
  std::ostringstream o;
  o << "identifiability: " << r.issues.size()
    << " issue(s); the estimates marked NOT IDENTIFIED are not trustworthy\n";
  for (const auto& i : r.issues) {
    o << "  - " << IssueKindName(i.kind) << ": " << i.message
      << "\n    to separate them: " << i.advice << "\n";
  }
  return o.str();
}

std::string FormatChannelTable(const FitResult& r) {
  std::ostringstream o;
  o << Pad("channel", 12) << Pad("unit", 7) << Pad("rms(fit)", 11) << Pad("R2(fit)", 9)
    << Pad("U(fit)", 9) << Pad("rms(val)", 11) << Pad("R2(val)", 9) << "U(val)\n";
  for (std::size_t i = 0; i < r.fit_stats.size(); ++i) {
    const ChannelStats& f = r.fit_stats[i];
    const ChannelStats* v = i < r.validation_stats.size() ? &r.validation_stats[i] : nullptr;
    o << Pad(kFitChannelNames[static_cast<std::size_t>(f.channel)], 12)
      << Pad(kFitChannelUnits[static_cast<std::size_t>(f.channel)], 7)
      << Pad(F("%.4g", f.rms_residual), 11) << Pad(F("%.4f", f.r_squared), 9)
      << Pad(F("%.4f", f.theil_u), 9) << Pad(v ? F("%.4g", v->rms_residual) : "-", 11)
      << Pad(v ? F("%.4f", v->r_squared) : "-", 9) << (v ? F("%.4f", v->theil_u) : "-") << "\n";
  }
  return o.str();
}

std::string FittedAircraftHeader(const FitResult& r, const FitReportContext& c) {
  std::ostringstream o;
  o << "Fitted by aerosens " << Version() << " (" << GitRevision()
    << ") `aerosens fit` (docs/identification.md).\n";
  if (!c.command.empty()) o << "Command: " << c.command << "\n";
  o << "Log: " << c.log_source << "\n";
  o << "Prior: " << c.prior_path << "\n";
  o << "Fitted window: " << F("%.3f", r.fit_t_begin_s) << " .. " << F("%.3f", r.fit_t_end_s)
    << " s, " << r.fit_samples << " samples\n";
  o << "Estimates (estimate +- standard error):\n";
  for (const auto& q : r.quantities) {
    o << "  " << q.name << " = " << F("%.6g", q.estimate) << " +- " << F("%.3g", q.std_error)
      << (q.unit == "-" ? "" : " " + q.unit) << (q.identified ? "" : "  NOT IDENTIFIED") << "\n";
  }
  if (!c.untrustworthy.empty()) {
    o << "NOT TO BE USED as an estimator model (written with --allow-unidentified):\n";
    for (const auto& u : c.untrustworthy) o << "  " << u << "\n";
  }
  if (!r.issues.empty()) {
    o << "WARNING: " << r.issues.size()
      << " identifiability issue(s); see the fit report before using this file:\n";
    for (const auto& i : r.issues) o << "  " << IssueKindName(i.kind) << ": " << i.message << "\n";
  }
  o << "Coefficients not listed above are the prior's.";
  return o.str();
}

namespace {

// The plots of fit_plots/ (data, gnuplot scripts, PNGs): residuals, measured against model
// outputs, validation residuals, fitted against true wind. *figures receives (title, path relative
// to `dir`) of each PNG drawn, *notes why one was not.
void WriteFitPlots(const FitResult& r, const std::filesystem::path& dir,
                   std::vector<std::pair<std::string, std::string>>* figures,
                   std::vector<std::string>* notes) {
  std::error_code ec;
  const std::filesystem::path pd = dir / "fit_plots";
  std::filesystem::create_directories(pd, ec);
  if (ec) throw JobError("cannot create '" + pd.string() + "': " + ec.message());
  WriteText(pd / "fit_series.dat", SeriesData(r.fit_series, r.channels));
  WriteText(pd / "residuals.gp",
            ResidualScript((pd / "fit_series.dat").string(), (pd / "residuals.png").string(),
                           r.channels, "fit residuals (model - measured)"));
  WriteText(pd / "measured_vs_model.gp",
            OverlayScript((pd / "fit_series.dat").string(), (pd / "measured_vs_model.png").string(),
                          r.channels));
  std::vector<std::pair<std::filesystem::path, std::pair<std::string, std::string>>> jobs = {
      {pd / "residuals.gp", {"Fit residuals (model minus measured)", "fit_plots/residuals.png"}},
      {pd / "measured_vs_model.gp",
       {"Measured and model outputs", "fit_plots/measured_vs_model.png"}}};
  if (!r.validation_series.t_s.empty()) {
    WriteText(pd / "validation_series.dat", SeriesData(r.validation_series, r.channels));
    WriteText(pd / "validation_residuals.gp",
              ResidualScript((pd / "validation_series.dat").string(),
                             (pd / "validation_residuals.png").string(), r.channels,
                             "validation residuals (coefficients frozen, wind re-fitted)"));
    jobs.push_back({pd / "validation_residuals.gp",
                    {"Validation residuals", "fit_plots/validation_residuals.png"}});
  }
  if (!r.wind.wind_ned.empty()) {
    std::string d = "# t_s wind_n wind_e wind_d true_n true_e true_d\n";
    const bool truth = r.truth_wind_fit.size() == r.fit_series.t_s.size();
    for (std::size_t i = 0; i < r.fit_series.t_s.size(); i += 5) {
      const double t = r.fit_series.t_s[i];
      const Vec3d w = r.wind.At(t);
      d += FormatDouble(t) + " " + FormatDouble(w(0)) + " " + FormatDouble(w(1)) + " " +
           FormatDouble(w(2));
      if (truth) {
        d += " " + FormatDouble(r.truth_wind_fit[i](0)) + " " +
             FormatDouble(r.truth_wind_fit[i](1)) + " " + FormatDouble(r.truth_wind_fit[i](2));
      }
      d += "\n";
    }
    WriteText(pd / "wind.dat", d);
    std::ostringstream g;
    g << "set terminal pngcairo size 1100,700 font 'Sans,9'\nset output '"
      << (pd / "wind.png").string() << "'\n";
    g << "set multiplot layout 3,1 title 'fitted wind (blue)"
      << (truth ? " and true wind (grey)" : "") << "'\nset grid\nset key off\nset lmargin 12\n";
    const char* names[3] = {"wind north [m/s]", "wind east [m/s]", "wind down [m/s]"};
    for (int i = 0; i < 3; ++i) {
      g << "set ylabel '" << names[i] << "'\n"
        << (i == 2 ? "set xlabel 't [s]'\n" : "unset xlabel\n") << "plot '"
        << (pd / "wind.dat").string() << "'";
      if (truth) g << " using 1:" << 5 + i << " with lines lc rgb '#aaaaaa', ''";
      g << " using 1:" << 2 + i << " with lines lw 2 lc rgb '#1f77b4'\n";
    }
    g << "unset multiplot\n";
    WriteText(pd / "wind.gp", g.str());
    jobs.push_back({pd / "wind.gp", {"Wind", "fit_plots/wind.png"}});
  }
  for (const auto& [script, fig] : jobs) {
    const std::string note = RunGnuplot(script);
    if (note.empty()) {
      figures->push_back(fig);
    } else {
      notes->push_back(note);
    }
  }
}

// The title, provenance and run summary table.
void SummarySection(const FitResult& r, const FitReportContext& c, std::ostream& md) {
  md << "# Aerodynamic fit report\n\n";
  md << "Produced by aerosens " << Version() << " (" << GitRevision() << ")"
     << (c.command.empty() ? "" : " with `" + c.command + "`") << ".\n\n";
  md << "| item | value |\n|---|---|\n";
  md << "| log | " << c.log_source << " |\n";
  md << "| prior | " << c.prior_path << " |\n";
  if (!c.truth_source.empty()) md << "| truth | " << c.truth_source << " |\n";
  if (!c.fitted_path.empty()) md << "| fitted aircraft | " << c.fitted_path << " |\n";
  if (!c.untrustworthy.empty()) {
    std::string why;
    for (const auto& u : c.untrustworthy) why += (why.empty() ? "" : "; ") + u;
    md << "| not to be used | " << why
       << (c.fitted_path.empty() ? " (no fitted aircraft written)"
                                 : " (written with --allow-unidentified)")
       << " |\n";
  }
  if (!r.segments.segments.empty()) {
    md << "| airborne segments | " << r.segments.Describe() << " (" << r.segments.Criteria()
       << ") |\n";
  }
  md << "| fitted window | " << F("%.3f", r.fit_t_begin_s) << " .. " << F("%.3f", r.fit_t_end_s)
     << " s, " << r.fit_samples << " samples |\n";
  md << "| validation | " << r.validation_samples << " held-out samples |\n";
  md << "| skipped rows (non-finite or out of bounds) | INS " << r.data_report.skipped_ins_rows
     << ", GNSS " << r.data_report.skipped_gnss_rows << ", airspeed "
     << r.data_report.skipped_airspeed_rows << ", controls " << r.data_report.skipped_control_rows
     << ", vanes " << r.data_report.skipped_vane_rows << " |\n";
  md << "| air density | " << r.data_report.density_source << " |\n";
  std::string chans;
  for (int ch : r.channels.Active())
    chans +=
        (chans.empty() ? "" : ", ") + std::string(kFitChannelNames[static_cast<std::size_t>(ch)]);
  md << "| residual channels | " << chans << " |\n";
  md << "| wind model | " << WindModelName(r.wind_model) << ", " << r.wind.wind_ned.size()
     << " knot(s) |\n";
  md << "| unknowns / rank | " << r.num_unknowns << " / " << r.rank
     << (r.rank_deficient ? " (rank deficient)" : "") << " |\n";
  md << "| solver | " << r.termination << ", " << r.iterations << " iterations, cost "
     << F("%.6g", r.initial_cost) << " -> " << F("%.6g", r.final_cost) << " |\n";
  md << "| covariance | ceres::Covariance " << r.covariance_method
     << "; residual variance s^2 = " << F("%.4g", r.residual_variance) << " |\n\n";
}

// The estimates with their standard errors, truth and status.
void EstimatesSection(const FitResult& r, std::ostream& md) {
  md << "## Estimates\n\n";
  md << "Standard errors: `std. error` is the reported one (corrected for coloured residuals when "
        "enabled), `white` assumes white "
        "residuals (s sqrt(C_ii)), `CRB` is sqrt(C_ii) with the configured sensor sigmas. Wind "
        "rows are the mean over the fitted window.\n\n";
  md << "| quantity | unit | prior | estimate | std. error | white | CRB | truth | (est - truth) / "
        "se | status |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& q : r.quantities) {
    md << "| " << q.name << " | " << q.unit << " | " << F("%.6g", q.prior) << " | "
       << F("%.6g", q.estimate) << " | " << F("%.3g", q.std_error) << " | "
       << F("%.3g", q.std_error_white) << " | " << F("%.3g", q.std_error_crb) << " | "
       << F("%.6g", q.truth) << " | " << F("%+.2f", Sigmas(q)) << " | " << Status(q) << " |\n";
  }
}

// The identifiability findings, or that every quantity is determined.
void IdentifiabilitySection(const FitResult& r, std::ostream& md) {
  md << "\n## Identifiability\n\n";
  if (r.issues.empty()) {
    md << "Every estimated quantity is determined by the data: no rank deficiency, no "
          "|correlation| above the threshold, no large "
          "relative standard error.\n";
  } else {
    md << "| kind | quantities | finding | excitation that would separate them "
          "|\n|---|---|---|---|\n";
    for (const auto& i : r.issues) {
      std::string names;
      for (const auto& n : i.parameters) names += (names.empty() ? "" : ", ") + n;
      md << "| " << IssueKindName(i.kind) << " | " << names << " | " << i.message << " | "
         << i.advice << " |\n";
    }
  }
}

// The correlation matrix of the estimates.
void CorrelationSection(const FitResult& r, std::ostream& md) {
  md << "\n## Correlation matrix\n\n|   |";
  for (const auto& q : r.quantities) md << " " << q.name << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < r.quantities.size(); ++i) md << "---|";
  md << "\n";
  for (std::size_t i = 0; i < r.quantities.size(); ++i) {
    md << "| " << r.quantities[i].name << " |";
    for (std::size_t j = 0; j < r.quantities.size(); ++j) {
      const double v = r.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      const bool flag = i != j && std::abs(v) > 0.95;
      md << " " << (flag ? "**" : "") << F("%+.3f", v) << (flag ? "**" : "") << " |";
    }
    md << "\n";
  }
}

// R^2, Theil's U and the RMS residual of each channel on the fit and validation data.
void FitQualitySection(const FitResult& r, std::ostream& md) {
  md << "\n## Fit quality\n\nR^2 = 1 - SS_res / SS_tot; Theil's U = rms(model - measured) / "
        "(rms(model) + rms(measured)) (0 perfect, 1 "
        "no skill). Validation: the held-out end of the log with the coefficients and biases "
        "frozen and only the wind re-fitted.\n\n";
  md << "| channel | unit | RMS residual (fit) | R^2 (fit) | U (fit) | RMS residual (validation) | "
        "R^2 (validation) | U (validation) |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < r.fit_stats.size(); ++i) {
    const ChannelStats& f = r.fit_stats[i];
    const ChannelStats* v = i < r.validation_stats.size() ? &r.validation_stats[i] : nullptr;
    md << "| " << kFitChannelNames[static_cast<std::size_t>(f.channel)] << " | "
       << kFitChannelUnits[static_cast<std::size_t>(f.channel)] << " | "
       << F("%.4g", f.rms_residual) << " | " << F("%.4f", f.r_squared) << " | "
       << F("%.4f", f.theil_u) << " | " << (v ? F("%.4g", v->rms_residual) : "-") << " | "
       << (v ? F("%.4f", v->r_squared) : "-") << " | " << (v ? F("%.4f", v->theil_u) : "-")
       << " |\n";
  }
}

// The fitted wind knots (when there are 2 to 60 of them).
void WindKnotsSection(const FitResult& r, std::ostream& md) {
  if (r.wind.wind_ned.size() > 1 && r.wind.wind_ned.size() <= 60) {
    md << "\n## Wind knots\n\n| t [s] | north [m/s] | east [m/s] | down [m/s] "
          "|\n|---|---|---|---|\n";
    for (std::size_t j = 0; j < r.wind.wind_ned.size(); ++j) {
      md << "| " << F("%.2f", r.wind.t_s[j]) << " | " << F("%.3f", r.wind.wind_ned[j](0)) << " | "
         << F("%.3f", r.wind.wind_ned[j](1)) << " | " << F("%.3f", r.wind.wind_ned[j](2)) << " |\n";
    }
  }
}

}  // namespace

void WriteFitReport(const FitResult& r, const FitReportContext& c, const std::filesystem::path& dir,
                    bool plots, std::vector<std::string>* notes) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw JobError("cannot create the report directory '" + dir.string() + "': " + ec.message());
  std::vector<std::string> plot_notes;
  std::vector<std::pair<std::string, std::string>> figures;  // (title, relative path)
  if (plots) WriteFitPlots(r, dir, &figures, &plot_notes);

  std::ostringstream md;
  SummarySection(r, c, md);
  EstimatesSection(r, md);
  IdentifiabilitySection(r, md);
  CorrelationSection(r, md);
  FitQualitySection(r, md);
  WindKnotsSection(r, md);
  if (!figures.empty() || !plot_notes.empty()) {
    md << "\n## Plots\n\n";
    for (const auto& [title, path] : figures)
      md << "### " << title << "\n\n![" << title << "](" << path << ")\n\n";
    for (const auto& n : plot_notes) md << "- " << n << "\n";
  }
  if (!r.warnings.empty()) {
    md << "\n## Warnings\n\n";
    for (const auto& w : r.warnings) md << "- " << w << "\n";
  }
  WriteText(dir / "fit_report.md", md.str());
  if (notes != nullptr) notes->insert(notes->end(), plot_notes.begin(), plot_notes.end());
}

}  // namespace aerosens::identification
