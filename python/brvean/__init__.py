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
           "load_config", "modes", "simulate", "spectrum", "version", "__version__"]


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
