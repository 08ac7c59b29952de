// What every front end of a sweep (the `aerosens sweep` command, the Python module's sweep) does
// around RunSweep (sweeps/engine.h), so that they report and refuse the same way:
//
//   RunStudySweep       RunSweep; a JobError that stops it gets the list of what the directory
//                       holds and how to resume appended (each file there is whole);
//   AnalyzeSweepDirectory  the analysis files (sweeps/analysis.h), under DIR/.lock, so that a resume
//                       started meanwhile is refused rather than racing with them (a JobError
//                       says what was left, as above);
//   FailIfEveryRowFailed  a sweep whose rows all failed has no result: JobError with the most
//                       frequent reasons.
#pragma once

#include <filesystem>
#include <string>

#include "sweeps/analysis.h"
#include "sweeps/engine.h"
#include "sweeps/study_plan.h"

namespace aerosens::sweeps {

// `resume_hint` is how the caller's user continues the sweep, e.g. "aerosens sweep S.yaml -o DIR
// --resume"; it is quoted in the message of a stopped sweep.
SweepSummary RunStudySweep(const StudyPlan& plan, const RunFunctions& functions,
                           const StudyProvenance& provenance, const EngineOptions& options,
                           const std::filesystem::path& dir, const std::string& resume_hint);

// What a stopped sweep left in `dir`, for its message: "left in DIR: results.csv (N rows), ...
// (each file whole, no partial file); once the cause is fixed, `<resume_hint>` continues from
// them", or "nothing of the study was written to DIR".
std::string LeftInDirectory(const std::filesystem::path& dir, const std::string& resume_hint);

// A JobError (an analysis file that cannot be written) gets LeftInDirectory appended.
AnalysisSummary AnalyzeSweepDirectory(const std::filesystem::path& dir,
                                      const std::string& resume_hint);

void FailIfEveryRowFailed(const StudyPlan& plan, const SweepSummary& summary,
                          const std::filesystem::path& dir);

}  // namespace aerosens::sweeps
