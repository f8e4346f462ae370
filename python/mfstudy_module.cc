// The compiled half of the Python module `mfstudy` (docs/python.md): the
// study reader, the study driver and one run in memory, with JSON crossing
// as text (the Python half parses it) and a run's log as NumPy columns.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "study/app/identify_command.h"
#include "study/app/run_cache.h"
#include "study/app/study_driver.h"
#include "study/config/config.h"
#include "study/config/config_error.h"
#include "study/run/run_log.h"
#include "study/run/run_metrics.h"
#include "study/run/run_outcome.h"
#include "study/run/runner.h"

namespace py = pybind11;

namespace mfstudy::study {
namespace {

const RunConfig& FindRun(const StudyConfig& study, const std::string& name) {
  for (const RunConfig& r : study.runs)
    if (r.case_name + "/" + r.run_name == name) return r;
  throw py::key_error("no run " + name + " in study " + study.name);
}

// The resolved runs, each a dict of text fields and JSON text.
py::list ListRuns(const StudyConfig& study) {
  py::list runs;
  for (const RunConfig& r : study.runs) {
    py::dict d;
    d["case"] = r.case_name;
    d["run"] = r.run_name;
    d["study_run"] = r.study_run_name;
    d["config_json"] = r.resolved.dump();
    d["sweep_json"] = r.sweep_values.dump();
    runs.append(d);
  }
  return runs;
}

// A column's arrays under the CSV's field names (CsvFieldNames): one per
// field.
struct ColumnArrays {
  py::dict* out;
  const std::vector<TickRecord>* ticks;
  std::vector<std::string> names;
  CsvForm form;

  template <typename Get>
  void AddDoubles(const std::string& key, Get get) const {
    py::array_t<double> a(static_cast<py::ssize_t>(ticks->size()));
    auto v = a.mutable_unchecked<1>();
    for (size_t i = 0; i < ticks->size(); ++i) v(i) = get((*ticks)[i]);
    (*out)[py::str(key)] = a;
  }
  void operator()(double TickRecord::*m) const {
    AddDoubles(names[0], [m](const TickRecord& r) { return r.*m; });
  }
  void operator()(int TickRecord::*m) const {
    py::array_t<long> a(static_cast<py::ssize_t>(ticks->size()));
    auto v = a.mutable_unchecked<1>();
    for (size_t i = 0; i < ticks->size(); ++i) v(i) = (*ticks)[i].*m;
    (*out)[py::str(names[0])] = a;
  }
  template <typename Status>
  void AddNames(Status TickRecord::*m) const {
    py::list values;
    for (const TickRecord& r : *ticks)
      values.append(std::string(control::ToString(r.*m)));
    (*out)[py::str(names[0])] = values;
  }
  void operator()(control::SolveStatus TickRecord::*m) const { AddNames(m); }
  void operator()(control::EstimatorStatus TickRecord::*m) const {
    AddNames(m);
  }
  void operator()(Eigen::Vector3d TickRecord::*m) const {
    for (int k = 0; k < 3; ++k)
      AddDoubles(names[k], [m, k](const TickRecord& r) { return (r.*m)[k]; });
  }
  void operator()(Eigen::VectorXd TickRecord::*m) const {
    if (form == CsvForm::kDeepest) {
      AddDoubles(names[0], [m](const TickRecord& r) {
        return (r.*m).size() ? (r.*m).maxCoeff() : 0.0;
      });
      return;
    }
    for (size_t k = 0; k < names.size(); ++k)
      AddDoubles(names[k], [m, k](const TickRecord& r) { return (r.*m)[k]; });
  }
};

// The log's columns in the CSV's order and names.
py::dict LogColumns(const RunLog& log) {
  py::dict out;
  for (const TickColumn& c : TickColumns())
    std::visit(
        ColumnArrays{&out, &log.ticks, CsvFieldNames(c, log.num_dofs), c.form},
        c.member);
  return out;
}

// One run of the study simulated in memory: no file is written.
py::dict Simulate(const StudyConfig& study, const std::string& name) {
  const RunConfig& config = FindRun(study, name);
  RunOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = SimulateRun(config);
  }
  py::dict d;
  d["status"] = std::string(ToString(outcome.status));
  d["message"] = outcome.message;
  d["reasons"] = outcome.reasons;
  d["metrics_json"] = ToJson(outcome.metrics).dump();
  d["solver_json"] = ToJson(outcome.solver).dump();
  d["log"] = LogColumns(outcome.log);
  return d;
}

// A run's whole log from its run cache entry, verified first (a cache entry
// is untrusted input): None where the entry keeps no log.
py::object ReadCachedLog(const std::string& entry_dir) {
  RunOutcome outcome;
  {
    py::gil_scoped_release release;
    const nlohmann::json entry = VerifyCacheEntry(entry_dir);
    if (!entry.value("log", true)) return py::none();
    outcome = ReadCachedOutcome(entry_dir);
  }
  return LogColumns(outcome.log);
}

// `mfstudy identify`'s fit of a log, nothing written: the log a CSV file
// (`path`) or CSV text (`text`, named `source`); `model` a law or "auto".
// Returns identify.json's text.
std::string Identify(const std::string& path, const std::string& text,
                     const std::string& source, const std::string& model) {
  std::optional<model::ContactLaw> law;
  if (model != "auto") {
    law = model::ParseContactLaw(model);
    if (!law)
      throw std::invalid_argument("model = " + model +
                                  ": must be linear, kelvin_voigt, "
                                  "hunt_crossley or auto");
  }
  py::gil_scoped_release release;
  ContactLog log;
  if (path.empty()) {
    std::istringstream in(text);
    log = ParseContactLog(in, source);
  } else {
    log = LoadContactLog(path);
  }
  return IdentifyContactLog(log, law, true).json.dump();
}

// `--engine`'s overrides from its name (None: none).
StudyOverrides MakeOverrides(const std::optional<std::string>& engine) {
  StudyOverrides overrides;
  if (!engine) return overrides;
  overrides.engine = mfstudy::model::ParseEngine(*engine);
  if (!overrides.engine)
    throw std::invalid_argument("engine: \"" + *engine +
                                "\" is not one of \"simbody\", \"mujoco\"");
  return overrides;
}

// `mfstudy run` with the study already read: the same selection, cache,
// publishing and exit code. After each run simulated, Python's pending
// signals are checked (Ctrl-C raises KeyboardInterrupt there, which stops
// the study as an interruption does) and `progress(run, status, done,
// total)` is called if given. Returns (results.json's text, exit code).
std::pair<std::string, int> RunStudyFromPython(
    const StudyConfig& study, const std::string& out_dir, int jobs,
    const std::vector<std::string>& only, const std::array<int, 2>& shard,
    bool force, const py::object& progress) {
  StudyOptions options;
  options.out_dir = out_dir.empty() ? "out/" + study.name : out_dir;
  options.jobs = jobs;
  options.force = force;
  options.on_run_simulated = [&progress](const std::string& run,
                                         RunStatus status, size_t done,
                                         size_t total) {
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none())
      progress(run, std::string(ToString(status)), done, total);
  };
  nlohmann::json results;
  {
    py::gil_scoped_release release;
    results = RunSelection(study, only, shard, options);
  }
  return {results.dump(), CountFailed(results) > 0 ? 1 : 0};
}

}  // namespace
}  // namespace mfstudy::study

PYBIND11_MODULE(_mfstudy, m) {
  using namespace mfstudy::study;
  m.doc() = "mfstudy's compiled half; use the package `mfstudy`.";
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::class_<StudyConfig, std::shared_ptr<StudyConfig>>(m, "Study")
      .def_readonly("name", &StudyConfig::name)
      .def_readonly("description", &StudyConfig::description)
      .def_readonly("source_path", &StudyConfig::source_path)
      .def("runs", &ListRuns)
      .def("simulate", &Simulate, py::arg("name"))
      .def("run", &RunStudyFromPython, py::arg("out"), py::arg("jobs"),
           py::arg("only"), py::arg("shard"), py::arg("force"),
           py::arg("progress"));
  m.def("read_cached_log", &ReadCachedLog, py::arg("entry_dir"));
  m.def("identify", &Identify, py::arg("path"), py::arg("text"),
        py::arg("source"), py::arg("model"));
  m.def(
      "engine_available",
      [](const std::string& name) {
        const auto engine = mfstudy::model::ParseEngine(name);
        return engine && mfstudy::model::IsAvailable(*engine);
      },
      py::arg("name"));
  m.def(
      "load_study",
      [](const std::string& path, const std::optional<std::string>& engine) {
        return std::make_shared<StudyConfig>(
            LoadStudy(path, MakeOverrides(engine)));
      },
      py::arg("path"), py::arg("engine"));
  m.def(
      "parse_study",
      [](const std::string& text, const std::string& path,
         const std::optional<std::string>& engine) {
        return std::make_shared<StudyConfig>(
            ParseStudy(text, path, MakeOverrides(engine)));
      },
      py::arg("text"), py::arg("path"), py::arg("engine"));
}
