"""brvean: bridge-vehicle interaction from Python.

    import brvean
    cfg = brvean.load_config("configs/ma_tau_wai.yaml", overrides={"analysis.method": "modal"})
    run = brvean.simulate(cfg)            # dict of the CLI's files: column name -> numpy array
    run["response"]["moment:mid"]         # the midspan moment history (N m)
    brvean.modes(cfg, count=5)["frequencies_hz"]

Configs are the CLI's YAML (a file path, or the same structure as a dict);
bad input raises brvean.InputError with the CLI's one-line message. Runs
release the GIL, so Python threads simulate in parallel.
"""
from ._brvean import (Config, InputError, RunError, calibrate, identify, influence,  # noqa: F401
                      load_config, modes, simulate, version)

__version__ = version()
