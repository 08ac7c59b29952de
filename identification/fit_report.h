// Presentation of a FitResult: the console table (prior, estimate, standard error, truth), the
// identifiability findings, the header comment of the fitted aircraft file, and fit_report.md with
// its tables, correlation matrix and residual / wind plots (gnuplot, PNG via the pngcairo
// terminal).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "identification/fit.h"

namespace aerosens::identification {

struct FitReportContext {
  std::string
      log_source;  // "simulated: configs/scenarios/identification.yaml, seed 1" or the CSV path
  std::string prior_path;
  std::string truth_source;  // where the truth column comes from ("" = none)
  std::string fitted_path;   // the FITTED.yaml written ("" = none)
  // UntrustworthyReasons of the fit: no fitted file was written because of them, or (with
  // --allow-unidentified) it was written with them in its header.
  std::vector<std::string> untrustworthy;
  std::string command;  // the command line that produced the fit
};

// Fixed-width table: quantity, unit, prior, estimate, std. error, truth, (estimate - truth) / std.
// error, and "ok" or "NOT IDENTIFIED".
std::string FormatEstimateTable(const FitResult& result);
// One block per issue: kind, message, advice; or a line saying every quantity is identified.
std::string FormatIssues(const FitResult& result);
// Per channel RMS residual, R^2 and Theil's U on the fit and validation data.
std::string FormatChannelTable(const FitResult& result);
// Header comment of FITTED.yaml: provenance, the estimates with standard errors, identifiability
// flags.
std::string FittedAircraftHeader(const FitResult& result, const FitReportContext& context);

// Writes <dir>/fit_report.md (atomically) and, when `plots` is true, <dir>/fit_plots/*.png with
// their data and gnuplot scripts. A gnuplot failure does not fail the report: it is noted in the
// report and appended to *notes (may be null).
void WriteFitReport(const FitResult& result, const FitReportContext& context,
                    const std::filesystem::path& dir, bool plots, std::vector<std::string>* notes);

}  // namespace aerosens::identification
