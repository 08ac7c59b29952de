// The Python module `aerosens` (docs/python.md): the library's run and simulation from Python.
//
//   aerosens.run(scenario, seed=1, errors=None, estimator=None, estimator_aircraft=None,
//                settling_time_s=10.0) -> dict     (the JSON of `aerosens run --json`)
//   aerosens.simulate(scenario, seed=1) -> dict     (column name -> numpy float64 array)
//
// Both release the GIL while the library works. Bad input (an InputError, whose message names the
// file, line and key as the command line prints it) is a ValueError; a failed job a RuntimeError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/version.h"
#include "core/evaluation/evaluate.h"
#include "core/flight_log/flight_log_csv.h"
#include "core/metrics/metrics.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "sweeps/run_setup.h"

namespace py = pybind11;

namespace aerosens::python {
namespace {

// The seed as the command line takes it: a non-negative integer.
std::uint64_t CheckedSeed(long long seed) {
  if (seed < 0) {
    throw InputError("expected a non-negative integer seed, got '" + std::to_string(seed) + "'");
  }
  return static_cast<std::uint64_t>(seed);
}

// {"CL0": 0.05, "CD0": "-10%"} -> {"CL0=0.05", "CD0=-10%"}, in the dict's order: a number is
// written as Python's repr (the shortest text that reads back to the same double), a string is
// taken as the command line's VALUE.
std::vector<std::string> ErrorTexts(const py::object& errors) {
  std::vector<std::string> texts;
  if (errors.is_none()) return texts;
  if (!py::isinstance<py::dict>(errors)) {
    throw py::type_error("errors must be a dict such as {\"CL0\": 0.05, \"CD0\": \"-10%\"}");
  }
  for (const auto& [key, value] : errors.cast<py::dict>()) {
    if (!py::isinstance<py::str>(key)) throw py::type_error("errors: keys must be strings");
    std::string text;
    if (py::isinstance<py::str>(value)) {
      text = value.cast<std::string>();
    } else if ((py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) &&
               !py::isinstance<py::bool_>(value)) {
      text = py::repr(value).cast<std::string>();
    } else {
      throw py::type_error("errors['" + key.cast<std::string>() +
                           "']: expected a number or a string such as \"-10%\"");
    }
    texts.push_back(key.cast<std::string>() + "=" + text);
  }
  return texts;
}

// `aerosens run` (apps/cmd_run.cc) as a function: the same set-up (sweeps/run_setup.h), so the
// same JSON, provenance included.
std::string RunJson(const std::filesystem::path& scenario_path, std::uint64_t seed,
                    const std::vector<std::string>& error_texts,
                    const std::optional<std::filesystem::path>& estimator,
                    const std::optional<std::filesystem::path>& estimator_aircraft,
                    double settling_time_s) {
  sweeps::RunRequest request;
  request.scenario = scenario_path;
  request.estimator = estimator.value_or(std::filesystem::path());
  request.estimator_aircraft = estimator_aircraft.value_or(std::filesystem::path());
  request.errors = error_texts;
  request.settling_time_s = settling_time_s;
  request.seed = seed;
  const sweeps::RunSetup setup = sweeps::PrepareRun(request);
  return RunResultToJson(
      RunScenario(setup.scenario, setup.aircraft, setup.options, seed, setup.metrics),
      &setup.provenance);
}

py::object Run(const std::filesystem::path& scenario, long long seed, const py::object& errors,
               const std::optional<std::filesystem::path>& estimator,
               const std::optional<std::filesystem::path>& estimator_aircraft,
               double settling_time_s) {
  const std::vector<std::string> error_texts = ErrorTexts(errors);
  std::string json;
  {
    py::gil_scoped_release release;
    json = RunJson(scenario, CheckedSeed(seed), error_texts, estimator, estimator_aircraft,
                   settling_time_s);
  }
  return py::module_::import("json").attr("loads")(json);
}

struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
};

// The columns of the flight log CSV that `aerosens simulate` writes (docs/file-formats.md), read
// back from that very text: one value per row, NaN where the column's stream has no sample.
Columns CsvColumns(const std::string& csv) {
  Columns c;
  std::size_t pos = 0;
  bool header = true;
  while (pos < csv.size()) {
    std::size_t end = csv.find('\n', pos);
    if (end == std::string::npos) end = csv.size();
    const std::string_view line(csv.data() + pos, end - pos);
    pos = end + 1;
    if (line.empty() || line.front() == '#') continue;
    std::size_t column = 0, start = 0;
    while (start <= line.size()) {
      std::size_t comma = line.find(',', start);
      if (comma == std::string_view::npos) comma = line.size();
      const std::string cell(line.substr(start, comma - start));
      if (header) {
        c.names.push_back(cell);
        c.values.emplace_back();
      } else {
        if (column >= c.values.size()) throw JobError("flight log CSV: a row has too many cells");
        c.values[column].push_back(cell.empty() ? std::nan("")
                                                : std::strtod(cell.c_str(), nullptr));
      }
      ++column;
      start = comma + 1;
    }
    if (!header && column != c.values.size()) throw JobError("flight log CSV: a row is short");
    header = false;
  }
  return c;
}

py::dict Simulate(const std::filesystem::path& scenario_path, long long seed) {
  Columns columns;
  {
    py::gil_scoped_release release;
    const Scenario scenario = LoadScenario(scenario_path);
    const FlightLog log = aerosens::Simulate(scenario, CheckedSeed(seed));
    std::ostringstream csv;
    WriteFlightLogCsv(log, csv);
    columns = CsvColumns(csv.str());
  }
  py::dict out;
  for (std::size_t i = 0; i < columns.names.size(); ++i) {
    const std::vector<double>& v = columns.values[i];
    py::array_t<double> array(static_cast<py::ssize_t>(v.size()));
    if (!v.empty()) std::memcpy(array.mutable_data(), v.data(), v.size() * sizeof(double));
    out[py::str(columns.names[i])] = std::move(array);
  }
  return out;
}

}  // namespace
}  // namespace aerosens::python

PYBIND11_MODULE(aerosens, m) {
  using namespace aerosens::python;
  m.doc() =
      "aerosens: wind estimation with an aerodynamic-model EKF for small UAVs (docs/python.md).";
  m.attr("__version__") = aerosens::Version();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const aerosens::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const aerosens::JobError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  m.def("run", &Run, py::arg("scenario"), py::arg("seed") = 1, py::arg("errors") = py::none(),
        py::arg("estimator") = py::none(), py::arg("estimator_aircraft") = py::none(),
        py::arg("settling_time_s") = aerosens::MetricsOptions{}.settling_time_s,
        "Simulate the scenario, run the estimators and return the metrics: the dict of\n"
        "`aerosens run SCENARIO --json` with the same options. errors: {NAME: VALUE}, VALUE a\n"
        "number (absolute offset, e.g. {'CL0': 0.05}) or a string ('+0.05', '-10%'), applied to\n"
        "the estimator's copy of the aircraft only.");
  m.def("simulate", &Simulate, py::arg("scenario"), py::arg("seed") = 1,
        "Simulate the scenario and return its flight log: {column: numpy float64 array}, the\n"
        "columns of `aerosens simulate SCENARIO -o LOG.csv` (NaN where a stream has no sample).");
}
