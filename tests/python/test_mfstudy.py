"""The Python module against the program: a study given as a dict is the
study of its file, errors carry their key, a run simulated in memory is the
program's run tick for tick, and a study run from Python publishes what
`mfstudy run` publishes."""

import json
import os
import subprocess
import sys

import numpy
import pandas
import pytest

import mfstudy

SOURCE = os.environ["MFSTUDY_SOURCE_DIR"]
BINARY = os.environ["MFSTUDY_BINARY"]
PAPER = os.path.join(SOURCE, "data", "studies", "paper.json")
ONE_RUN = "planar_fixed_point/rnn"


def paper_dict():
    with open(PAPER) as f:
        return json.load(f)


def without_wall_times(value):
    """results.json as it is the same from one run of a config to the next
    (docs/outputs.md): wall times apart."""
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items()
                if not k.endswith("wall_s")}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value


def test_a_study_as_a_dict_is_the_study_of_its_file():
    from_file = mfstudy.load_study(PAPER)
    from_dict = mfstudy.load_study(paper_dict(),
                                   base_dir=os.path.dirname(PAPER))
    assert from_dict.name == from_file.name == "paper"
    assert from_dict.runs() == from_file.runs()
    assert len(from_file.runs()) == 13


def test_an_error_carries_the_key_value_and_rule():
    study = paper_dict()
    study["cases"][0]["plant"] = {"stiffness_N_per_m": -1000}
    with pytest.raises(mfstudy.ConfigError) as error:
        mfstudy.load_study(study, base_dir=os.path.dirname(PAPER))
    e = error.value
    assert e.key == ("cases[0](planar_fixed_point).runs[rnn]"
                     ".plant.stiffness_N_per_m")
    assert e.value == "-1000"
    assert e.rule == "must be >= 1 and <= 1e12"
    assert isinstance(e, ValueError)
    with pytest.raises(mfstudy.ConfigError) as missing:
        mfstudy.load_study({"study": "x", "cases": [{"name": "c"}]})
    assert missing.value.key == "cases[0].runs"
    assert missing.value.value is None


def test_simulate_is_the_programs_run_tick_for_tick(tmp_path):
    out = tmp_path / "cli"
    subprocess.run([BINARY, "run", PAPER, "--only", ONE_RUN, "--out",
                    str(out), "-q"], check=True)
    csv = pandas.read_csv(out / "runs" / "planar_fixed_point" / "rnn.csv",
                          float_precision="round_trip")
    run = mfstudy.load_study(PAPER).simulate(ONE_RUN)
    assert list(run.log.columns) == list(csv.columns)
    assert len(run.log) == len(csv) == 5001
    for column in csv.columns:
        ours, theirs = run.log[column], csv[column]
        if theirs.dtype == object:
            assert list(ours) == list(theirs), column
        else:
            assert numpy.array_equal(ours.to_numpy(float),
                                     theirs.to_numpy(float),
                                     equal_nan=True), column
    results = mfstudy.open_results(str(out))
    entry = results.json["cases"]["planar_fixed_point"]["runs"]["rnn"]
    assert run.status == entry["status"] == "ok"
    assert without_wall_times(run.metrics) == \
        without_wall_times(entry["metrics"])


def test_a_study_run_from_python_publishes_what_the_program_does(tmp_path):
    only = ["planar_fixed_point"]
    cli = tmp_path / "cli"
    subprocess.run([BINARY, "run", PAPER, "--out", str(cli), "-q", "--only",
                    only[0]], check=True)
    results = mfstudy.load_study(PAPER).run(out=str(tmp_path / "py"),
                                            jobs=2, only=only)
    assert results.exit_code == 0
    with open(cli / "results.json") as f:
        theirs = json.load(f)
    assert without_wall_times(results.json) == without_wall_times(theirs)
    for name in ("runs", "config", "figures"):
        assert sorted(os.listdir(tmp_path / "py" / name)) == \
            sorted(os.listdir(cli / name))
    # One row per run, as results.json has them.
    frame = mfstudy.open_results(str(tmp_path / "py")).runs
    assert list(frame["run"]) == ["rnn", "rnn_noopt"]
    for _, row in frame.iterrows():
        entry = theirs["cases"][row["case"]]["runs"][row["run"]]
        assert row["status"] == entry["status"]
        assert row["engine"] == entry["engine"] == "simbody"
        assert row["steady_tau_norm_Nm"] == \
            entry["metrics"]["steady_tau_norm_Nm"]
        assert row["force_loop"] == \
            entry["metrics"]["force_stability"]["verdict"]
    # The log from the run cache is the CSV's, value for value.
    log = results.log("planar_fixed_point", "rnn")
    csv = pandas.read_csv(cli / "runs" / "planar_fixed_point" / "rnn.csv",
                          float_precision="round_trip")
    assert list(log.columns) == list(csv.columns) and len(log) == 5001
    for column in csv.columns:
        if csv[column].dtype != object:
            assert numpy.array_equal(log[column].to_numpy(float),
                                     csv[column].to_numpy(float),
                                     equal_nan=True), column


def test_an_engine_set_from_python_is_the_programs_engine(tmp_path):
    """load_study(..., engine=) is `mfstudy run --engine`: the same
    results.json, its overrides and every run's engine; an unknown engine
    is a ValueError."""
    if not mfstudy.engine_available("mujoco"):
        pytest.skip("this build has no MuJoCo (libmujoco-dev)")
    only = ["planar_fixed_point/rnn"]
    cli = tmp_path / "cli"
    subprocess.run([BINARY, "run", PAPER, "--out", str(cli), "-q", "--only",
                    only[0], "--engine", "mujoco"], check=True)
    results = mfstudy.load_study(PAPER, engine="mujoco").run(
        out=str(tmp_path / "py"), only=only)
    with open(cli / "results.json") as f:
        theirs = json.load(f)
    assert without_wall_times(results.json) == without_wall_times(theirs)
    assert theirs["overrides"] == {"engine": "mujoco"}
    assert list(results.runs["engine"]) == ["mujoco"]
    with pytest.raises(ValueError):
        mfstudy.load_study(PAPER, engine="bullet")


def test_a_shard_and_an_unknown_run_are_the_programs_rules(tmp_path):
    study = mfstudy.load_study(PAPER)
    with pytest.raises(mfstudy.ConfigError):
        study.run(out=str(tmp_path / "none"), only=["no_such_case"])
    assert not (tmp_path / "none").exists()
    shard = study.run(out=str(tmp_path / "shard"), only=["planar_fixed_point"],
                      shard=(2, 3))
    assert shard.json["shard"] == {"k": 2, "n": 3}
    assert list(shard.runs["run"]) == ["rnn_noopt"]


def test_progress_is_told_and_an_exception_from_it_interrupts(tmp_path):
    study = mfstudy.load_study(PAPER)
    out = str(tmp_path / "out")

    def stop(run, status, done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        study.run(out=out, only=["planar_fixed_point"], progress=stop)
    assert not os.path.exists(os.path.join(out, "results.json"))
    # The run that finished is in the run cache: only the other runs now.
    seen = []
    results = study.run(out=out, only=["planar_fixed_point"],
                        progress=lambda *told: seen.append(told))
    assert len(seen) == 1
    assert seen[0][1:] == ("ok", 1, 1)
    assert seen[0][0] in ("planar_fixed_point/rnn",
                          "planar_fixed_point/rnn_noopt")
    assert list(results.runs["status"]) == ["ok", "ok"]


def test_identify_is_the_programs_fit(tmp_path):
    out = tmp_path / "cli"
    subprocess.run([BINARY, "run", PAPER, "--only", ONE_RUN, "--out",
                    str(out), "-q"], check=True)
    csv = out / "runs" / "planar_fixed_point" / "rnn.csv"
    subprocess.run([BINARY, "identify", str(csv), "--out",
                    str(tmp_path / "fit"), "--model", "linear"], check=True,
                   stderr=subprocess.DEVNULL)
    with open(tmp_path / "fit" / "identify.json") as f:
        theirs = json.load(f)
    ours = mfstudy.identify(str(csv), model="linear")
    assert ours == theirs
    # From the DataFrame of the same log: the same fit to the last digit.
    frame = mfstudy.load_study(PAPER).simulate(ONE_RUN).log
    from_frame = mfstudy.identify(frame, model="linear")
    assert from_frame["parameters"] == theirs["parameters"]
    assert abs(theirs["parameters"]["k"]["value"] - 1000) < 1
    names = ours["covariance"]["parameters"]
    assert names == ["k", "offset"]
    assert ours["covariance"]["matrix"][0][0] == pytest.approx(
        ours["parameters"]["k"]["stderr"] ** 2, rel=1e-9)
    with pytest.raises(ValueError):
        mfstudy.identify(frame[["t", "force"]], model="linear")


def test_comparison_limit_events_and_segments_are_frames(tmp_path):
    study = paper_dict()
    case = next(c for c in study["cases"]
                if c["name"] == "planar_fixed_point")
    case["report"] = {"k_f_segments": True}
    results = mfstudy.load_study(study, base_dir=os.path.dirname(PAPER)).run(
        out=str(tmp_path / "out"), jobs=2, only=["planar_fixed_point"])
    entry = results.json["cases"]["planar_fixed_point"]
    comparison = results.comparison
    assert len(comparison) == len(entry["comparison"]) > 0
    assert list(comparison["verdict"]) == \
        [row["verdict"] for row in entry["comparison"]]
    events = results.limit_events
    expected = sum(len(r["limit_events"]) for r in entry["runs"].values())
    assert len(events) == expected
    segments = results.segments
    runs = entry["runs"]
    assert len(segments) == sum(
        len(r["metrics"]["k_f_estimate"]["segments"]) for r in runs.values())
    assert len(segments) >= 2
    first = runs["rnn"]["metrics"]["k_f_estimate"]["segments"][0]
    row = segments[segments["run"] == "rnn"].iloc[0]
    assert row["recovered"] == first["recovered"]
    assert row["offline_fit.status"] == first["offline_fit"]["status"]


def test_runs_simulated_from_their_configs_on_threads_are_the_same():
    # A resolved run config is a one-run study: simulated from it, twice at
    # once on Python threads (the simulation releases the GIL), it is the
    # run simulated from its study.
    import threading
    study = mfstudy.load_study(PAPER)
    config = next(r["config"] for r in study.runs()
                  if r["case"] + "/" + r["run"] == ONE_RUN)
    reference = study.simulate(ONE_RUN)
    runs = [None, None]

    def work(i):
        runs[i] = mfstudy.simulate(config)

    threads = [threading.Thread(target=work, args=(i,)) for i in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for run in runs:
        assert run.status == reference.status
        assert without_wall_times(run.metrics) == \
            without_wall_times(reference.metrics)
        assert run.log.equals(reference.log)
    with pytest.raises(ValueError):
        mfstudy.simulate(PAPER)


def test_a_sigint_stops_the_study_with_nothing_published(tmp_path):
    # Ctrl-C as a terminal sends it: SIGINT to the Python process while the
    # study runs; KeyboardInterrupt is raised after the run in flight.
    script = tmp_path / "interrupted.py"
    out = tmp_path / "out"
    script.write_text(
        "import os, signal, sys, mfstudy\n"
        "def told(run, status, done, total):\n"
        "    if done == 1:\n"
        "        os.kill(os.getpid(), signal.SIGINT)\n"
        "try:\n"
        "    mfstudy.load_study(%r).run(out=%r, only=['planar_fixed_point'],\n"
        "                               progress=told)\n"
        "except KeyboardInterrupt:\n"
        "    sys.exit(130)\n" % (PAPER, str(out)))
    done = subprocess.run([sys.executable, str(script)], env=os.environ)
    assert done.returncode == 130
    assert not (out / "results.json").exists()
