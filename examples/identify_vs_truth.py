#!/usr/bin/python3
"""Axle forces identified from strain-like records, against the truth, as a
researcher would check a method: the seed paper's control truck (leaf-spring
suspensions with interleaf friction) crosses the 20 m beam of the seed's
Table 1 at 15 m/s on an ISO 8608 class B road. The "measured" record is made
by a different model than the one identifying (80 full-FE elements at 0.5 ms
against 20 elements, modal, 1 ms) with 2% noise on three moment channels;
the axle forces are identified with the vehicle prior (a linear rigid-body
vehicle with bounce and pitch on a random road, its axles on the same road,
its parameters from the records) and the
smooth prior, and compared with the simulated truth: static weights, and the
error and correlation of the dynamic part (force minus its mean while the
axle is on the span).

    PYTHONPATH=build/python examples/identify_vs_truth.py [OUT.png]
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
out = sys.argv[1] if len(sys.argv) > 1 else "identify_vs_truth.png"
span, speed, spacing = 20.0, 15.0, 4.6
channels = ["q1", "mid", "q3"]


def beam(elements, **extra):
    """The 20 m beam of the seed's Table 1 with moments at the quarter points."""
    return dict({
        "bridge": {"type": "beam", "span": span, "flexural_rigidity": 14.45e9, "mass_per_length": 8613.5,
                   "mesh": {"longitudinal": elements}, "damping": {"ratio": 0.02, "modes": [1, 2]}},
        "outputs": {"sections": [{"name": "q1", "x": 5.0}, {"name": "mid", "x": 10.0}, {"name": "q3", "x": 15.0}]},
        "vehicles": [{"include": truck, "speed": speed}],
    }, **extra)


# The truth: a finer model, the vehicle on a rough road.
truth = brvean.simulate(brvean.load_config(beam(80,
    road={"approach": 20.0, "roughness": {"model": "iso8608", "class": "B", "seed": 7, "tyre_patch": 0.24}},
    analysis={"time_step": 0.0005, "method": "full", "free_vibration": 0.3})))
t = truth["response"]["time"]
rng = np.random.default_rng(2026)
columns = [t]
for name in channels:
    m = truth["response"]["moment:" + name]
    columns.append(m + 0.02 * np.sqrt(np.mean(m ** 2)) * rng.standard_normal(len(m)))  # 2% of the RMS

with tempfile.TemporaryDirectory() as tmp:
    record = os.path.join(tmp, "record.csv")
    np.savetxt(record, np.column_stack(columns), delimiter=",", header="time," + ",".join(channels),
               comments="", fmt="%.17g")
    # Identify on the coarse model: only the bridge and where the axles are
    # (speed, spacing, entry time) are used, not the truck's masses or springs.
    results = {prior: brvean.identify(brvean.load_config(beam(20,
        road={"approach": 20.0},
        analysis={"time_step": 0.001, "method": "modal", "modes": 30},
        identification={"measured": {"file": record, "units": "si", "channels": channels},
                        "method": "tikhonov", "regularization": {"prior": prior}, "rate_hz": 200})))
        for prior in ("vehicle", "smooth")}

fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
for k, (axle, offset) in enumerate([("axle:0:1", 0.0), ("axle:0:2", spacing)]):
    ax = axes[k]
    for prior, result in results.items():
        forces = result["forces"]
        ti = forces["time"]
        identified = forces[axle]
        true = np.interp(ti, truth["wheel_forces"]["time"], truth["wheel_forces"][axle])
        x = np.interp(ti, t, truth["response"]["front_x:0"]) - offset   # the axle's position
        on = (x > 0.0) & (x < span)
        d_true = true[on] - true[on].mean()
        d_id = identified[on] - identified[on].mean()
        error = np.sqrt(np.mean((d_id - d_true) ** 2) / np.mean(d_true ** 2))
        corr = np.corrcoef(d_id, d_true)[0, 1]
        static_true = true[on].mean()
        static_id = result["static_axle_weights"][axle]
        print(f"{axle} ({prior} prior): static {static_id / 1e3:7.2f} kN (truth {static_true / 1e3:7.2f}, "
              f"{100 * (static_id / static_true - 1):+.2f}%), dynamic part RMS "
              f"{np.sqrt(np.mean(d_true ** 2)) / 1e3:.2f} kN, error {error:.3f} of it, correlation {corr:.3f}")
        if prior == "vehicle":
            ax.plot(ti[on], true[on] / 1e3, label="truth (80 elements, full FE)")
        ax.plot(ti[on], identified[on] / 1e3, "--" if prior == "vehicle" else ":",
                label=f"identified (20 elements, {prior} prior)")
    ax.set_ylabel(f"{axle} (kN)")
    ax.grid(True, alpha=0.3)
axes[0].legend(fontsize=8)
axes[0].set_title("Control truck, 15 m/s, ISO B road, 3 moments with 2% noise")
axes[1].set_xlabel("time (s)")
fig.tight_layout()
fig.savefig(out, dpi=120)
q = results["vehicle"]["quarter_car"]
print("vehicle prior: rigid body", f"body {q['body_hz']:.2f} Hz, pitch x{results['vehicle']['pitch_ratio']:.2f},",
      f"hop {q['hop_hz']:.2f} Hz, damping {q['damping']:.2f},",
      f"road coherence {results['vehicle']['road_coherence']:.2f},",
      "axle scales", " ".join(f"{x:.2f}" for x in results["vehicle"]["axle_dynamic_scale"]) + "; gross weight",
      f"{results['vehicle']['gross_weight'] / 1e3:.2f} kN")
print("wrote", out)
