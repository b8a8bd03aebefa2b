"""The Python module against the CLI (run by ctest, label `python`).

- Results equal the CLI's files for shipped configs, bit for bit (the CSV
  numbers round-trip, so numpy reads back exactly the doubles the CLI had).
- Bad input raises brvean.InputError with the CLI's one-line message.
- Two threads simulate at once with the same results as one after another
  (the GIL is released during runs); the wall times are printed.
"""
import os
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np
import pytest

import brvean

SOURCE = os.environ["BRVEAN_SOURCE_DIR"]
EXE = os.environ["BRVEAN_EXE"]
MTW = os.path.join(SOURCE, "configs", "ma_tau_wai.yaml")


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header)}


def cli(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


@pytest.mark.parametrize("name,overrides", [
    ("ma_tau_wai.yaml", ["analysis.method=modal"]),
    ("traffic_continuous_deck.yaml", []),
    ("table1_20m_beam.yaml", []),
    ("table1_20m_beam.yaml", ["outputs.envelopes=true"]),
])
def test_simulate_equals_the_cli_files(name, overrides):
    path = os.path.join(SOURCE, "configs", name)
    with tempfile.TemporaryDirectory() as out:
        args = ["simulate", path, "-q", "-o", out]
        for o in overrides:
            args += ["--set", o]
        assert cli(*args).returncode == 0
        run = brvean.simulate(brvean.load_config(path, overrides=overrides))
        tables = [("response", "response.csv"), ("wheel_forces", "wheel_forces.csv"),
                  ("vehicle_response", "vehicle_response.csv")]
        assert ("envelopes" in run) == os.path.exists(os.path.join(out, "envelopes.csv"))
        if "envelopes" in run:
            tables.append(("envelopes", "envelopes.csv"))
        for table, file in tables:
            expected = read_csv(os.path.join(out, file))
            assert list(run[table].keys()) == list(expected.keys())
            for column, values in expected.items():
                assert np.array_equal(run[table][column], values), (table, column)
        # The summary's peaks and amplifications are summary.yaml's (written
        # with 10 significant digits: equal to 1e-9).
        import yaml
        summary = yaml.safe_load(open(os.path.join(out, "summary.yaml")))
        assert run["summary"]["outputs"].keys() == summary["outputs"].keys()
        for column, expected in summary["outputs"].items():
            mine = run["summary"]["outputs"][column]
            assert mine.keys() == expected.keys(), column
            for key, value in expected.items():
                assert abs(mine[key] - value) <= 1e-9 * max(1e-30, abs(value)), (column, key)
        assert run["warnings"] == summary.get("warnings", [])


def test_spectrum_equals_the_cli():
    # The CLI's spectrum of a simulated response.csv, and brvean.spectrum of
    # the same run's response dict (the same values, bit for bit: the CSV's
    # 17 digits) and of the CSV file: the same spectra, bit for bit, and the
    # same peaks (spectrum.yaml's 8 digits).
    import yaml
    path = os.path.join(SOURCE, "configs", "table1_20m_beam.yaml")
    with tempfile.TemporaryDirectory() as out:
        assert cli("simulate", path, "-q", "-o", out).returncode == 0
        csv = os.path.join(out, "response.csv")
        assert cli("spectrum", csv, "-q", "-o", os.path.join(out, "s"), "--detrend", "mean", "--pad", "2").returncode == 0
        expected = read_csv(os.path.join(out, "s", "spectrum.csv"))
        peaks = yaml.safe_load(open(os.path.join(out, "s", "spectrum.yaml")))["peaks"]
        run = brvean.simulate(brvean.load_config(path))
        for table in (run["response"], csv):
            mine = brvean.spectrum(table, detrend="mean", pad=2)
            assert list(mine["spectrum"].keys()) == list(expected.keys())
            for column, values in expected.items():
                assert np.array_equal(mine["spectrum"][column], values), column
            for column, listed in peaks.items():
                assert len(mine["peaks"][column]) == len(listed)
                for a, b in zip(mine["peaks"][column], listed):
                    assert abs(a["frequency_hz"] / b["frequency_hz"] - 1) < 1e-7
    with pytest.raises(brvean.InputError, match="window"):
        brvean.spectrum(run["response"], window="hamming")
    with pytest.raises(brvean.InputError, match="no column 'nope'"):
        brvean.spectrum(run["response"], columns=["nope"])
    with pytest.raises(brvean.InputError, match="samples"):
        brvean.spectrum({"time": np.arange(10.0), "x": np.zeros(9)})
    with pytest.raises(brvean.InputError, match="not uniform"):
        brvean.spectrum({"time": np.array([0, 1, 2, 3, 4, 5, 6, 8.0]), "x": np.zeros(8)})


def test_calibrate_reports_progress_and_stops_when_it_raises():
    # One call per Ceres iteration, the initial point (iteration 0) included:
    # iterations + 1 calls, numbered 0.., the cost never rising on a
    # successful step; the last cost is the result's. An exception from the
    # callback stops the fit (the next forward run sees the stop) and reaches
    # the caller as itself; the next calibration runs normally.
    config = brvean.load_config(os.path.join(SOURCE, "configs", "ma_tau_wai_calibrate.yaml"))
    seen = []
    r = brvean.calibrate(config, progress=seen.append)
    assert [d["iteration"] for d in seen] == list(range(r["iterations"] + 1))
    assert abs(seen[0]["cost"] / r["cost_initial"] - 1) < 1e-12
    assert abs(seen[-1]["cost"] / r["cost_final"] - 1) < 1e-12

    class Enough(Exception):
        pass

    def stop(d):
        if d["iteration"] >= 1:
            raise Enough("stop at %d" % d["iteration"])
    with pytest.raises(Enough, match="stop at 1"):
        brvean.calibrate(config, progress=stop)
    assert brvean.calibrate(config)["iterations"] == r["iterations"]
    with pytest.raises(brvean.InputError, match="progress: expected a callable"):
        brvean.calibrate(config, progress=3)


def test_to_frame_with_or_without_pandas():
    # With pandas: the same columns in the same order, the same values.
    # Without it: an ImportError that says what to install (pandas is not a
    # dependency); with it, a dict of unequal columns is an InputError.
    table = {"time": np.arange(4.0), "moment:mid": np.array([0.0, 2.0, 1.0, 0.5])}
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="needs pandas"):
            brvean.to_frame(table)
        return
    frame = brvean.to_frame(table)
    assert list(frame.columns) == list(table.keys())
    assert np.array_equal(frame["moment:mid"].to_numpy(), table["moment:mid"])
    with pytest.raises(brvean.InputError, match="lengths differ"):
        brvean.to_frame({"time": np.arange(3.0), "x": np.arange(2.0)})


def test_sweep_batch_wim_equal_the_cli():
    # The file-writing commands from Python write the CLI's files, bit for
    # bit (timings aside), and return them read back; progress(done, total)
    # is called once per run or row, done counting up to total.
    import yaml
    with tempfile.TemporaryDirectory() as out:
        config = os.path.join(SOURCE, "configs", "table1_20m_beam.yaml")
        vary = ["vehicles[0].speed=5:25:5"]
        assert cli("sweep", config, "--vary", vary[0], "-q", "-o", os.path.join(out, "cli_sweep")).returncode == 0
        calls = []
        r = brvean.sweep(config, vary, os.path.join(out, "py_sweep"), progress=lambda d, t: calls.append((d, t)))
        assert r["status"] == 0
        assert sorted(calls) == [(d, 5) for d in range(1, 6)]
        assert open(os.path.join(out, "cli_sweep", "sweep.csv")).read() == open(os.path.join(out, "py_sweep",
                                                                                           "sweep.csv")).read()
        expected = read_csv(os.path.join(out, "cli_sweep", "sweep.csv"))
        for column, values in expected.items():
            assert np.array_equal(r["table"][column], values), column
        cli_summary = yaml.safe_load(open(os.path.join(out, "cli_sweep", "sweep.yaml")))
        assert r["summary"]["runs"] == cli_summary["runs"] == 5

        manifest = os.path.join(out, "m.csv")
        record = os.path.join(SOURCE, "datasets", "ma_tau_wai", "test3_synthetic.csv")
        with open(manifest, "w") as f:
            f.write("id,record,speed\na,%s,8.0\nb,%s,8.1\n" % (record, record))
        identify = os.path.join(SOURCE, "configs", "ma_tau_wai_identify.yaml")
        assert cli("batch", manifest, identify, "--set", "identification.method=moses", "-q",
                   "-o", os.path.join(out, "cli_batch")).returncode == 0
        rows = []
        b = brvean.batch(identify, manifest, os.path.join(out, "py_batch"), overrides={"identification.method": "moses"},
                         progress=lambda d, t: rows.append((d, t)))
        assert b["status"] == 0 and sorted(rows) == [(1, 2), (2, 2)]
        assert open(os.path.join(out, "cli_batch", "batch.csv")).read() == open(os.path.join(out, "py_batch",
                                                                                           "batch.csv")).read()
        assert b["table"]["id"] == ["a", "b"] and b["table"]["status"] == ["ok", "ok"]
        assert b["table"]["speed"].tolist() == [8.0, 8.1]
        assert b["summary"]["ok"] == 2

        wim_config = os.path.join(SOURCE, "configs", "wim_20m_beam.yaml")
        assert cli("wim", wim_config, "-q", "-o", os.path.join(out, "cli_wim")).returncode == 0
        read = []
        w = brvean.wim(wim_config, os.path.join(out, "py_wim"), progress=lambda d, t: read.append((d, t)))
        assert w["status"] == 0
        # bytes read, rising to the record's size (the shipped 2-minute record)
        size = os.path.getsize(os.path.join(SOURCE, "datasets", "wim", "beam20_2min", "record.csv"))
        assert len(read) > 1 and all(t == size for _, t in read)
        assert [d for d, _ in read] == sorted(d for d, _ in read) and read[-1][0] == size
        assert open(os.path.join(out, "cli_wim", "vehicles.csv")).read() == open(os.path.join(out, "py_wim",
                                                                                            "vehicles.csv")).read()
        assert w["accuracy"] == yaml.safe_load(open(os.path.join(out, "cli_wim", "accuracy.yaml")))
        assert len(w["table"]["gross_weight"]) > 0


def test_plan_equals_the_cli_and_refuses_bad_input():
    # brvean.plan writes the CLI's files (timings aside) and returns them read
    # back; a bad section is an InputError with the CLI's one line.
    import yaml
    config = os.path.join(tempfile.mkdtemp(), "plan.yaml")
    with open(config, "w") as f:
        f.write("bridge: {type: beam, span: 20.0, flexural_rigidity: 14.45e9, mass_per_length: 8613.5, "
                "mesh: {longitudinal: 20}}\n"
                "outputs: {sections: [{name: q1, x: 5.0}, {name: mid, x: 10.0}, {name: q3, x: 15.0}]}\n"
                "vehicles: [{include: %s, speed: 15}]\n"
                "road: {approach: 20.0, roughness: {model: iso8608, class: B, seed: 7}}\n"
                "analysis: {time_step: 0.001, method: modal, modes: 20}\n"
                "plan: {channels: [q1, mid], roads: 4, simulated_tests: 1, search: {candidates: [q1, mid, q3], "
                "budget: 2}}\n" % os.path.join(SOURCE, "configs", "vehicles", "control_truck.yaml"))
    with tempfile.TemporaryDirectory() as out:
        assert cli("plan", config, "-q", "-o", os.path.join(out, "cli")).returncode == 0
        r = brvean.plan(config, os.path.join(out, "py"))
        assert r["status"] == 0
        for name in ("plan_noise.csv", "plan_gauges.csv"):
            assert open(os.path.join(out, "cli", name)).read() == open(os.path.join(out, "py", name)).read()
        cli_yaml = yaml.safe_load(open(os.path.join(out, "cli", "plan.yaml")))
        for key in ("proposed", "search", "noise_curve"):
            assert r["summary"][key] == cli_yaml[key], key
        assert len(r["gauges"]["channels"]) == 2
        assert r["summary"]["search"]["chosen"]["channels"][0].startswith("moment:")
        with pytest.raises(brvean.InputError, match="plan.roads"):
            brvean.plan(config, os.path.join(out, "bad"), overrides={"plan.roads": 1})
        assert not os.path.exists(os.path.join(out, "bad", "plan.yaml"))


def test_sweep_progress_that_raises_stops_it_and_writes_nothing():
    # An exception from progress stops the sweep (the runs see the stop) and
    # reaches the caller as itself; no sweep.csv is committed, and the same
    # call afterwards resumes and completes.
    class Enough(Exception):
        pass

    def stop(done, total):
        if done >= 2:
            raise Enough("stop at %d of %d" % (done, total))
    config = os.path.join(SOURCE, "configs", "table1_20m_beam.yaml")
    with tempfile.TemporaryDirectory() as out:
        with pytest.raises(Enough, match="of 8"):
            brvean.sweep(config, ["vehicles[0].speed=5:26:8"], out, jobs=1, progress=stop)
        assert not os.path.exists(os.path.join(out, "sweep.csv"))
        r = brvean.sweep(config, ["vehicles[0].speed=5:26:8"], out, jobs=1)
        assert r["status"] == 0 and len(r["table"]["vehicles[0].speed"]) == 8
    # Raised at the last run, after the runs' last poll: the sweep completes,
    # the exception still reaches the caller, and the stop it asked for does
    # not leak into the next call.
    def last(done, total):
        if done == total:
            raise Enough("at the end")
    with tempfile.TemporaryDirectory() as out:
        with pytest.raises(Enough, match="at the end"):
            brvean.sweep(config, ["vehicles[0].speed=5:25:3"], out, jobs=1, progress=last)
    assert len(brvean.simulate(brvean.load_config(config))["response"]["time"]) > 100
    with pytest.raises(brvean.InputError, match="reads its config from a file"):
        brvean.sweep(brvean.load_config(config), ["vehicles[0].speed=5:25:5"], "unused")
    with pytest.raises(brvean.InputError, match="command"):
        brvean.batch(config, "m.csv", "unused", command="simulate")


def test_warnings_are_issued_and_listed():
    # A time step too coarse for the modes kept: simulate warns (the CLI's
    # warning), the result lists it, and Python's warnings module sees one
    # brvean.BrveanWarning per item, from the caller's line.
    import warnings
    config = brvean.load_config({"bridge": {"type": "beam", "span": 20.0, "flexural_rigidity": 1.0e10,
                                            "mass_per_length": 5000, "mesh": {"longitudinal": 20}},
                                 "vehicles": [{"model": "moving_force", "speed": 20.0, "axle_load": [1e5],
                                               "axle_offsets": [0.0]}],
                                 "outputs": {"sections": [{"name": "mid", "x": 10.0}]},
                                 "analysis": {"time_step": 0.005, "method": "modal", "modes": 20}})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = brvean.simulate(config)
    assert run["warnings"] and all("time_step" in w for w in run["warnings"])
    issued = [w for w in caught if issubclass(w.category, brvean.BrveanWarning)]
    assert [str(w.message) for w in issued] == run["warnings"]
    assert all(w.filename == __file__ for w in issued)


def test_type_stub_names_every_public_function():
    # The shipped stub parses, and every name in __all__ (but __version__,
    # a variable) is a function or class there with the same parameters.
    import ast
    import inspect
    stub = ast.parse(open(os.path.join(SOURCE, "python", "brvean", "__init__.pyi")).read())
    declared = {n.name: n for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    for name in brvean.__all__:
        if name == "__version__":
            continue
        assert name in declared, name
        obj = getattr(brvean, name)
        if isinstance(declared[name], ast.FunctionDef) and inspect.isfunction(obj):
            stub_args = [a.arg for a in declared[name].args.args]
            assert stub_args == list(inspect.signature(obj).parameters), name


def test_version_is_the_projects():
    version = cli("--version").stdout.split()[1]
    assert brvean.__version__ == brvean.version() == version


def test_config_from_a_dict_and_overrides_as_a_dict():
    beam = {
        "bridge": {"type": "beam", "span": 20.0, "flexural_rigidity": 14.45e9, "mass_per_length": 8613.5,
                   "mesh": {"longitudinal": 20}},
        "vehicles": [{"model": "moving_force", "speed": 10.0, "axle_offsets": [0.0, 4.0],
                      "axle_load": [5.0e4, 9.0e4]}],
        "road": {"approach": 0.0},
        "analysis": {"time_step": 0.002, "method": "modal", "modes": 10, "free_vibration": 0.2},
        "outputs": {"sections": [{"name": "mid", "x": 10.0}]},
    }
    a = brvean.simulate(brvean.load_config(beam))
    b = brvean.simulate(brvean.load_config(beam, overrides={"vehicles[0].speed": 20.0}))
    # Twice the speed: half the crossing time.
    assert a["response"]["time"][-1] > 1.8 * b["response"]["time"][-1]
    # At crawl-like speeds the peak moment is the static one's order: P L / 4 for the heavier axle
    # alone is 4.5e5 N m; both axles on the span give more.
    assert 4.5e5 < a["response"]["moment:mid"].max() < 8e5
    m = brvean.modes(brvean.load_config(beam), count=3)
    # Simply supported beam: f_n = n^2 pi / (2 L^2) sqrt(EI / m) = 5.09 Hz for n = 1 (to the mesh's error).
    f1 = np.pi / (2 * 20.0 ** 2) * np.sqrt(14.45e9 / 8613.5)
    assert abs(m["frequencies_hz"][0] / f1 - 1) < 1e-3
    il = brvean.influence(brvean.load_config(beam), unit=True, step=0.5)
    # Unit load at midspan: M = L / 4 = 5 N m per N.
    k = int(np.argmin(abs(il["position"] - 10.0)))
    assert abs(il["moment:mid"][k] - 5.0) < 1e-9


def bad_file_message(text):
    """The CLI's error line for a config file, without its 'brvean: error: ' prefix, and the file."""
    f = tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False)
    f.write(text)
    f.close()
    r = cli("modes", f.name, "-q", "-o", tempfile.mkdtemp())
    assert r.returncode == 2
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("brvean: error: ")
    return line[len("brvean: error: "):], f.name


def test_bad_input_raises_the_clis_message():
    good = open(MTW).read()
    for bad in [good.replace("span: 28.0", "span: -28.0"), good.replace("span: 28.0", "span: twenty"),
                good.replace("span: 28.0", "spna: 28.0"), good.replace("span: 28.0", "span: .nan")]:
        assert bad != good
        message, path = bad_file_message(bad)
        with pytest.raises(brvean.InputError) as e:
            brvean.load_config(path)
        assert str(e.value) == message
        assert "\n" not in str(e.value)
        os.unlink(path)


def test_bad_dicts_and_overrides():
    cfg = {"bridge": {"type": "beam", "span": 20.0, "flexural_rigidity": 1e10, "mass_per_length": 5000}}
    with pytest.raises(brvean.InputError, match="unknown key"):
        brvean.load_config({**cfg, "colour": "red"})
    with pytest.raises(brvean.InputError, match="finite"):
        brvean.load_config({"bridge": {**cfg["bridge"], "span": float("nan")}})
    with pytest.raises(brvean.InputError, match="expected a number"):
        brvean.load_config({"bridge": {**cfg["bridge"], "span": "long"}})
    with pytest.raises(brvean.InputError, match="not a config value"):
        brvean.load_config({"bridge": {**cfg["bridge"], "span": object()}})
    with pytest.raises(brvean.InputError):
        brvean.load_config(cfg, overrides={"bridge.spna": 3})
    with pytest.raises(brvean.InputError, match="expected a file path, a dict or a Config"):
        brvean.load_config(42)
    with pytest.raises(brvean.InputError, match="not found"):
        brvean.load_config("/nowhere/config.yaml")
    # A config without vehicles: simulate refuses it with the CLI's message.
    with pytest.raises(brvean.InputError, match="at least one vehicle"):
        brvean.simulate(brvean.load_config(cfg))
    assert issubclass(brvean.InputError, ValueError)


def test_values_python_makes_easily():
    beam = {"type": "beam", "span": 20.0, "flexural_rigidity": 1e10, "mass_per_length": 5000}
    # A list that contains itself: one line naming where, not a stack overflow.
    loop = [1.0]
    loop.append(loop)
    with pytest.raises(brvean.InputError, match=r"nested more than 64 deep"):
        brvean.load_config({"bridge": {**beam, "span": loop}})
    deep = {}
    d = deep
    for _ in range(100):
        d["a"] = {}
        d = d["a"]
    with pytest.raises(brvean.InputError, match=r"^a\.a\.a.*nested more than 64 deep"):
        brvean.load_config(deep)
    # A 0-d numpy array (what arithmetic on numpy scalars often returns) is
    # the number it holds: the same config as the float.
    as_array = brvean.load_config({"bridge": {**beam, "span": np.array(20.0)}})
    as_float = brvean.load_config({"bridge": beam})
    assert as_array.yaml() == as_float.yaml()


INTERRUPT_SCRIPT = """
import signal, sys, threading, time, os
import brvean
cfg = brvean.load_config(sys.argv[1], overrides=sys.argv[3:])
t0 = time.perf_counter()
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    if sys.argv[2] == "sweep":  # a file-writing command: the config's path, an output directory
        import tempfile
        with tempfile.TemporaryDirectory() as out:
            brvean.sweep(sys.argv[1], ["vehicles[0].speed=5:30:60"], out, overrides=sys.argv[3:])
    else:
        getattr(brvean, sys.argv[2])(cfg)
    print("finished", time.perf_counter() - t0)
except KeyboardInterrupt:
    print("interrupted", time.perf_counter() - t0)
"""


@pytest.mark.parametrize("call,config,overrides,bound", [
    # A full-FE run at a 0.2 ms step (8 s here): the library polls every 64
    # steps, the hook looks at most every 0.2 s, so KeyboardInterrupt comes
    # within about 0.2 s (0.12 s measured); 0.5 s leaves the noisy machine
    # slack.
    ("simulate", "ma_tau_wai.yaml", ["analysis.method=full", "analysis.time_step=0.0002"], 0.5),
    # Identification (2.8 s here): its dense solves are polled at each
    # evidence evaluation and each line-learning step, and the thread that
    # waits for the parallel candidates polls every 50 ms (0.15-0.45 s
    # measured at 0.5, 1, 1.5 and 2 s).
    ("identify", "ma_tau_wai_identify.yaml", [], 0.8),
    # A 60-run full-FE sweep (tens of seconds) on the worker threads: each
    # run polls as simulate does, and the stop reaches every thread.
    ("sweep", "ma_tau_wai.yaml", ["analysis.method=full"], 0.8),
])
def test_ctrl_c_stops_a_run(call, config, overrides, bound):
    # SIGINT 1 s into the run must raise KeyboardInterrupt within `bound` s.
    r = subprocess.run([sys.executable, "-c", INTERRUPT_SCRIPT, os.path.join(SOURCE, "configs", config), call,
                        *overrides], capture_output=True, text=True, timeout=300)
    print(call, r.stdout, r.stderr)
    word, seconds = r.stdout.split()
    assert word == "interrupted"
    assert 1.0 <= float(seconds) < 1.0 + bound


def test_two_threads_give_the_sequential_results():
    cfg = brvean.load_config(MTW, overrides=["analysis.method=full", "analysis.time_step=0.002"])
    brvean.simulate(cfg)  # one-time costs (lazy symbol binding, first allocations) out of the timing
    t0 = time.perf_counter()
    sequential = [brvean.simulate(cfg)["response"]["moment:mid"] for _ in range(2)]
    t1 = time.perf_counter()
    results = [None, None]

    def run(k):
        results[k] = brvean.simulate(cfg)["response"]["moment:mid"]

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    t2 = time.perf_counter()
    print(f"two simulations: sequential {t1 - t0:.2f} s, two threads {t2 - t1:.2f} s "
          f"(ratio {(t2 - t1) / (t1 - t0):.2f})")
    for r in results:
        assert np.array_equal(r, sequential[0])


def test_example_speed_sweep_runs_headless():
    with tempfile.TemporaryDirectory() as out:
        png = os.path.join(out, "sweep.png")
        r = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "speed_sweep.py"), png],
                           capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
        assert r.returncode == 0, r.stderr
        assert os.path.getsize(png) > 10000
        # One line per speed, each DAF a plausible amplification (0.9 .. 1.6).
        dafs = [float(line.split("DAF")[1]) for line in r.stdout.splitlines() if "DAF" in line]
        assert len(dafs) == 11
        assert all(0.9 < d < 1.6 for d in dafs)


def run_example(name):
    with tempfile.TemporaryDirectory() as out:
        png = os.path.join(out, "figure.png")
        r = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", name), png],
                           capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
        assert r.returncode == 0, r.stderr
        assert os.path.getsize(png) > 10000
        print(r.stdout)
        return r.stdout


def test_example_identify_vs_truth():
    # A finer, full-FE record of a leaf-spring truck on an ISO B road with 2%
    # noise, identified on a 4x coarser modal model: the static weights
    # within 1.5% (the 2%, discretisation error included); the
    # dynamic part, with the vehicle prior, within 0.25 of its RMS with
    # correlation >= 0.97 (measured 0.161 / 0.139, 0.987 / 0.990; its
    # benchmark mean 0.158, docs/identification.md), with the smooth prior
    # within 0.40 and >= 0.93 (measured 0.235 / 0.312, 0.973 / 0.951; its
    # benchmark mean 0.257).
    lines = [line for line in run_example("identify_vs_truth.py").splitlines() if line.startswith("axle:")]
    assert len(lines) == 4
    for line in lines:
        static = float(line.split("(truth")[1].split(",")[1].split("%")[0])
        error = float(line.split("error ")[1].split(" ")[0])
        corr = float(line.split("correlation ")[1])
        bound, floor = (0.25, 0.97) if "(vehicle prior)" in line else (0.40, 0.93)
        assert abs(static) < 1.5 and error < bound and corr > floor, line


def test_example_calibrate_and_predict():
    # Flexural rigidity (truth 1.12 x design) and tyre stiffness (0.85 x
    # nominal) recovered from a finer model's noisy record within 0.5%; the
    # calibrated model predicts the 25 m/s peak midspan deflection within 1%
    # of the truth where the design model is 16% off (its EI 12% low).
    text = run_example("calibrate_and_predict.py")
    for line in [line for line in text.splitlines() if "(truth" in line and "estimate" in line]:
        assert abs(float(line.split("(truth")[1].split(",")[1].split("%")[0])) < 0.5, line
    calibrated = [line for line in text.splitlines() if "calibrated model:" in line][0]
    design = [line for line in text.splitlines() if "design model:" in line][0]
    assert abs(float(calibrated.split(",")[-1].split("%")[0])) < 1.0, calibrated
    assert abs(float(design.split(",")[-1].split("%")[0])) > 10.0, design


def test_lateral_estimate_equals_the_cli_and_warns():
    # The shipped record's gauges are series circuits over all girders: the
    # position is not in the record, and both the CLI and Python must say so
    # (the same position, std dev and warning).
    import yaml
    path = os.path.join(SOURCE, "configs", "ma_tau_wai_identify.yaml")
    overrides = ["identification.method=moses", "identification.estimate=[lateral]"]
    with tempfile.TemporaryDirectory() as out:
        args = ["identify", path, "-q", "-o", out]
        for o in overrides:
            args += ["--set", o]
        assert cli(*args).returncode == 0
        summary = yaml.safe_load(open(os.path.join(out, "identification.yaml")))["estimated"]
    r = brvean.identify(brvean.load_config(path, overrides=overrides))["estimated"]
    assert abs(r["centreline_y"] - summary["centreline_y"]) < 1e-9
    assert abs(r["centreline_y_std"] / summary["centreline_y_std"] - 1) < 1e-9
    assert r["centreline_y_std"] > 1.0  # a uniform position over the deck: range / sqrt(12) = 2.1 m
    assert "do not determine the lateral position" in r["warning"] and r["warning"] == summary["warning"]


@pytest.mark.parametrize("method", ["moses", "smooth", "known_vehicle"])
def test_identify_equals_the_cli(method):
    import yaml
    path = os.path.join(SOURCE, "configs", "ma_tau_wai_identify.yaml")
    overrides = (["identification.method=moses"] if method == "moses"
                 else ["identification.regularization.prior=" + method])
    with tempfile.TemporaryDirectory() as out:
        args = ["identify", path, "-q", "-o", out]
        for o in overrides:
            args += ["--set", o]
        assert cli(*args).returncode == 0
        r = brvean.identify(brvean.load_config(path, overrides=overrides))
        expected = read_csv(os.path.join(out, "forces.csv"))
        assert list(r["forces"].keys()) == list(expected.keys())
        for column, values in expected.items():
            assert np.array_equal(r["forces"][column], values, equal_nan=True), column
        summary = yaml.safe_load(open(os.path.join(out, "identification.yaml")))
        for axle, weight in summary["static_axle_weights"].items():
            assert abs(r["static_axle_weights"][axle] / weight - 1) < 1e-9  # the YAML's 10 digits
        assert abs(r["gross_weight"] / summary["gross_weight"] - 1) < 1e-9
        assert r["axle_group_weights"].keys() == summary["axle_group_weights"].keys()
        if method != "moses":  # the model-adequacy check, as identification.yaml's
            a, b = r["model_adequacy"], summary["model_adequacy"]
            assert a["adequate"] == b["adequate"] and abs(a["ratio"] / b["ratio"] - 1) < 1e-9
            assert a["channels"].keys() == b["channels"].keys()
        if method == "known_vehicle":  # its simulated roads on the threads: the same forces as the CLI's, bit for bit
            assert r["prior"] == "known_vehicle" and r["roads"] == summary["regularization"]["roads"] == 8
            assert abs(r["dynamic_scale"] / summary["regularization"]["dynamic_scale"] - 1) < 1e-9
            # A PSD road has no ISO class: none reported, no candidates.
            assert r["road_class"] == "" and r["road_class_evidence"] == {}
            assert "road_class" not in summary["regularization"]
            for axle, e in summary["regularization"]["expected_errors"].items():
                assert abs(r["static_weight_std"][axle] / e["static_weight_std"] - 1) < 1e-9
                assert abs(r["dynamic_error_expected"][axle] / e["dynamic_part"] - 1) < 1e-9


def test_identify_discretization_check_equals_the_cli():
    import yaml
    path = os.path.join(SOURCE, "configs", "field", "beam20_identify.yaml")
    overrides = ["identification.discretization_check=true"]
    with tempfile.TemporaryDirectory() as out:
        assert cli("identify", path, "-q", "-o", out, "--set", overrides[0]).returncode == 0
        summary = yaml.safe_load(open(os.path.join(out, "identification.yaml")))["discretization_check"]
    r = brvean.identify(brvean.load_config(path, overrides=overrides))["discretization_check"]
    assert r["refined_mesh"] == summary["refined_mesh"] == [60]  # 40 elements x 1.5
    assert r["converged"] == summary["converged"]
    assert abs(r["gross_weight_error"] / summary["gross_weight_error"] - 1) < 1e-9
    for axle, e in summary["static_axle_weight_errors"].items():
        assert abs(r["static_axle_weight_errors"][axle] - e) <= 1e-9 * max(abs(e), 1.0), axle


def test_calibrate_equals_the_cli():
    import yaml
    path = os.path.join(SOURCE, "configs", "ma_tau_wai_calibrate.yaml")
    overrides = ["calibration.max_iterations=2"]
    with tempfile.TemporaryDirectory() as out:
        # Two iterations do not converge: the CLI says so with status 1 and writes the results.
        assert cli("calibrate", path, "-q", "-o", out, "--set", overrides[0]).returncode in (0, 1)
        r = brvean.calibrate(brvean.load_config(path, overrides=overrides))
        summary = yaml.safe_load(open(os.path.join(out, "calibration.yaml")))
        assert set(r["parameters"].keys()) == {p["path"] for p in summary["parameters"]}
        for p in summary["parameters"]:
            name = p["path"]
            for key in ("initial", "estimate", "std_dev"):  # the YAML's 12 digits
                assert abs(r["parameters"][name][key] - p[key]) <= 1e-9 * abs(p[key]), (name, key)
        assert abs(r["cost_final"] / summary["cost_final"] - 1) < 1e-9
        assert r["model_adequacy"]["adequate"] == summary["model_adequacy"]["adequate"]
        assert abs(r["model_adequacy"]["ratio"] / summary["model_adequacy"]["ratio"] - 1) < 1e-9
        assert r["warnings"] == summary.get("warnings", [])
        # The calibrated config predicts: a simulation runs from it.
        run = brvean.simulate(r["calibrated"])
        assert run["response"]["time"][-1] > 1.0
        # Its YAML is the CLI's calibrated.yaml (the estimates at 17 digits,
        # file paths relative to the input's directory instead of DIR), and
        # re-loaded (load_config of a Config, as for a prediction with
        # overrides) it simulates bit for bit the same.
        mine = yaml.safe_load(r["calibrated"].yaml())
        cli_yaml = yaml.safe_load(open(os.path.join(out, "calibrated.yaml")))
        assert mine["bridge"] == cli_yaml["bridge"] and mine["vehicles"] == cli_yaml["vehicles"]
        assert mine["bridge"]["girders"]["youngs_modulus"] == r["parameters"]["bridge.girders.youngs_modulus"]["estimate"]
        again = brvean.simulate(brvean.load_config(r["calibrated"], overrides={"analysis.method": "modal"}))
        for column, values in run["response"].items():
            assert np.array_equal(again["response"][column], values), column
