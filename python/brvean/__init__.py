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
import warnings as _warnings

from . import _brvean
from ._brvean import Config, InputError, RunError, influence, load_config, modes, spectrum, version  # noqa: F401

__version__ = version()
__all__ = ["BrveanWarning", "Config", "InputError", "RunError", "calibrate", "identify", "influence",
           "load_config", "modes", "simulate", "spectrum", "to_frame", "version", "__version__"]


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
