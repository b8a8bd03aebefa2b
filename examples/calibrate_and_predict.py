#!/usr/bin/python3
"""Model updating from a record, then a prediction with the updated model, as
a researcher would do after a load test: the seed paper's control truck
crosses the 20 m beam of the seed's Table 1 at 10 m/s. The "measured" bridge
is 12% stiffer than designed and the truck's tyres 15% softer than their
nominal stiffness (the truth, unknown to the fit); the record is made by a
different model than the one fitted (80 full-FE elements at 0.5 ms against
20 elements, modal, 1 ms) with 2% noise on deflections at the quarter
points and midspan and the midspan acceleration. brvean.calibrate fits the
flexural rigidity and the tyre stiffness from the design values; the
calibrated model then predicts a 25 m/s crossing, compared with the truth
and with the design model.

    PYTHONPATH=build/python examples/calibrate_and_predict.py [OUT.png]
"""
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import brvean  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
truck = os.path.join(here, "..", "configs", "vehicles", "control_truck.yaml")
out = sys.argv[1] if len(sys.argv) > 1 else "calibrate_and_predict.png"
design_ei, true_ei = 14.45e9, 1.12 * 14.45e9
design_kt, true_kt = 3.25e6, 0.85 * 3.25e6
channels = ["d_q1", "d_mid", "d_q3", "a_mid"]


def model(elements, speed, ei, kt, fine, **extra):
    """The 20 m beam (seed Table 1) with the control truck on a class B road
    (the road is known here, as in the seed paper's calibration). The modal
    model keeps 9 modes (the 9th at ~410 Hz: the 1 ms step resolves it,
    where 30 modes reach 6 kHz and draw the solver's time-step warning);
    the static correction carries the rest."""
    return dict({
        "bridge": {"type": "beam", "span": 20.0, "flexural_rigidity": ei, "mass_per_length": 8613.5,
                   "mesh": {"longitudinal": elements}, "damping": {"ratio": 0.02, "modes": [1, 2]}},
        "outputs": {"deflections": [{"name": "d_q1", "x": 5.0}, {"name": "d_mid", "x": 10.0},
                                    {"name": "d_q3", "x": 15.0}],
                    "accelerations": [{"name": "a_mid", "x": 10.0}]},
        "vehicles": [{"include": truck, "speed": speed, "tire_stiffness": [kt, kt]}],
        "road": {"approach": 20.0, "roughness": {"model": "iso8608", "class": "B", "seed": 3}},
        "analysis": ({"time_step": 0.0005, "method": "full", "free_vibration": 0.5} if fine else
                     {"time_step": 0.001, "method": "modal", "modes": 9, "free_vibration": 0.5}),
    }, **extra)


def column(run, name):
    kind = "acceleration:" if name.startswith("a_") else "deflection:"
    return run["response"][kind + name]


truth = brvean.simulate(brvean.load_config(model(80, 10.0, true_ei, true_kt, fine=True)))
t = truth["response"]["time"]
rng = np.random.default_rng(11)
noisy = [column(truth, c) + 0.02 * np.sqrt(np.mean(column(truth, c) ** 2)) * rng.standard_normal(len(t))
         for c in channels]

with tempfile.TemporaryDirectory() as tmp:
    record = os.path.join(tmp, "record.csv")
    np.savetxt(record, np.column_stack([t] + noisy), delimiter=",", header="time," + ",".join(channels),
               comments="", fmt="%.17g")
    fit = brvean.calibrate(brvean.load_config(model(20, 10.0, design_ei, design_kt, fine=False, calibration={
        "measured": {"file": record, "units": "si", "channels": channels},
        "parameters": [
            {"path": "bridge.flexural_rigidity", "initial": design_ei, "bounds": [0.5 * design_ei, 2 * design_ei]},
            {"path": "vehicles[0].tire_stiffness", "initial": design_kt, "bounds": [1.0e6, 6.0e6]}]})))

for path, p in fit["parameters"].items():
    true = true_ei if "flexural" in path else true_kt
    print(f"{path}: design {p['initial']:.4g}, estimate {p['estimate']:.4g} ± {p['std_dev']:.2g} "
          f"(truth {true:.4g}, {100 * (p['estimate'] / true - 1):+.2f}%)")
print(f"cost {fit['cost_initial']:.4g} -> {fit['cost_final']:.4g} in {fit['iterations']} iterations")

# Prediction: the calibrated config at 25 m/s against the truth and the design model.
predicted = brvean.simulate(brvean.load_config(fit["calibrated"], overrides={"vehicles[0].speed": 25.0}))
design = brvean.simulate(brvean.load_config(model(20, 25.0, design_ei, design_kt, fine=False)))
truth25 = brvean.simulate(brvean.load_config(model(80, 25.0, true_ei, true_kt, fine=True)))
peak = {name: column(run, "d_mid").max() for name, run in
        [("truth", truth25), ("calibrated", predicted), ("design", design)]}
for name in ("calibrated", "design"):
    print(f"25 m/s peak midspan deflection, {name} model: {1e3 * peak[name]:.3f} mm "
          f"(truth {1e3 * peak['truth']:.3f} mm, {100 * (peak[name] / peak['truth'] - 1):+.2f}%)")

fig, axes = plt.subplots(2, 1, figsize=(7, 5.5))
axes[0].plot(t, 1e3 * noisy[1], lw=0.6, color="0.6", label="record (2% noise)")
calibrated10 = brvean.simulate(fit["calibrated"])
design10 = brvean.simulate(brvean.load_config(model(20, 10.0, design_ei, design_kt, fine=False)))
axes[0].plot(design10["response"]["time"], 1e3 * column(design10, "d_mid"), "--", label="design model")
axes[0].plot(calibrated10["response"]["time"], 1e3 * column(calibrated10, "d_mid"), label="calibrated model")
axes[0].set_title("10 m/s: the record and the fits (midspan deflection)")
axes[1].plot(truth25["response"]["time"], 1e3 * column(truth25, "d_mid"), label="truth")
axes[1].plot(design["response"]["time"], 1e3 * column(design, "d_mid"), "--", label="design model")
axes[1].plot(predicted["response"]["time"], 1e3 * column(predicted, "d_mid"), label="calibrated model")
axes[1].set_title("25 m/s: prediction")
for ax in axes:
    ax.set_ylabel("deflection (mm)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
axes[1].set_xlabel("time (s)")
fig.tight_layout()
fig.savefig(out, dpi=120)
print("wrote", out)
