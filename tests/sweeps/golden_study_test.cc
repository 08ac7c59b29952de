// The golden study (tests/data/golden/study.yaml): a small fixed-seed study through the real
// simulator, estimators, metrics and sweep engine, whose results.csv without its wall_ms column is
// checked in as tests/data/golden/results.golden.csv and compared here value for value (numbers bit
// for bit, NaN equal to NaN; text exactly). A refactoring must leave it unchanged. A deliberate change
// of results regenerates the file in the same commit, with the reason in the commit message:
//   AEROSENS_UPDATE_GOLDEN=1 ctest --test-dir build/release -R GoldenStudy   (fails after rewriting)
// The same study with the integrator before the multirate RK4 (tests/data/golden/rk4_fixed/) must
// reproduce that scheme's golden file. It is regenerated (with the same variable) only for a
// deliberate change of what both schemes share (the estimators, the metrics, the truth derivative),
// never for a change of the old scheme's integration itself, which has to stay as it was. On
// 21 December 2026 both files were regenerated for rounding only (the EKF step's reformulation, the
// EKF model's Jacobians in scalars, the truth's alpha and Euler angles from asin of their sines;
// largest change of a metric about 7e-12 relative) and once for the offsets filter's covariance
// steps (its rows only, RMSEs by up to 1.7 %); later that day for the offsets filter's Taylor
// state step (its rows only, RMSEs by up to 1.1 %) and for rounding only (the EKF model's
// quotients as products with 1/V and 1/|(u, w)|; largest change of a metric 2.1e-12 relative, of
// an RMSE 2.9e-14), and once more for rounding only (the identity rows' innovation variances from
// the L D L^T of their 3x3 block; largest change of a metric 7.0e-13, of an RMSE 2.8e-14; then
// the accelerometer's rows from the covariance before the sensor: 8.2e-13 and 3.4e-14).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/csv.h"
#include "sweeps/engine.h"
#include "sweeps/study_model.h"
#include "tests/sweeps/test_files.h"

namespace aerosens::sweeps {
namespace {

namespace fs = std::filesystem;
const fs::path kGoldenDir = fs::path(AEROSENS_SOURCE_DIR) / "tests" / "data" / "golden";

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

// A CSV file's header and records, the wall_ms column (the only one that depends on timing) left out.
Table ReadWithoutWallMs(const fs::path& path) {
  auto reader = CsvReader::Open(path);
  const std::optional<std::size_t> wall = reader->FindColumn("wall_ms");
  Table t;
  for (std::size_t c = 0; c < reader->columns().size(); ++c) {
    if (c != wall) t.columns.push_back(reader->columns()[c]);
  }
  while (reader->Next()) {
    std::vector<std::string>& row = t.rows.emplace_back();
    for (std::size_t c = 0; c < reader->columns().size(); ++c) {
      if (c != wall) row.push_back(reader->Cell(c));
    }
  }
  return t;
}

void WriteTable(const Table& t, const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  CsvWriter w(&out);
  w.Row(t.columns);
  for (const auto& row : t.rows) w.Row(row);
}

// Two cells agree when both are numbers with the same bits (NaN equal to NaN) or the same text.
bool SameCell(const std::string& a, const std::string& b) {
  const std::optional<double> x = ParseDouble(a), y = ParseDouble(b);
  if (x && y) {
    if (std::isnan(*x) && std::isnan(*y)) return true;
    return std::memcmp(&*x, &*y, sizeof(double)) == 0;
  }
  return a == b;
}

// Runs the study of `dir` (study.yaml) on 2 threads and compares its results with the directory's
// results.golden.csv; `may_update`: AEROSENS_UPDATE_GOLDEN=1 rewrites that file instead.
void ExpectStudyEqualsGolden(const fs::path& study_dir, bool may_update) {
  const fs::path dir = testing::ScratchPath("aerosens_golden_test_", "run");
  StudyModel model(LoadStudySpec(study_dir / "study.yaml"));
  const StudyPlan plan = model.BuildPlan();
  ASSERT_EQ(plan.num_points(), 6u);
  EngineOptions options;
  options.threads = 2;
  const SweepSummary summary = RunSweep(plan, model.Functions(), model.Provenance(), options, dir);
  EXPECT_EQ(summary.runs_failed, 0u);
  const Table actual = ReadWithoutWallMs(dir / "results.csv");

  const fs::path golden_path = study_dir / "results.golden.csv";
  // Update mode rewrites the file and fails, so that a run with the variable set can never pass as
  // a comparison: review the diff, commit it with the reason, and run again without the variable.
  if (const char* update = std::getenv("AEROSENS_UPDATE_GOLDEN");
      may_update && update && *update == '1') {
    WriteTable(actual, golden_path);
    FAIL() << "rewrote " << golden_path
           << " (AEROSENS_UPDATE_GOLDEN=1): review the diff, commit it with the reason, and run "
              "again without the variable";
  }
  ASSERT_TRUE(fs::exists(golden_path)) << golden_path;
  const Table golden = ReadWithoutWallMs(golden_path);

  ASSERT_EQ(actual.columns, golden.columns) << "the results schema changed";
  ASSERT_EQ(actual.rows.size(), golden.rows.size());
  int mismatches = 0;
  for (std::size_t r = 0; r < golden.rows.size(); ++r) {
    ASSERT_EQ(actual.rows[r].size(), golden.columns.size()) << "record " << r + 1;
    for (std::size_t c = 0; c < golden.columns.size(); ++c) {
      if (SameCell(actual.rows[r][c], golden.rows[r][c])) continue;
      if (++mismatches <= 20) {
        ADD_FAILURE() << "record " << r + 1 << " (run_id " << golden.rows[r][0] << "), column "
                      << golden.columns[c] << ": " << actual.rows[r][c] << " != golden "
                      << golden.rows[r][c];
      }
    }
  }
  EXPECT_EQ(mismatches, 0) << "cells differ from " << golden_path;
}

TEST(GoldenStudy, ResultsEqualTheCheckedInFile) { ExpectStudyEqualsGolden(kGoldenDir, true); }

// The scheme before the multirate RK4, asked for by the scenarios (sim.integrator: {method:
// rk4_fixed}), gives exactly the results it gave as the default: its golden file as checked in then.
TEST(GoldenStudy, Rk4FixedReproducesTheGoldenFileOfThatScheme) {
  ExpectStudyEqualsGolden(kGoldenDir / "rk4_fixed", true);
}

}  // namespace
}  // namespace aerosens::sweeps
