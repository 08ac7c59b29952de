// The estimates CSV written by `aerosens estimate` and `aerosens run -o DIR` (docs/file-formats.md,
// "Estimates CSV"), format_version 1: a "# key: value" preamble (format_version, air density and
// its source, each estimator's status and reason, EKF run counts), a header row and one row per
// distinct estimate time (ascending). Each estimator is a group of columns (ekf_*, ekf_amae_*,
// direct_*, ekf_offsets_* with the offset states, ekf_offsets_amae_*) that in a row is either
// filled or, when that estimator has no estimate at that time, empty. Inside a filled group, nan
// marks an undefined value (the NIS of a sensor not fused at that step). Units are in the column
// names; values are written with FormatDouble (exact round trip).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/estimation/run_estimators.h"

namespace aerosens {

inline constexpr int kEstimatesFormatVersion = 1;

// The column names after t_s, in file order (two ekf_offsets_d<name>[_sigma] columns per offset
// state of `estimates`).
std::vector<std::string> EstimatesCsvColumns(const Estimates& estimates);

void WriteEstimatesCsv(const Estimates& estimates, std::ostream& out);
// Atomic (AtomicFile).
void WriteEstimatesCsv(const Estimates& estimates, const std::filesystem::path& path);

}  // namespace aerosens
