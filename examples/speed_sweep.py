#!/usr/bin/python3
"""A speed sweep from Python, as a researcher would write it: the Ma Tau Wai
deck (configs/ma_tau_wai.yaml, modal) crossed by the 3S2 tractor-semitrailer
of the vehicle library at 5-30 m/s, the dynamic amplification of the midspan
moment per speed, plotted with matplotlib (headless).

    PYTHONPATH=build/python examples/speed_sweep.py [OUT.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import brvean  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
config = os.path.join(here, "..", "configs", "ma_tau_wai.yaml")
truck = os.path.join(here, "..", "configs", "vehicles", "tractor_3s2.yaml")
out = sys.argv[1] if len(sys.argv) > 1 else "speed_sweep.png"

speeds = np.arange(5.0, 31.0, 2.5)
daf = []
for v in speeds:
    cfg = brvean.load_config(config, overrides={
        "analysis.method": "modal",
        "vehicles": [{"include": truck, "speed": float(v), "centreline_y": 2.648}],
    })
    run = brvean.simulate(cfg)
    dynamic = run["response"]["moment:mid"].max()
    static = run["static_response"]["moment:mid"].max()
    daf.append(dynamic / static)
    print(f"{v:5.1f} m/s  midspan moment {dynamic / 1e3:8.1f} kN m  DAF {daf[-1]:.3f}")

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(speeds, daf, "o-")
ax.set_xlabel("speed (m/s)")
ax.set_ylabel("DAF, midspan moment")
ax.set_title("Ma Tau Wai, 3S2 tractor-semitrailer, class B road")
ax.grid(True, alpha=0.3)
fig.tight_layout()
fig.savefig(out, dpi=120)
print("wrote", out)
