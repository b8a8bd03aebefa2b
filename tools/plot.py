#!/usr/bin/python3
"""Figures from brvean outputs (PNG and SVG), with axes in units and legends.

Usage: tools/plot.py DIR [--truth WHEEL_FORCES_CSV]

Scans DIR (recursively) for brvean output files and writes, next to each:
  response.csv (+ influence.csv in the same dir) -> response.png/svg: time
      histories with the static influence line under the static axle loads
  fit.csv        -> fit.png/svg: measured vs simulated per channel
  forces.csv     -> forces.png/svg: identified axle forces (vs --truth, a
      wheel_forces.csv with axle:<v>:<a> columns, if given)
  spectrum.csv   -> spectrum.png/svg: auto-spectra with the peaks of spectrum.yaml
  mode_shapes.csv-> modes.png/svg: deck deflection contours of the first modes
  sweep.csv      -> sweep.png/svg: dynamic amplification vs the first varied
      value, mean and 5-95% band over the second (e.g. roughness seeds)
  plan_noise.csv (+ plan_gauges.csv) -> plan.png/svg: brvean plan's expected
      errors against the noise level and, with a search, the number of gauges
Uses Debian's python3-matplotlib (tools/setup.sh installs it).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

UNITS = {"moment": "N·m", "deflection": "m", "strain": "µε", "axle": "kN", "wheel": "kN"}


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    cols = {h: [] for h in header}
    for r in data:
        for h, v in zip(header, r):
            cols[h].append(float(v))
    return header, cols


def scale_label(name):
    kind = name.split(":")[0]
    if kind == "strain":
        return 1e6, "strain (µε)"
    if kind == "moment":
        return 1e-3, "moment (kN·m)"
    if kind == "deflection":
        return 1e3, "deflection (mm)"
    return 1.0, name


def save(fig, path_no_ext):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{path_no_ext}.{ext}", dpi=110)
    plt.close(fig)
    print(f"plot: wrote {path_no_ext}.png/.svg")


def plot_response(d):
    header, c = read_csv(os.path.join(d, "response.csv"))
    outs = [h for h in header if h.split(":")[0] in ("moment", "deflection", "strain")]
    infl = None
    if os.path.exists(os.path.join(d, "influence.csv")):
        ih, ic = read_csv(os.path.join(d, "influence.csv"))
        if ih[0] == "position":
            infl = ic
    shown = outs[:4]
    fig, axes = plt.subplots(len(shown), 1, figsize=(8, 2.3 * len(shown)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], shown):
        s, label = scale_label(name)
        ax.plot(c["time"], [v * s for v in c[name]], lw=1, label="dynamic (simulate)")
        if infl and name in infl:
            pos, val = infl["position"], infl[name]
            fx = c.get("front_x:0")
            stat = []
            for x in fx:
                if x <= pos[0] or x >= pos[-1]:
                    stat.append(0.0)
                    continue
                lo, hi = 0, len(pos) - 1
                while hi - lo > 1:
                    mid = (lo + hi) // 2
                    lo, hi = (mid, hi) if pos[mid] <= x else (lo, mid)
                t = (x - pos[lo]) / (pos[hi] - pos[lo])
                stat.append((val[lo] * (1 - t) + val[hi] * t) * s)
            ax.plot(c["time"], stat, "--", lw=1, label="static influence line")
        ax.set_ylabel(label)
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("time (s)")
    save(fig, os.path.join(d, "response"))


def plot_fit(d):
    header, c = read_csv(os.path.join(d, "fit.csv"))
    chans = [h.split(":", 1)[1] for h in header if h.startswith("measured:")]
    n = len(chans)
    cols = 2 if n > 3 else 1
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(8 if cols == 1 else 11, 2.0 * rows + 0.5), squeeze=False, sharex=True)
    for i, ch in enumerate(chans):
        ax = axes[i // cols][i % cols]
        ax.plot(c["time"], [v * 1e6 for v in c["measured:" + ch]], lw=0.6, color="0.5", label="measured")
        ax.plot(c["time"], [v * 1e6 for v in c["simulated:" + ch]], lw=1.0, color="C3", label="model")
        ax.set_title(ch, fontsize=9)
        ax.set_ylabel("µε (or SI ×1e6)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    for j in range(n, rows * cols):
        axes[j // cols][j % cols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    save(fig, os.path.join(d, "fit"))


def plot_forces(d, truth):
    header, c = read_csv(os.path.join(d, "forces.csv"))
    axles = [h for h in header if h.startswith("axle:")]
    tc = read_csv(truth)[1] if truth else None
    fig, axes = plt.subplots(len(axles), 1, figsize=(8, 2.6 * len(axles)), squeeze=False, sharex=True)
    for ax, a in zip(axes[:, 0], axles):
        t = [x for x, v in zip(c["time"], c[a]) if not math.isnan(v)]
        f = [v / 1e3 for v in c[a] if not math.isnan(v)]
        if tc and a in tc:
            ax.plot(tc["time"], [v / 1e3 for v in tc[a]], color="0.4", lw=0.8, label="true (generating run)")
        ax.plot(t, f, color="C0", lw=1.2, label="identified")
        if t:
            ax.set_xlim(min(t) - 0.2, max(t) + 0.2)
        ax.set_ylabel("force (kN)")
        ax.set_title(a, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    save(fig, os.path.join(d, "forces"))


def plot_spectrum(d):
    header, c = read_csv(os.path.join(d, "spectrum.csv"))
    peaks = {}
    ypath = os.path.join(d, "spectrum.yaml")
    if os.path.exists(ypath):
        current = None
        for line in open(ypath):
            s = line.strip()
            if s.endswith(":") and not s.startswith("-") and line.startswith("  ") and not line.startswith("    "):
                current = s[:-1].strip('"')
                peaks[current] = []
            elif s.startswith("- {frequency_hz:") and current:
                peaks[current].append(float(s.split("frequency_hz:")[1].split(",")[0]))
    names = [h for h in header if h != "frequency"][:4]
    fig, ax = plt.subplots(figsize=(8, 4))
    for i, n in enumerate(names):
        vals = c[n]
        top = max(vals) or 1.0
        ax.semilogy(c["frequency"], [max(v / top, 1e-8) for v in vals], lw=1, label=n, color=f"C{i}")
        for p in peaks.get(n, [])[:3]:
            ax.axvline(p, color=f"C{i}", ls=":", lw=0.8)
            ax.text(p, 1.3, f"{p:.2f}", color=f"C{i}", fontsize=7, rotation=90, va="bottom")
    ax.set_xlim(0, min(30, max(c["frequency"])))
    ax.set_ylim(1e-6, 5)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD / its maximum (–)")
    ax.set_title("auto-spectra, peaks dotted")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    save(fig, os.path.join(d, "spectrum"))


def plot_modes(d):
    header, c = read_csv(os.path.join(d, "mode_shapes.csv"))
    modes = [h for h in header if h.startswith("mode:")][:4]
    if "y" not in c:
        fig, ax = plt.subplots(figsize=(8, 3))
        for m in modes:
            ax.plot(c["x"], c[m], label=m)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("deflection (mass-normalised)")
        ax.legend()
        save(fig, os.path.join(d, "modes"))
        return
    freqs = {}
    ypath = os.path.join(d, "modes.yaml")
    if os.path.exists(ypath):
        for line in open(ypath):
            if "number:" in line and "frequency_hz:" in line:
                num = int(line.split("number:")[1].split(",")[0])
                fr = float(line.split("frequency_hz:")[1].split(",")[0])
                kind = line.split("kind:")[1].split(",")[0].strip()
                freqs[num] = (fr, kind)
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), squeeze=False)
    for ax, m in zip(axes.flat, modes):
        num = int(m.split(":")[1])
        tc = ax.tricontourf(c["x"], c["y"], c[m], levels=21, cmap="RdBu_r")
        fig.colorbar(tc, ax=ax, label="deflection (mass-normalised, down +)")
        fr, kind = freqs.get(num, (float("nan"), ""))
        ax.set_title(f"mode {num}: {fr:.3f} Hz {kind}", fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")
    save(fig, os.path.join(d, "modes"))


def plot_sweep(d):
    header, c = read_csv(os.path.join(d, "sweep.csv"))
    varied = [h for h in header if not h.split(":")[0] in ("peak", "static_peak", "dynamic_amplification")]
    dafs = [h for h in header if h.startswith("dynamic_amplification:")][:3]
    xs = sorted(set(c[varied[0]]))
    fig, ax = plt.subplots(figsize=(8, 4))
    for i, name in enumerate(dafs):
        mean, lo, hi = [], [], []
        for x in xs:
            v = sorted(val for xx, val in zip(c[varied[0]], c[name]) if xx == x)
            mean.append(sum(v) / len(v))
            lo.append(v[int(0.05 * (len(v) - 1))])
            hi.append(v[int(math.ceil(0.95 * (len(v) - 1)))])
        ax.plot(xs, mean, "o-", color=f"C{i}", label=name.split(":", 1)[1] + " mean")
        if len(varied) > 1:
            ax.fill_between(xs, lo, hi, color=f"C{i}", alpha=0.2, label="5-95% over " + varied[1])
    ax.set_xlabel(varied[0] + (" (m/s)" if varied[0].endswith("speed") else ""))
    ax.set_ylabel("dynamic amplification (–)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(d, "sweep"))


def plot_plan(d):
    _, noise = read_csv(os.path.join(d, "plan_noise.csv"))
    gauges_path = os.path.join(d, "plan_gauges.csv")
    panels = 2 if os.path.exists(gauges_path) else 1
    fig, axes = plt.subplots(1, panels, figsize=(5 * panels, 4), squeeze=False)
    series = [("dynamic_error_known_vehicle", "dynamic part, known vehicle (fraction of its RMS)"),
              ("static_error_mean", "static axle weight (fraction)"), ("gross_weight_error", "gross weight (fraction)")]

    def draw(ax, x, c, xlabel):
        for i, (name, label) in enumerate(series):
            ax.plot(x, c[name], "o-", color=f"C{i}", label=label)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("expected RMS error (–)")
        ax.set_yscale("log")  # static weights' errors are 1-2 decades below the dynamic part's
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)

    draw(axes[0][0], noise["noise_factor"], noise, "noise (multiple of the stated)")
    axes[0][0].set_xscale("log")
    if panels == 2:
        _, g = read_csv(gauges_path)
        draw(axes[0][1], g["channels"], g, "gauges (the search's best of each size)")
        axes[0][1].xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    save(fig, os.path.join(d, "plan"))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir")
    p.add_argument("--truth", help="wheel_forces.csv of the run that made the record")
    a = p.parse_args()
    if not os.path.isdir(a.dir):
        print(f"plot: error: {a.dir}: not a directory", file=sys.stderr)
        return 2
    done = 0
    for root, _, files in os.walk(a.dir):
        jobs = [("response.csv", plot_response), ("fit.csv", plot_fit), ("spectrum.csv", plot_spectrum),
                ("mode_shapes.csv", plot_modes), ("sweep.csv", plot_sweep), ("plan_noise.csv", plot_plan)]
        for name, fn in jobs:
            if name in files:
                fn(root)
                done += 1
        if "forces.csv" in files:
            plot_forces(root, a.truth)
            done += 1
    if done == 0:
        print(f"plot: error: no brvean outputs under {a.dir}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
