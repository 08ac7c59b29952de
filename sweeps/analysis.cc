#include "sweeps/analysis.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/study_files/study_files.h"
#include "sweeps/designs.h"
#include "sweeps/sensitivity.h"

namespace aerosens::sweeps {

namespace key = study_files::key;
namespace status = study_files::status;
namespace {

namespace col = study_files::col;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct PointInfo {
  PointTag tag;
  std::string moved;  // factor name
  std::string scenario;
  std::vector<double> values;  // column factors
};

// The runs of one (design point, estimator). Its ok runs' metrics are kept flat, one row of every
// metric per ok run (NaN where the run gave no finite value), so that a study of many points with
// few seeds costs a few doubles per run instead of a vector per metric.
struct Cell {
  std::size_t runs = 0, failed = 0;
  std::vector<double> ok_rows;  // [ok run][metric]

  // The finite values of `metric` over the ok runs, in the order of results.csv.
  void Values(std::size_t metric, std::size_t metrics, std::vector<double>* out) const {
    out->clear();
    for (std::size_t i = metric; i < ok_rows.size(); i += metrics) {
      if (std::isfinite(ok_rows[i])) out->push_back(ok_rows[i]);
    }
  }
};

struct StudyData {
  std::string design_type;
  double confidence = 0.95;
  int bootstrap = 1000;
  int morris_levels = 4;
  std::uint64_t seed = 1;
  std::vector<std::string> estimators, metrics;
  std::vector<std::string> factors;      // column factors, in order
  std::vector<std::string> all_factors;  // factors varied in the design (with a "scenario" choice)
  std::vector<PointInfo> points;
  std::vector<Cell> cells;  // [point * estimators + estimator]
  std::size_t runs_failed = 0;

  // The cell of (point, estimator index); nullptr when results.csv has no run of it.
  const Cell* CellAt(std::size_t point, std::size_t estimator) const {
    const Cell& c = cells[point * estimators.size() + estimator];
    return c.runs > 0 ? &c : nullptr;
  }
};

std::vector<std::string> StringList(const YAML::Node& n) {
  std::vector<std::string> out;
  if (n && n.IsSequence()) {
    for (const auto& item : n) out.push_back(item.as<std::string>());
  }
  return out;
}

StudyData Load(const std::filesystem::path& dir) {
  StudyData d;
  const std::filesystem::path json = dir / study_files::kStudyJson;
  if (!std::filesystem::exists(json))
    throw InputError(dir.string() + ": no study.json: not a sweep directory");
  YAML::Node root;
  try {
    root = LoadYamlFile(json);
  } catch (const YAML::Exception& e) {
    throw InputError(json.string() + ": unreadable: " + e.msg);
  }
  if (root[key::kStatus].as<std::string>("") != status::kComplete) {
    throw InputError(json.string() + ": the sweep is not complete (status '" +
                     root[key::kStatus].as<std::string>("?") +
                     "'); finish it with `aerosens sweep ... --resume`");
  }
  d.design_type = root[key::kDesign][key::kType].as<std::string>("oat");
  d.confidence = root[key::kDesign][key::kConfidence].as<double>(0.95);
  d.bootstrap = static_cast<int>(root[key::kDesign][key::kBootstrap].as<double>(1000));
  d.morris_levels = static_cast<int>(root[key::kDesign][key::kLevels].as<double>(4));
  d.seed = root[key::kSeed].as<std::uint64_t>(1);
  d.estimators = StringList(root[key::kEstimators]);
  d.metrics = StringList(root[key::kMetrics]);

  auto design = CsvReader::Open(dir / study_files::kDesign);
  const std::size_t c_block = design->RequireColumn(col::kBlock),
                    c_row = design->RequireColumn(col::kRow),
                    c_step = design->RequireColumn(col::kStep),
                    c_moved = design->RequireColumn(col::kMovedFactor),
                    c_scen = design->RequireColumn(col::kScenario);
  const std::size_t first_factor = design->RequireColumn(col::kTruthVariant) + 1;
  for (std::size_t c = first_factor; c < design->columns().size(); ++c)
    d.factors.push_back(design->columns()[c]);
  while (design->Next()) {
    PointInfo p;
    p.tag.block = design->Cell(c_block);
    p.tag.row = static_cast<int>(design->Int64(c_row));
    p.tag.step = static_cast<int>(design->Int64(c_step));
    p.moved = design->Cell(c_moved);
    p.scenario = design->Cell(c_scen);
    for (std::size_t c = first_factor; c < design->columns().size(); ++c)
      p.values.push_back(design->Double(c));
    if (!p.moved.empty() &&
        std::find(d.all_factors.begin(), d.all_factors.end(), p.moved) == d.all_factors.end()) {
      d.all_factors.push_back(p.moved);  // design order = spec order
    }
    p.tag.factor = -1;
    for (std::size_t f = 0; f < d.factors.size(); ++f) {
      if (d.factors[f] == p.moved) p.tag.factor = static_cast<int>(f);
    }
    d.points.push_back(std::move(p));
  }

  auto results = CsvReader::Open(dir / study_files::kResults);
  const std::size_t c_run = results->RequireColumn(col::kRunId),
                    c_point = results->RequireColumn(col::kPointId),
                    c_est = results->RequireColumn(col::kEstimator),
                    c_status = results->RequireColumn(col::kStatus);
  std::vector<std::size_t> c_metric;
  for (const auto& m : d.metrics) c_metric.push_back(results->RequireColumn(m));
  std::map<std::string, std::size_t> est_index;
  for (std::size_t e = 0; e < d.estimators.size(); ++e) est_index[d.estimators[e]] = e;
  std::set<std::int64_t> failed_runs;
  d.cells.assign(d.points.size() * d.estimators.size(), Cell{});
  while (results->Next()) {
    const std::int64_t point = results->Int64(c_point);
    if (point < 0 || static_cast<std::size_t>(point) >= d.points.size())
      results->Fail(c_point, "point_id out of range");
    auto it = est_index.find(results->Cell(c_est));
    if (it == est_index.end()) results->Fail(c_est, "estimator not in study.json");
    Cell& cell = d.cells[static_cast<std::size_t>(point) * d.estimators.size() + it->second];
    ++cell.runs;
    if (results->Cell(c_status) != "ok") {
      ++cell.failed;
      failed_runs.insert(results->Int64(c_run));
      continue;
    }
    for (std::size_t m = 0; m < c_metric.size(); ++m) {
      const double v = results->Double(c_metric[m]);
      cell.ok_rows.push_back(std::isfinite(v) ? v : kNaN);
    }
  }
  d.runs_failed = failed_runs.size();
  return d;
}

// Mean of a metric at (point, estimator) over ok seeds; NaN when none.
double PointMean(const StudyData& d, std::size_t point, std::size_t est, std::size_t metric) {
  const Cell* cell = d.CellAt(point, est);
  if (!cell) return kNaN;
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = metric; i < cell->ok_rows.size(); i += d.metrics.size()) {
    if (!std::isfinite(cell->ok_rows[i])) continue;
    s += cell->ok_rows[i];
    ++n;
  }
  return n == 0 ? kNaN : s / static_cast<double>(n);
}

void AppendStats(const StudyData& d, const Cell* cell, std::string* line) {
  std::vector<double> values;
  for (std::size_t m = 0; m < d.metrics.size(); ++m) {
    SampleSummary s;
    s.mean = s.sd = s.ci_low = s.ci_high = kNaN;
    if (cell) cell->Values(m, d.metrics.size(), &values);
    if (cell && !values.empty()) s = Summarize(values, d.confidence);
    for (double v : {s.mean, s.sd, s.ci_low, s.ci_high}) {
      *line += ",";
      AppendDouble(v, line);
    }
  }
}

std::string StatsHeader(const StudyData& d) {
  std::string h;
  for (const auto& m : d.metrics) {
    for (const char* suffix : study_files::kStatSuffixes) h += "," + m + suffix;
  }
  return h;
}

// summary.csv (and grid.csv), written line by line: the file grows with the design's points, and
// is never held whole in memory.
void WriteSummaryCsv(const StudyData& d, std::ostream& out) {
  std::string header = study_files::Join(study_files::kSummaryLead);
  for (const auto& f : d.factors) header += "," + CsvQuote(f);
  out << header << "," << study_files::Join(study_files::kCounts) << StatsHeader(d) << "\n";
  for (std::size_t p = 0; p < d.points.size(); ++p) {
    for (std::size_t e = 0; e < d.estimators.size(); ++e) {
      const Cell* cell = d.CellAt(p, e);
      std::string line =
          std::to_string(p) + "," + CsvQuote(d.points[p].scenario) + "," + d.estimators[e];
      for (double v : d.points[p].values) {
        line += ",";
        AppendDouble(v, &line);
      }
      const std::size_t runs = cell ? cell->runs : 0, failed = cell ? cell->failed : 0;
      line += "," + std::to_string(runs) + "," + std::to_string(runs - failed) + "," +
              std::to_string(failed);
      AppendStats(d, cell, &line);
      out << line << "\n";
    }
  }
}

struct OatRow {
  std::string context;  // the across factors' values of the block ("" without across factors)
  std::string factor;
  std::string level_text;
  double level = 0;
  std::size_t point = 0;
  std::size_t nominal = 0;  // the block's nominal point
};

// The blocks of an OAT design: their nominal points (tag step = block index) and labels naming
// the values in which the nominal points differ (the scenario name, `factor=value` otherwise).
struct OatBlocks {
  std::vector<std::size_t> nominal;
  std::vector<std::string> label;
};

OatBlocks FindOatBlocks(const StudyData& d) {
  OatBlocks b;
  for (std::size_t p = 0; p < d.points.size(); ++p) {
    if (d.points[p].tag.block == "nominal") b.nominal.push_back(p);
  }
  b.label.assign(b.nominal.size(), "");
  if (b.nominal.size() < 2) return b;
  const PointInfo& first = d.points[b.nominal[0]];
  auto append = [](std::string* label, const std::string& text) {
    *label += (label->empty() ? "" : " ") + text;
  };
  bool scenario_differs = false;
  for (std::size_t n : b.nominal) scenario_differs |= d.points[n].scenario != first.scenario;
  if (scenario_differs) {
    for (std::size_t k = 0; k < b.nominal.size(); ++k)
      append(&b.label[k], d.points[b.nominal[k]].scenario);
  }
  for (std::size_t f = 0; f < d.factors.size(); ++f) {
    bool differs = false;
    for (std::size_t n : b.nominal) differs |= d.points[n].values[f] != first.values[f];
    if (!differs) continue;
    for (std::size_t k = 0; k < b.nominal.size(); ++k) {
      append(&b.label[k], d.factors[f] + "=" + FormatDouble(d.points[b.nominal[k]].values[f]));
    }
  }
  return b;
}

std::vector<OatRow> OatRows(const StudyData& d) {
  std::vector<OatRow> rows;
  const OatBlocks blocks = FindOatBlocks(d);
  for (std::size_t b = 0; b < blocks.nominal.size(); ++b) {
    const std::size_t nominal = blocks.nominal[b];
    for (const std::string& name : d.all_factors) {
      std::vector<OatRow> mine;
      const bool is_choice = name == "scenario" &&
                             std::find(d.factors.begin(), d.factors.end(), name) == d.factors.end();
      std::size_t col = 0;
      for (; col < d.factors.size() && d.factors[col] != name; ++col) {
      }
      auto row_of = [&](std::size_t p) {
        OatRow r;
        r.context = blocks.label[b];
        r.factor = name;
        r.point = p;
        r.nominal = nominal;
        if (is_choice) {
          r.level_text = d.points[p].scenario;
          r.level = static_cast<double>(mine.size());
        } else {
          r.level = d.points[p].values[col];
          r.level_text = FormatDouble(r.level);
        }
        return r;
      };
      mine.push_back(row_of(nominal));
      for (std::size_t p = 0; p < d.points.size(); ++p) {
        const PointInfo& point = d.points[p];
        if (point.tag.block == "oat" && point.moved == name &&
            point.tag.step == static_cast<int>(b)) {
          mine.push_back(row_of(p));
        }
      }
      if (!is_choice) {
        std::stable_sort(mine.begin(), mine.end(),
                         [](const OatRow& a, const OatRow& b) { return a.level < b.level; });
      }
      rows.insert(rows.end(), mine.begin(), mine.end());
    }
  }
  return rows;
}

std::string OatCsv(const StudyData& d, const std::vector<OatRow>& rows) {
  std::string out = study_files::Join(study_files::kOatLead) + "," +
                    study_files::Join(study_files::kCounts) + StatsHeader(d) + "\n";
  for (const OatRow& r : rows) {
    for (std::size_t e = 0; e < d.estimators.size(); ++e) {
      const Cell* cell = d.CellAt(r.point, e);
      const std::size_t runs = cell ? cell->runs : 0, failed = cell ? cell->failed : 0;
      std::string line = CsvQuote(r.context) + "," + CsvQuote(r.factor) + "," +
                         CsvQuote(r.level_text) + "," + std::to_string(r.point) + "," +
                         CsvQuote(d.points[r.point].scenario) + "," + d.estimators[e] + "," +
                         std::to_string(runs) + "," + std::to_string(runs - failed) + "," +
                         std::to_string(failed);
      AppendStats(d, cell, &line);
      out += line + "\n";
    }
  }
  return out;
}

// Per estimator, metric and block: the factors ranked by the range of the metric's mean over
// their levels.
std::string TornadoCsv(const StudyData& d, const std::vector<OatRow>& rows) {
  struct Entry {
    std::string factor, lo_level, hi_level;
    double nominal, lo, hi;
  };
  std::string out = study_files::Join(study_files::kTornadoColumns) + "\n";
  for (std::size_t e = 0; e < d.estimators.size(); ++e) {
    for (std::size_t m = 0; m < d.metrics.size(); ++m) {
      for (std::size_t block_start = 0; block_start < rows.size();) {
        std::size_t block_end = block_start;
        while (block_end < rows.size() && rows[block_end].context == rows[block_start].context)
          ++block_end;
        std::vector<Entry> entries;
        for (std::size_t i = block_start; i < block_end;) {
          std::size_t j = i;
          Entry en{rows[i].factor, "", "", PointMean(d, rows[i].nominal, e, m), kNaN, kNaN};
          for (; j < block_end && rows[j].factor == rows[i].factor; ++j) {
            const double v = PointMean(d, rows[j].point, e, m);
            if (!std::isfinite(v)) continue;
            if (!(v >= en.lo)) {
              en.lo = v;
              en.lo_level = rows[j].level_text;
            }
            if (!(v <= en.hi)) {
              en.hi = v;
              en.hi_level = rows[j].level_text;
            }
          }
          entries.push_back(en);
          i = j;
        }
        std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
          const double ra = std::isfinite(a.hi - a.lo) ? a.hi - a.lo : -1.0;
          const double rb = std::isfinite(b.hi - b.lo) ? b.hi - b.lo : -1.0;
          return ra > rb;
        });
        for (std::size_t k = 0; k < entries.size(); ++k) {
          const Entry& en = entries[k];
          std::string line = d.estimators[e] + "," + d.metrics[m] + "," +
                             CsvQuote(rows[block_start].context) + "," + std::to_string(k + 1) +
                             "," + CsvQuote(en.factor);
          for (double v : {en.nominal, en.lo, en.hi}) {
            line += ",";
            AppendDouble(v, &line);
          }
          line += "," + CsvQuote(en.lo_level) + "," + CsvQuote(en.hi_level) + ",";
          AppendDouble(en.hi - en.lo, &line);
          out += line + "\n";
        }
        block_start = block_end;
      }
    }
  }
  return out;
}

std::string MorrisCsv(const StudyData& d) {
  std::string out = study_files::Join(study_files::kMorrisColumns) + "\n";
  std::vector<PointTag> tags;
  std::vector<std::vector<double>> values;
  int trajectories = 0;
  for (const auto& p : d.points) {
    tags.push_back(p.tag);
    values.push_back(p.values);
    trajectories = std::max(trajectories, p.tag.row + 1);
  }
  const int k = static_cast<int>(d.factors.size());
  for (std::size_t e = 0; e < d.estimators.size(); ++e) {
    for (std::size_t m = 0; m < d.metrics.size(); ++m) {
      std::vector<double> y(d.points.size());
      for (std::size_t p = 0; p < d.points.size(); ++p) y[p] = PointMean(d, p, e, m);
      const auto effects =
          MorrisElementaryEffects(tags, values, y, k, MorrisDelta(d.morris_levels));
      for (int f = 0; f < k; ++f) {
        const auto& ef = effects[static_cast<std::size_t>(f)];
        const MorrisIndices mi =
            MorrisFromEffects(ef, d.bootstrap, d.confidence,
                              d.seed ^ (e * 1000003u + m * 1009u + static_cast<unsigned>(f)));
        std::string line = d.estimators[e] + "," + d.metrics[m] + "," +
                           CsvQuote(d.factors[static_cast<std::size_t>(f)]);
        for (double v : {mi.mu, mi.mu_star, mi.sigma, mi.mu_star_conf}) {
          line += ",";
          AppendDouble(v, &line);
        }
        line += "," + std::to_string(ef.size()) + "," +
                std::to_string(trajectories - static_cast<int>(ef.size()));
        out += line + "\n";
      }
    }
  }
  return out;
}

std::string SobolCsv(const StudyData& d) {
  std::string out = study_files::Join(study_files::kSobolColumns) + "\n";
  const std::size_t k = d.factors.size();
  int n_base = 0;
  for (const auto& p : d.points) n_base = std::max(n_base, p.tag.row + 1);
  // Point index of A_j, B_j and AB_j^(i).
  std::vector<std::size_t> a(static_cast<std::size_t>(n_base)), b(static_cast<std::size_t>(n_base));
  std::vector<std::vector<std::size_t>> ab(
      k, std::vector<std::size_t>(static_cast<std::size_t>(n_base)));
  for (std::size_t p = 0; p < d.points.size(); ++p) {
    const PointTag& t = d.points[p].tag;
    const auto j = static_cast<std::size_t>(t.row);
    if (t.block == "A") a[j] = p;
    if (t.block == "B") b[j] = p;
    if (t.block == "AB" && t.factor >= 0) ab[static_cast<std::size_t>(t.factor)][j] = p;
  }
  for (std::size_t e = 0; e < d.estimators.size(); ++e) {
    for (std::size_t m = 0; m < d.metrics.size(); ++m) {
      std::vector<double> ya, yb;
      std::vector<std::vector<double>> yab(k);
      for (std::size_t j = 0; j < static_cast<std::size_t>(n_base); ++j) {
        bool complete =
            std::isfinite(PointMean(d, a[j], e, m)) && std::isfinite(PointMean(d, b[j], e, m));
        for (std::size_t i = 0; i < k && complete; ++i)
          complete = std::isfinite(PointMean(d, ab[i][j], e, m));
        if (!complete) continue;
        ya.push_back(PointMean(d, a[j], e, m));
        yb.push_back(PointMean(d, b[j], e, m));
        for (std::size_t i = 0; i < k; ++i) yab[i].push_back(PointMean(d, ab[i][j], e, m));
      }
      const SobolResult r =
          AnalyzeSobol(ya, yb, yab, d.bootstrap, d.confidence, d.seed ^ (e * 1000003u + m * 1009u));
      for (std::size_t i = 0; i < k; ++i) {
        const SobolIndices& s = r.factors[i];
        std::string line = d.estimators[e] + "," + d.metrics[m] + "," + CsvQuote(d.factors[i]);
        for (double v :
             {s.s1, s.s1_conf, s.s1_low, s.s1_high, s.st, s.st_conf, s.st_low, s.st_high}) {
          line += ",";
          AppendDouble(v, &line);
        }
        line += "," + std::to_string(n_base) + "," + std::to_string(ya.size()) + "," +
                std::to_string(static_cast<std::size_t>(n_base) - ya.size()) + ",";
        AppendDouble(r.variance, &line);
        out += line + "\n";
      }
    }
  }
  return out;
}

// SRC and PRCC of every factor column, per estimator, metric and scenario, from the per-point means
// over seeds (points whose mean is not finite are dropped and counted).
std::string RegressionCsv(const StudyData& d) {
  std::string out = study_files::Join(study_files::kRegressionColumns) + "\n";
  std::vector<std::string> scenarios;
  for (const auto& p : d.points) {
    if (std::find(scenarios.begin(), scenarios.end(), p.scenario) == scenarios.end())
      scenarios.push_back(p.scenario);
  }
  for (std::size_t e = 0; e < d.estimators.size(); ++e) {
    for (std::size_t m = 0; m < d.metrics.size(); ++m) {
      for (std::size_t s = 0; s < scenarios.size(); ++s) {
        std::vector<std::vector<double>> x;
        std::vector<double> y;
        std::size_t dropped = 0;
        for (std::size_t p = 0; p < d.points.size(); ++p) {
          if (d.points[p].scenario != scenarios[s]) continue;
          const double v = PointMean(d, p, e, m);
          if (!std::isfinite(v)) {
            ++dropped;
            continue;
          }
          x.push_back(d.points[p].values);
          y.push_back(v);
        }
        const RegressionResult r =
            AnalyzeRegression(x, y, static_cast<int>(d.factors.size()), d.bootstrap, d.confidence,
                              d.seed ^ (e * 1000003u + m * 1009u + s * 17u));
        for (std::size_t f = 0; f < d.factors.size(); ++f) {
          const RegressionIndices& ri = r.factors[f];
          std::string line = d.estimators[e] + "," + d.metrics[m] + "," + CsvQuote(scenarios[s]) +
                             "," + CsvQuote(d.factors[f]);
          for (double v : {ri.src, ri.src_low, ri.src_high, ri.prcc, ri.prcc_low, ri.prcc_high,
                           r.r2, r.r2_rank}) {
            line += ",";
            AppendDouble(v, &line);
          }
          line += "," + std::to_string(y.size()) + "," + std::to_string(dropped);
          out += line + "\n";
        }
      }
    }
  }
  return out;
}

}  // namespace

AnalysisSummary AnalyzeStudy(const std::filesystem::path& dir) {
  const StudyData d = Load(dir);
  AnalysisSummary summary;
  summary.points = d.points.size();
  summary.runs_failed = d.runs_failed;
  std::set<std::size_t> failed_points;
  for (std::size_t i = 0; i < d.cells.size(); ++i) {
    if (d.cells[i].failed > 0) failed_points.insert(i / d.estimators.size());
  }
  summary.points_with_failures = failed_points.size();
  auto write = [&](const std::string& name, const std::string& text) {
    WriteFileAtomically(dir / name, text);
    summary.files.push_back(name);
  };
  auto write_summary = [&](const char* name) {
    AtomicFile file(dir / name);
    WriteSummaryCsv(d, file.stream());
    file.Commit();
    summary.files.push_back(name);
  };
  write_summary(study_files::kSummary);
  if (d.design_type == "oat") {
    const std::vector<OatRow> rows = OatRows(d);
    write(study_files::kOat, OatCsv(d, rows));
    write(study_files::kTornado, TornadoCsv(d, rows));
  } else if (d.design_type == "grid") {
    write_summary(study_files::kGrid);
    if (!d.factors.empty()) write(study_files::kRegression, RegressionCsv(d));
  } else if (d.design_type == "lhs" || d.design_type == "table") {
    write(study_files::kRegression, RegressionCsv(d));
  } else if (d.design_type == "morris") {
    write(study_files::kMorris, MorrisCsv(d));
  } else if (d.design_type == "sobol") {
    write(study_files::kSobol, SobolCsv(d));
  }
  return summary;
}

}  // namespace aerosens::sweeps
