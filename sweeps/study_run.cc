#include "sweeps/study_run.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <system_error>
#include <utility>
#include <vector>

#include "core/common/csv.h"
#include "core/common/directory_lock.h"
#include "core/common/error.h"
#include "core/study_files/study_files.h"

namespace aerosens::sweeps {

SweepSummary RunStudySweep(const StudyPlan& plan, const RunFunctions& functions,
                           const StudyProvenance& provenance, const EngineOptions& options,
                           const std::filesystem::path& dir, const std::string& resume_hint) {
  try {
    return RunSweep(plan, functions, provenance, options, dir);
  } catch (const SweepCancelled& e) {
    throw SweepCancelled(std::string(e.what()) + "\n" + LeftInDirectory(dir, resume_hint));
  } catch (const JobError& e) {
    throw JobError(std::string(e.what()) + "\n" + LeftInDirectory(dir, resume_hint));
  }
}

std::string LeftInDirectory(const std::filesystem::path& dir, const std::string& resume_hint) {
  std::string files;
  for (const char* name : study_files::kFiles) {
    const std::filesystem::path p = dir / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) continue;
    files += files.empty() ? "" : ", ";
    files += name;
    if (std::string(name) == study_files::kResults) {
      std::ifstream in(p, std::ios::binary);
      std::string line;
      long rows = -1;  // the header
      while (std::getline(in, line)) rows += line.empty() ? 0 : 1;
      files += " (" + std::to_string(std::max(rows, 0L)) + " rows)";
    }
  }
  if (files.empty()) return "nothing of the study was written to " + dir.string();
  return "left in " + dir.string() + ": " + files +
         " (each file whole, no partial file); once the cause is fixed, `" + resume_hint +
         "` continues from them";
}

AnalysisSummary AnalyzeSweepDirectory(const std::filesystem::path& dir,
                                      const std::string& resume_hint) {
  try {
    const DirectoryLock lock(dir);
    return AnalyzeStudy(dir);
  } catch (const JobError& e) {
    throw JobError(std::string(e.what()) + "\n" + LeftInDirectory(dir, resume_hint));
  }
}

void FailIfEveryRowFailed(const StudyPlan& plan, const SweepSummary& s,
                          const std::filesystem::path& dir) {
  const std::uint64_t rows = s.runs_total * plan.estimators.size();
  if (rows == 0 || s.rows_failed < rows) return;
  const std::filesystem::path results = dir / study_files::kResults;
  std::map<std::string, std::uint64_t> reasons;
  auto reader = CsvReader::Open(results);
  const std::size_t status = reader->RequireColumn(study_files::col::kStatus);
  const std::size_t reason = reader->RequireColumn(study_files::col::kReason);
  while (reader->Next()) {
    ++reasons[reader->Cell(status) + ": " + reader->Cell(reason)];
  }
  std::vector<std::pair<std::uint64_t, std::string>> ranked;
  for (const auto& [text, n] : reasons) ranked.emplace_back(n, text);
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string summary;
  for (std::size_t i = 0; i < ranked.size() && i < 3; ++i) {
    summary += "\n  " + std::to_string(ranked[i].first) + " rows: " + ranked[i].second;
  }
  if (ranked.size() > 3) {
    summary += "\n  (" + std::to_string(ranked.size() - 3) + " other reasons)";
  }
  throw JobError("every one of the " + std::to_string(rows) + " rows (" +
                 std::to_string(s.runs_total) + " runs) failed; no metric to analyse in " +
                 results.string() + ":" + summary);
}

}  // namespace aerosens::sweeps
