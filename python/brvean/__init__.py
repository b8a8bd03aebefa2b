"""brvean: bridge-vehicle interaction from Python.

    import brvean
    cfg = brvean.load_config("configs/ma_tau_wai.yaml", overrides={"analysis.method": "modal"})
    run = brvean.simulate(cfg)            # dict of the CLI's files: column name -> numpy array
    run["response"]["moment:mid"]         # the midspan moment history (N m)
    run["summary"]["outputs"]["moment:mid"]["dynamic_amplification"]
    brvean.modes(cfg, count=5)["frequencies_hz"]

Configs are the CLI's YAML (a file path, or the same structure as a dict);
bad input raises brvean.InputError with the CLI's one-line message, a run
that cannot finish brvean.RunError. Every result of simulate, identify and
calibrate has "warnings" (a list of str); each is also issued as a
brvean.BrveanWarning through Python's warnings module. Runs release the GIL,
so Python threads simulate in parallel; Ctrl-C stops a run.
"""
import csv as _csv
import os as _os
import warnings as _warnings

import numpy as _np

from . import _brvean
from ._brvean import Config, InputError, RunError, influence, load_config, modes, spectrum, version  # noqa: F401

__version__ = version()
__all__ = ["BrveanWarning", "Config", "InputError", "RunError", "calibrate", "identify", "influence",
           "load_config", "modes", "plan", "simulate", "spectrum", "sweep", "batch", "wim", "to_frame", "version",
           "__version__"]


class BrveanWarning(UserWarning):
    """A warning of a brvean run (the CLI's "brvean: warning: ..." lines)."""


def _issue(result):
    for message in result.get("warnings", []):
        _warnings.warn(message, BrveanWarning, stacklevel=3)
    return result


def simulate(config):
    return _issue(_brvean.simulate(config))


def identify(config):
    return _issue(_brvean.identify(config))


def calibrate(config, progress=None):
    return _issue(_brvean.calibrate(config, progress))


simulate.__doc__ = _brvean.simulate.__doc__
identify.__doc__ = _brvean.identify.__doc__
calibrate.__doc__ = _brvean.calibrate.__doc__


def to_frame(table):
    """A result's table (a dict of equal-length 1-d arrays: simulate's
    "response", identify's "forces", spectrum's "spectrum", influence's
    result) as a pandas DataFrame, its columns in the table's order. Needs
    pandas (not a dependency of brvean: ImportError saying so without it)."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError("brvean.to_frame needs pandas (Debian: python3-pandas; pip install pandas)") from e
    if not isinstance(table, dict) or not table:
        raise InputError("to_frame: expected a non-empty dict of 1-d arrays (a result's table), got %s"
                         % type(table).__name__)
    lengths = {name: len(values) for name, values in table.items()}
    if len(set(lengths.values())) != 1:
        raise InputError("to_frame: the columns' lengths differ: %s" % lengths)
    return pandas.DataFrame({name: table[name] for name in table})


# ---- the file-writing commands: sweep, batch, wim (run in-process, quiet;
# their files in `output`, as the CLI's; the result reads them back)

def _config_path(config, command):
    if isinstance(config, Config):
        raise InputError("%s reads its config from a file: pass the YAML file's path (and overrides=...), "
                         "not a loaded Config" % command)
    try:
        return _os.fspath(config)
    except TypeError:
        raise InputError("%s: config: expected a YAML file's path, got %s" % (command, type(config).__name__))


def _override_text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_override_text(v) for v in value) + "]"
    return str(value)


def _overrides(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return ["%s=%s" % (k, _override_text(v)) for k, v in overrides.items()]
    if isinstance(overrides, str):
        raise InputError("overrides: expected a dict or a list of 'path=value', not one string")
    return [str(o) for o in overrides]


def _read_csv(path):
    """A CSV the commands wrote: column -> numpy array where every cell is a
    number (an empty cell NaN), else a list of str."""
    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    table = {}
    for c, name in enumerate(header):
        cells = [r[c] if c < len(r) else "" for r in body]
        try:
            table[name] = _np.array([float(x) if x != "" else _np.nan for x in cells])
        except ValueError:
            table[name] = cells
    return table


def _files(output, csv_name, yaml_names):
    result = {"output": output}
    path = _os.path.join(output, csv_name)
    if _os.path.exists(path):
        result["table"] = _read_csv(path)
    for key, name in yaml_names.items():
        path = _os.path.join(output, name)
        if _os.path.exists(path):
            result[key] = _brvean._read_yaml(path)
    return result


def sweep(config, vary, output, jobs=0, overrides=None, progress=None):
    """The CLI's sweep: `config` a YAML file's path, `vary` a list of
    "PATH=LO:HI:N" (or "PATH=a,b,c"), the files in `output` (resumed there
    as the CLI resumes). `progress(done, total)` after each run. Returns
    status (the exit status), output, table (sweep.csv), summary (sweep.yaml)."""
    if isinstance(vary, str):
        vary = [vary]
    status = _brvean._sweep(_config_path(config, "sweep"), list(vary), _os.fspath(output), jobs,
                            _overrides(overrides), progress)
    result = _files(_os.fspath(output), "sweep.csv", {"summary": "sweep.yaml"})
    result["status"] = status
    return result


def batch(config, manifest, output, command="identify", jobs=0, overrides=None, progress=None):
    """The CLI's batch: `config` and `manifest` files' paths, `command`
    identify or calibrate, the files in `output` (a folder per row, resumed
    as the CLI resumes). `progress(done, total)` after each row. Returns
    status (0 when every row is ok), output, table (batch.csv: numeric
    columns as arrays, id/record/status/message as lists), summary
    (batch.yaml)."""
    status = _brvean._batch(_config_path(config, "batch"), _os.fspath(manifest), _os.fspath(output), command, jobs,
                            _overrides(overrides), progress)
    result = _files(_os.fspath(output), "batch.csv", {"summary": "batch.yaml"})
    result["status"] = status
    return result


def plan(config, output, overrides=None):
    """The CLI's plan (the expected accuracy of the config's plan.channels,
    and the search): the files in `output`. Returns status, output, summary
    (plan.yaml), table (plan_noise.csv) and, with a search, gauges
    (plan_gauges.csv)."""
    status = _brvean._plan(_config_path(config, "plan"), _os.fspath(output), _overrides(overrides))
    result = _files(_os.fspath(output), "plan_noise.csv", {"summary": "plan.yaml"})
    gauges = _os.path.join(_os.fspath(output), "plan_gauges.csv")
    if _os.path.exists(gauges):
        result["gauges"] = _read_csv(gauges)
    result["status"] = status
    return result


def wim(config, output, overrides=None, progress=None):
    """The CLI's wim on the config's record: the files in `output`.
    `progress(bytes_read, size)` after each chunk of the record. Returns
    status, output, table (vehicles.csv), summary (wim.yaml) and, with a
    reference list, accuracy (accuracy.yaml)."""
    status = _brvean._wim(_config_path(config, "wim"), _os.fspath(output), _overrides(overrides), progress)
    result = _files(_os.fspath(output), "vehicles.csv", {"summary": "wim.yaml", "accuracy": "accuracy.yaml"})
    result["status"] = status
    return result
