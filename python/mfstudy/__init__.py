"""mfstudy from Python: studies as data, results as DataFrames.

    import mfstudy
    study = mfstudy.load_study("data/studies/paper.json")   # or a dict
    results = study.run(out="out/paper", jobs=2)            # as `mfstudy run`
    results.runs                                             # a DataFrame
    one = study.simulate("planar_fixed_point/rnn")           # in memory
    one.log                                                  # the CSV's columns

docs/python.md has the whole of it. The study reader, the driver and the
simulation are the program's own (the compiled module _mfstudy); a study
that breaks a rule raises ConfigError with the file, key, value and rule.
"""

import json
import os
import re

from . import _mfstudy

# pandas is imported where a DataFrame is made: a study run from a script
# does not pay for it.

__all__ = ["ConfigError", "Study", "Results", "Run", "identify", "load_study",
           "open_results", "simulate"]


class ConfigError(ValueError):
    """A study that breaks a rule: `file`, `key`, `value`, `rule` as the
    message names them (None where the message has another form)."""

    # "FILE: KEY = VALUE: RULE", the reader's form (docs/studies.md), or
    # "FILE: KEY: RULE" where there is no value (a key missing).
    _FORMS = (re.compile(r"^(?P<file>[^:]+): (?P<key>[^=:]+?) = "
                         r"(?P<value>.*?): (?P<rule>.+)$", re.S),
              re.compile(r"^(?P<file>[^:]+): (?P<key>[^=:]+?): "
                         r"(?P<rule>.+)$", re.S))

    def __init__(self, message):
        super().__init__(message)
        parts = {}
        for form in self._FORMS:
            match = form.match(message)
            if match:
                parts = match.groupdict()
                break
        self.file = parts.get("file")
        self.key = parts.get("key")
        self.value = parts.get("value")
        self.rule = parts.get("rule")


def _reading(call, *args):
    try:
        return call(*args)
    except _mfstudy.ConfigError as e:
        raise ConfigError(str(e)) from None


def load_study(study, base_dir=None, engine=None):
    """A validated study from a path, or from a dict as the JSON file would
    hold it; a dict's relative paths resolve against `base_dir` (default:
    the working directory). `engine` ("simbody", "mujoco") sets every run's
    plant.engine, as `mfstudy run --engine` does."""
    if isinstance(study, dict):
        # The dict's own name stays out of the path: relative paths resolve
        # against base_dir whatever the study calls itself.
        base = os.path.abspath(base_dir or os.getcwd())
        return Study(_reading(_mfstudy.parse_study, json.dumps(study),
                              os.path.join(base, "<dict>"), engine))
    return Study(_reading(_mfstudy.load_study, os.fspath(study), engine))


def engine_available(name):
    """Whether this build has the engine ("simbody" always; "mujoco" where
    it was built with MuJoCo)."""
    return _mfstudy.engine_available(name)


def simulate(run_config, base_dir=None):
    """One run simulated in memory from a one-run study: a path or a dict,
    e.g. a run's `config` from Study.runs() or an output's
    config/<case>/<run>.json. A study of several runs raises ValueError."""
    study = load_study(run_config, base_dir)
    runs = study.runs()
    if len(runs) != 1:
        raise ValueError("simulate: the study has %d runs, not one (use "
                         "Study.simulate(\"CASE/RUN\"))" % len(runs))
    return study.simulate(runs[0]["case"] + "/" + runs[0]["run"])


class Study:
    """A study read and validated, every run resolved."""

    def __init__(self, handle):
        self._handle = handle

    @property
    def name(self):
        return self._handle.name

    @property
    def description(self):
        return self._handle.description

    def runs(self):
        """The resolved runs: a list of dicts with `case`, `run`,
        `study_run` (the study file's run a sweep generated it from),
        `config` (the run as a one-run study, docs/studies.md) and `sweep`
        (the swept values)."""
        return [{"case": r["case"], "run": r["run"],
                 "study_run": r["study_run"],
                 "config": json.loads(r["config_json"]),
                 "sweep": json.loads(r["sweep_json"])}
                for r in self._handle.runs()]

    def run(self, out=None, jobs=1, only=(), shard=None, force=False,
            progress=None):
        """Runs the study as `mfstudy run STUDY --out OUT --jobs JOBS
        --only ... --shard K/N [--force]` does (the same selection, run
        cache, publishing and report) and returns its Results; the exit
        code the program would give is Results.exit_code. `progress(run,
        status, done, total)` is called after each run simulated. Ctrl-C
        (or an exception from `progress`) stops the study after the runs in
        flight: what finished stays in the run cache, nothing is published,
        and the exception is raised here."""
        k, n = shard if shard else (0, 0)
        text, code = _reading(self._handle.run, out or "", int(jobs),
                              list(only), [int(k), int(n)], bool(force),
                              progress)
        folder = out or os.path.join("out", self.name)
        return Results(folder, json.loads(text), code)

    def simulate(self, name):
        """One run, `CASE/RUN`, simulated in memory (no file written): the
        same numbers as the program's run of it."""
        return Run(name, self._handle.simulate(name))


class Run:
    """One run simulated in memory: `status`, `message`, `reasons`,
    `metrics` and `solver` (as results.json has them) and `log`, a
    DataFrame with the CSV's columns."""

    def __init__(self, name, raw):
        self.name = name
        self.status = raw["status"]
        self.message = raw["message"]
        self.reasons = list(raw["reasons"])
        self.metrics = json.loads(raw["metrics_json"])
        self.solver = json.loads(raw["solver_json"])
        import pandas
        self.log = pandas.DataFrame(raw["log"])


class Results:
    """A study's output folder: `json` (results.json), `runs` (a DataFrame,
    one row per run: case, run, engine, status, reasons, each swept value as
    `sweep.<key path>`, each scalar metric, and `force_loop`, the stability
    verdict where the run has one),
    `exit_code` (what `mfstudy run` would exit with; None when opened)."""

    def __init__(self, folder, results, exit_code=None):
        self.folder = folder
        self.json = results
        self.exit_code = exit_code
        self._runs = None

    @property
    def runs(self):
        if self._runs is None:
            self._runs = _runs_frame(self.json)
        return self._runs

    @property
    def comparison(self):
        """The paper comparison, a row per figure compared: `case` and the
        row's keys (`figure`, `source`, `paper`, `ours`, `deviation`,
        `band`, `verdict`, `note`; docs/outputs.md)."""
        return _frame([dict(case=case, **row)
                       for case, entry in self._cases()
                       for row in entry.get("comparison", [])])

    @property
    def limit_events(self):
        """Every interval a joint reached or exceeded a bound: `case`,
        `run`, `joint`, `bound`, `kind`, `t_start_s`, `t_end_s`,
        `extreme`."""
        return _frame([dict(case=case, run=run, **event)
                       for case, run, r in self._runs_json()
                       for event in r.get("limit_events", [])])

    @property
    def segments(self):
        """The stretches of constant material of runs that have them
        (metrics.k_f_estimate.segments): `case`, `run` and each scalar of
        a segment; the offline fit's keys as `offline_fit.<key>`."""
        rows = []
        for case, run, r in self._runs_json():
            estimate = r.get("metrics", {}).get("k_f_estimate", {})
            for segment in estimate.get("segments", []):
                row = {"case": case, "run": run}
                for key, value in segment.items():
                    if key != "offline_fit":
                        row[key] = value
                for key, value in (segment.get("offline_fit") or {}).items():
                    row["offline_fit." + key] = value
                rows.append(row)
        return _frame(rows)

    def _cases(self):
        cases = self.json["cases"]
        for case in self.json.get("case_order", list(cases)):
            yield case, cases[case]

    def _runs_json(self):
        for case, entry in self._cases():
            for run in entry.get("run_order", list(entry["runs"])):
                yield case, run, entry["runs"][run]

    def log(self, case, run):
        """The run's whole log as a DataFrame with the CSV's columns: from
        its run cache entry, verified and decoded (no text parsed), where
        the entry keeps it; else from its CSV (every kept tick, docs/
        outputs.md); None where there is neither."""
        import pandas
        entry = self.json["cases"][case]["runs"][run]
        digest = str(entry.get("hash", ""))
        if re.fullmatch(r"[0-9a-f]{64}", digest):
            cached = os.path.join(self.folder, ".cache", digest)
            if os.path.isdir(cached):
                columns = _mfstudy.read_cached_log(cached)
                if columns is not None:
                    return pandas.DataFrame(columns)
        if not entry.get("csv"):
            return None
        return pandas.read_csv(os.path.join(self.folder, entry["csv"]),
                               float_precision="round_trip")


def open_results(folder):
    """The Results of an output folder (`mfstudy run --out FOLDER`)."""
    with open(os.path.join(folder, "results.json")) as f:
        return Results(folder, json.load(f))


def _frame(rows):
    import pandas
    return pandas.DataFrame(rows)


def _runs_frame(results):
    import pandas
    rows = []
    for case in results.get("case_order", list(results["cases"])):
        entry = results["cases"][case]
        for run in entry.get("run_order", list(entry["runs"])):
            r = entry["runs"][run]
            row = {"case": case, "run": run,
                   "engine": r.get("engine", "simbody"),
                   "status": r["status"],
                   "reasons": list(r.get("reasons", []))}
            for key, value in r.get("sweep", {}).items():
                row["sweep." + key] = value
            for key, value in r.get("metrics", {}).items():
                if value is None or isinstance(value, (int, float)):
                    row[key] = value
            stability = r.get("metrics", {}).get("force_stability")
            if stability:
                row["force_loop"] = stability["verdict"]
            rows.append(row)
    return pandas.DataFrame(rows)


def identify(log, model="auto"):
    """`mfstudy identify` of a log, nothing written: `log` a CSV path or a
    DataFrame with the columns `depth`, `force` and, if there, `depth_rate`
    and `t` (a run's log qualifies); `model` "linear", "kelvin_voigt",
    "hunt_crossley" or "auto". Returns identify.json's content as a dict:
    the law, status, each parameter's value and standard error, their
    covariance (`covariance.parameters`, `covariance.matrix`), rms_N, and
    for "auto" every law's AIC and BIC. A log it cannot use raises
    ValueError naming the column or row and the rule."""
    if isinstance(log, (str, os.PathLike)):
        text = _mfstudy.identify(os.fspath(log), "", "", model)
    else:
        columns = [c for c in ("t", "depth", "force", "depth_rate")
                   if c in log.columns]
        text = _mfstudy.identify("", log[columns].to_csv(index=False),
                                 "<DataFrame>", model)
    return json.loads(text)
