#include "sweeps/engine.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>

#include "core/common/atomic_file.h"
#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/common/json.h"
#include "core/common/version.h"
#include "sweeps/progress.h"
#include "sweeps/result_store.h"

namespace aerosens::sweeps {
namespace {

constexpr int kStudyJsonFormatVersion = 1;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

struct Group {
  std::size_t truth = 0;
  int replication = 0;
  std::vector<std::uint64_t> runs;
};

struct Counts {
  std::uint64_t runs = 0, runs_failed = 0, rows_failed = 0;
};

Counts CountResults(const std::filesystem::path& path) {
  Counts c;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> fields;
  std::uint64_t last_run = ~0ull;
  bool last_failed = false;
  while (std::getline(in, line)) {
    if (!SplitCsvLine(line, &fields) || fields.size() < 6) continue;
    const auto id = ParseInt64(fields[0]);
    if (!id) continue;
    const bool failed = fields[5] != "ok";
    if (static_cast<std::uint64_t>(*id) != last_run) {
      if (last_run != ~0ull && last_failed) ++c.runs_failed;
      ++c.runs;
      last_run = static_cast<std::uint64_t>(*id);
      last_failed = false;
    }
    if (failed) {
      ++c.rows_failed;
      last_failed = true;
    }
  }
  if (last_run != ~0ull && last_failed) ++c.runs_failed;
  return c;
}

void WriteDesignCsv(const StudyPlan& plan, const std::filesystem::path& path) {
  std::string text = "point_id,block,row,step,moved_factor,scenario,truth_variant";
  for (std::size_t f = 0; f < plan.factor_names.size(); ++f) {
    if (plan.factor_is_column[f]) text += "," + CsvQuote(plan.factor_names[f]);
  }
  text += "\n";
  for (std::size_t p = 0; p < plan.design.size(); ++p) {
    const PointTag& t = plan.design.tags[p];
    text += std::to_string(p) + "," + t.block + "," + std::to_string(t.row) + "," +
            std::to_string(t.step) + ",";
    if (t.factor >= 0) text += CsvQuote(plan.factor_names[static_cast<std::size_t>(t.factor)]);
    text += "," + CsvQuote(plan.point_scenario[p]) + "," + std::to_string(plan.point_truth[p]);
    for (std::size_t f = 0; f < plan.factor_names.size(); ++f) {
      if (plan.factor_is_column[f]) text += "," + FormatDouble(plan.design.values[p][f]);
    }
    text += "\n";
  }
  WriteFileAtomically(path, text);
}

struct StudyJsonState {
  std::string status;
  std::string start_time, end_time;
  int threads = 0;
  bool crn = true;
  Counts counts;
  const SweepSummary* summary = nullptr;
};

void WriteStudyJson(const StudyPlan& plan, const StudyProvenance& prov, const StudyJsonState& st,
                    const std::filesystem::path& path) {
  JsonWriter j;
  j.BeginObject();
  j.Field("format_version", kStudyJsonFormatVersion);
  j.Field("study", plan.study_name);
  j.Field("status", st.status);
  j.Field("spec_file", prov.spec_file.string());
  j.Field("spec_text", prov.spec_text);
  j.Key("identity").BeginObject();
  for (const auto& [k, v] : plan.identity) j.Field(k, v);
  j.EndObject();
  j.Key("config_hashes").BeginObject();
  for (const auto& [k, v] : prov.config_hashes) j.Field(k, v);
  j.EndObject();
  j.Field("aerosens_version", std::string(Version()));
  j.Field("git_revision", std::string(GitRevision()));
  j.Field("seed", prov.study_seed);
  j.Key("seeds").BeginArray(true);
  for (auto s : plan.seeds) j.Value(s);
  j.EndArray();
  j.Key("design").BeginObject();
  j.Field("type", prov.design_type);
  j.Field("points", static_cast<std::uint64_t>(plan.num_points()));
  for (const auto& [k, v] : prov.design_parameters) j.Field(k, v);
  j.EndObject();
  j.Key("factors").BeginArray();
  for (const auto& f : prov.factors) {
    j.BeginObject();
    j.Field("name", f.name);
    j.Field("target", f.target);
    j.Field("mode", f.mode);
    j.Field("domain", f.domain);
    j.Field("nominal", f.nominal);
    j.EndObject();
  }
  j.EndArray();
  j.Key("estimators").BeginArray(true);
  for (const auto& e : plan.estimators) j.Value(e);
  j.EndArray();
  j.Key("metrics").BeginArray(true);
  for (const auto& m : plan.metrics) j.Value(m);
  j.EndArray();
  j.Field("threads", st.threads);
  j.Field("common_random_numbers", st.crn);
  j.Field("start_time", st.start_time);
  if (st.end_time.empty()) {
    j.Key("end_time").Null();
  } else {
    j.Field("end_time", st.end_time);
  }
  j.Key("counts").BeginObject();
  j.Field("runs_total", plan.num_runs());
  j.Field("runs_done", st.counts.runs);
  j.Field("runs_failed", st.counts.runs_failed);
  j.Field("rows_failed", st.counts.rows_failed);
  if (st.summary) {
    j.Field("runs_resumed", st.summary->runs_resumed);
    j.Field("runs_executed", st.summary->runs_executed);
  }
  j.EndObject();
  if (st.summary) {
    j.Key("timing").BeginObject();
    j.Field("wall_s", st.summary->wall_s);
    j.Field("simulate_thread_s", st.summary->simulate_thread_s);
    j.Field("evaluate_thread_s", st.summary->evaluate_thread_s);
    j.Field("simulations", st.summary->simulations);
    j.EndObject();
  }
  j.EndObject();
  WriteFileAtomically(path, j.TakeString());
}

// Compares the identity recorded in DIR/study.json with the plan's; InputError naming the mismatch.
// Returns the recorded start time of the study.
std::string CheckSameStudy(const StudyPlan& plan, const std::filesystem::path& study_json,
                           const std::filesystem::path& dir) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(study_json.string());
  } catch (const YAML::Exception& e) {
    throw InputError(study_json.string() + ": unreadable study.json (" + e.msg +
                     "); refusing to resume into " + dir.string());
  }
  const YAML::Node identity = root["identity"];
  if (!identity || !identity.IsMap()) {
    throw InputError(study_json.string() + ": no study identity; refusing to resume into " +
                     dir.string());
  }
  // The study's name first, then the rest of its own identity, then the config files.
  std::vector<std::pair<std::string, std::string>> ordered;
  if (auto it = plan.identity.find("study"); it != plan.identity.end()) ordered.emplace_back(*it);
  for (const auto& [k, v] : plan.identity) {
    if (k != "study" && k.rfind("config ", 0) != 0) ordered.emplace_back(k, v);
  }
  for (const auto& [k, v] : plan.identity) {
    if (k.rfind("config ", 0) == 0) ordered.emplace_back(k, v);
  }
  for (const auto& [key, value] : ordered) {
    const YAML::Node have = identity[key];
    const std::string recorded = have && have.IsScalar() ? have.Scalar() : "(absent)";
    if (recorded != value) {
      throw InputError(dir.string() + " holds a different study: its " + key + " is '" + recorded +
                       "' but '" + value +
                       "' for this spec; use another output directory (nothing was changed)");
    }
  }
  for (const auto& kv : identity) {
    const std::string key = kv.first.as<std::string>();
    if (!plan.identity.count(key)) {
      throw InputError(
          dir.string() + " holds a different study: it records " + key +
          " which this spec does not use; use another output directory (nothing was changed)");
    }
  }
  const YAML::Node start = root["start_time"];
  return start && start.IsScalar() ? start.Scalar() : std::string();
}

}  // namespace

std::string ResultsHeader(const StudyPlan& plan) {
  std::string h = "run_id,point_id,seed,scenario,estimator,status";
  for (std::size_t f = 0; f < plan.factor_names.size(); ++f) {
    if (plan.factor_is_column[f]) h += "," + CsvQuote(plan.factor_names[f]);
  }
  for (const auto& m : plan.metrics) h += "," + m;
  h += ",wall_ms,reason";
  return h;
}

SweepSummary RunSweep(const StudyPlan& plan, const RunFunctions& functions,
                      const StudyProvenance& provenance, const EngineOptions& options,
                      const std::filesystem::path& dir) {
  const auto t_start = std::chrono::steady_clock::now();
  SweepSummary summary;
  summary.runs_total = plan.num_runs();
  if (plan.num_runs() == 0) throw InputError("empty design: the study has no runs");
  if (plan.estimators.empty()) throw InputError("the study keeps no estimator");

  const std::filesystem::path results_path = dir / "results.csv";
  const std::filesystem::path study_json = dir / "study.json";
  const std::filesystem::path design_path = dir / "design.csv";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string() + ": cannot create the results directory" +
                     (ec ? ": " + ec.message() : ""));
  }
  const bool has_results = std::filesystem::exists(results_path);
  const bool has_study = std::filesystem::exists(study_json);
  if (!options.resume && (has_results || has_study)) {
    throw InputError(dir.string() +
                     " already holds sweep results; pass --resume to continue that study or choose "
                     "another output directory (nothing was changed)");
  }
  if (has_results && !has_study) {
    throw InputError(dir.string() +
                     " has results.csv but no study.json: not a sweep directory this version can "
                     "resume; use another output directory (nothing was changed)");
  }
  std::string first_start_time;
  if (has_study) first_start_time = CheckSameStudy(plan, study_json, dir);

  const std::string header = ResultsHeader(plan);
  RecoveredResults recovered;
  if (has_results) recovered = RecoverResults(results_path, header, plan.estimators.size());
  summary.runs_resumed = recovered.complete_runs.size();

  const int hw = tbb::info::default_concurrency();
  const int threads = options.threads > 0 ? options.threads : hw;
  summary.threads = threads;

  StudyJsonState state;
  state.status = "running";
  state.start_time = first_start_time.empty() ? UtcNow() : first_start_time;
  state.threads = threads;
  state.crn = options.common_random_numbers;
  state.counts.runs = summary.runs_resumed;
  WriteDesignCsv(plan, design_path);
  WriteStudyJson(plan, provenance, state, study_json);

  // Work groups: runs sharing a truth flight (CRN), in run order.
  std::vector<Group> groups;
  {
    std::map<std::pair<std::size_t, int>, std::size_t> index;
    for (std::uint64_t id = 0; id < plan.num_runs(); ++id) {
      if (recovered.complete_runs.count(id)) continue;
      const RunSpec run = plan.Run(id);
      const std::size_t truth = plan.point_truth[run.point_id];
      if (options.common_random_numbers) {
        auto [it, inserted] = index.try_emplace({truth, run.replication}, groups.size());
        if (inserted) groups.push_back({truth, run.replication, {}});
        groups[it->second].runs.push_back(id);
      } else {
        groups.push_back({truth, run.replication, {id}});
      }
    }
  }

  ResultStore store(results_path, header);
  Progress progress(options.progress, options.progress_terminal, options.progress_interval_s,
                    plan.num_runs(), summary.runs_resumed);
  std::atomic<bool> cancelled{false};
  std::exception_ptr fatal;
  std::mutex fatal_mutex;
  std::atomic<std::uint64_t> executed{0}, simulations{0};
  std::atomic<std::int64_t> simulate_us{0}, evaluate_us{0};

  auto fail = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(fatal_mutex);
    if (!fatal) fatal = e;
    cancelled = true;
  };

  auto format_rows = [&](const RunSpec& run, const RunOutput* out, const std::string& error,
                         double wall_ms) {
    std::string text;
    bool any_failed = false;
    const std::vector<double>& values = plan.design.values[run.point_id];
    for (const std::string& est : plan.estimators) {
      EstimatorOutcome outcome;
      if (out) {
        auto it = out->estimators.find(est);
        if (it != out->estimators.end()) {
          outcome = it->second;
        } else {
          outcome.status = "missing";
          outcome.reason = "the run function returned no result for " + est;
        }
      } else {
        outcome.status = "error";
        outcome.reason = error;
      }
      if (outcome.status != "ok") {
        any_failed = true;
        outcome.metrics.fill(std::numeric_limits<double>::quiet_NaN());
      }
      text += std::to_string(run.run_id) + "," + std::to_string(run.point_id) + "," +
              std::to_string(run.seed) + "," + CsvQuote(plan.point_scenario[run.point_id]) + "," +
              est + "," + CsvQuote(OneLine(outcome.status));
      for (std::size_t f = 0; f < plan.factor_names.size(); ++f) {
        if (!plan.factor_is_column[f]) continue;
        text += ",";
        AppendDouble(values[f], &text);
      }
      for (const std::string& m : plan.metrics) {
        text += ",";
        AppendDouble(outcome.metrics[*MetricIndex(m)], &text);
      }
      text += ",";
      AppendDouble(std::round(wall_ms * 1000.0) / 1000.0, &text);
      text += "," + CsvQuote(OneLine(outcome.reason)) + "\n";
    }
    return std::make_pair(text, any_failed);
  };

  auto evaluate_run = [&](std::uint64_t id, const FlightLog* truth, const std::string& sim_error) {
    if (cancelled) return;
    const RunSpec run = plan.Run(id);
    const auto t0 = std::chrono::steady_clock::now();
    RunOutput out;
    std::string error = sim_error;
    bool ok = truth != nullptr;
    if (ok) {
      try {
        out = functions.evaluate(*truth, run.point_id, run.seed);
      } catch (const std::exception& e) {
        ok = false;
        error = e.what();
      }
    }
    const double wall_ms = SecondsSince(t0) * 1000.0;
    evaluate_us += static_cast<std::int64_t>(wall_ms * 1000.0);
    const auto [text, any_failed] = format_rows(run, ok ? &out : nullptr, error, wall_ms);
    try {
      store.Append(text);
      store.MaybeSync(options.sync_interval_s);
    } catch (...) {
      fail(std::current_exception());
      return;
    }
    ++executed;
    progress.RunDone(any_failed);
  };

  auto process_group = [&](const Group& g) {
    if (cancelled) return;
    const auto t0 = std::chrono::steady_clock::now();
    std::shared_ptr<const FlightLog> truth;
    std::string sim_error;
    try {
      truth = functions.simulate(g.truth, plan.seeds[static_cast<std::size_t>(g.replication)]);
      if (!truth) sim_error = "simulation: no flight log";
    } catch (const std::exception& e) {
      sim_error = std::string("simulation: ") + e.what();
    }
    ++simulations;
    simulate_us += static_cast<std::int64_t>(SecondsSince(t0) * 1e6);
    if (g.runs.size() == 1) {
      evaluate_run(g.runs[0], truth.get(), sim_error);
      return;
    }
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, g.runs.size(), 1),
          [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
              evaluate_run(g.runs[i], truth.get(), sim_error);
          },
          tbb::simple_partitioner());
    });
  };

  // More threads than cores only when asked for (TBB caps its workers at the core count otherwise).
  std::optional<tbb::global_control> allow;
  if (threads > hw)
    allow.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, groups.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) process_group(groups[i]);
        },
        tbb::simple_partitioner());
  });
  progress.Finish();

  summary.runs_executed = executed;
  summary.simulations = simulations;
  summary.simulate_thread_s = static_cast<double>(simulate_us.load()) * 1e-6;
  summary.evaluate_thread_s = static_cast<double>(evaluate_us.load()) * 1e-6;
  if (fatal) {
    try {
      store.Sync();
    } catch (...) {
    }
    state.status = "interrupted";
    state.counts = CountResults(results_path);
    summary.wall_s = SecondsSince(t_start);
    state.summary = &summary;
    try {
      WriteStudyJson(plan, provenance, state, study_json);
    } catch (...) {
    }
    std::rethrow_exception(fatal);
  }
  store.Sync();
  SortResultsByRunId(results_path);
  state.counts = CountResults(results_path);
  summary.runs_failed = state.counts.runs_failed;
  summary.rows_failed = state.counts.rows_failed;
  if (state.counts.runs != plan.num_runs()) {
    throw JobError(results_path.string() + ": " + std::to_string(state.counts.runs) +
                   " runs recorded, " + std::to_string(plan.num_runs()) + " expected");
  }
  state.status = "complete";
  state.end_time = UtcNow();
  summary.wall_s = SecondsSince(t_start);
  state.summary = &summary;
  WriteStudyJson(plan, provenance, state, study_json);
  return summary;
}

}  // namespace aerosens::sweeps
