#!/usr/bin/python3
"""Table and figure of the impact study (tools/scripts/impact_study.sh).

Reads OUT/sweep_<L>m/sweep.csv and OUT/modes_<L>m/modes.yaml for L = 10, 20,
30 m; prints a Markdown table of the dynamic amplification of the midspan
moment (mean and 95th percentile over the roughness samples, the worst speed)
per span and road class beside the codes, and draws OUT/impact_vs_span.png/svg.

Codes (as the companion paper compares them):
  AASHTO Standard Specifications: I = 15.24 / (L + 38.1), L in m, I <= 0.30.
  OHBDC (1983), dynamic load allowance from the first flexural frequency f1:
    0.20 for f1 < 1 Hz, rising linearly to 0.40 at 2.5 Hz, 0.40 up to 4.5 Hz,
    falling linearly to 0.20 at 6 Hz, 0.20 above.
"""
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SPANS = (10, 20, 30)
CLASSES = {6.4e-07: "class B (A_r 0.64e-6)", 2.56e-06: "class C (A_r 2.56e-6)"}
COLUMN = "dynamic_amplification:moment:mid"


def aashto(span):
    return 1.0 + min(0.30, 15.24 / (span + 38.1))


def ohbdc(f1):
    if f1 < 1.0:
        dla = 0.2
    elif f1 < 2.5:
        dla = 0.2 + 0.2 * (f1 - 1.0) / 1.5
    elif f1 <= 4.5:
        dla = 0.4
    elif f1 < 6.0:
        dla = 0.4 - 0.2 * (f1 - 4.5) / 1.5
    else:
        dla = 0.2
    return 1.0 + dla


def percentile(values, q):
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (pos - lo) * (v[hi] - v[lo])


def first_frequency(path):
    with open(path) as f:
        m = re.search(r"frequencies_hz: \[([0-9.eE+-]+)", f.read())
    return float(m.group(1))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out/impact_study"
    rows = []
    for span in SPANS:
        f1 = first_frequency(os.path.join(out, f"modes_{span}m", "modes.yaml"))
        groups = {}
        with open(os.path.join(out, f"sweep_{span}m", "sweep.csv")) as f:
            for r in csv.DictReader(f):
                key = (float(r["road.roughness.coefficient"]), float(r["vehicles[0].speed"]))
                groups.setdefault(key, []).append(float(r[COLUMN]))
        for coeff, label in CLASSES.items():
            per_speed = {s: v for (c, s), v in groups.items() if math.isclose(c, coeff, rel_tol=1e-6)}
            means = {s: sum(v) / len(v) for s, v in per_speed.items()}
            p95 = {s: percentile(v, 0.95) for s, v in per_speed.items()}
            worst = max(p95, key=p95.get)
            rows.append(dict(span=span, f1=f1, road=label, coeff=coeff, mean=max(means.values()),
                             p95=p95[worst], speed=worst, p95_by_speed=p95, aashto=aashto(span), ohbdc=ohbdc(f1)))
    print("| span (m) | f1 (Hz) | road | mean DAF, worst speed | p95 DAF (speed) | AASHTO 1+I | OHBDC 1+DLA |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['span']} | {r['f1']:.2f} | {r['road']} | {r['mean']:.3f} | {r['p95']:.3f} ({r['speed']:g} m/s) "
              f"| {r['aashto']:.3f} | {r['ohbdc']:.3f} |")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    spans = list(SPANS)
    for (coeff, label), colour in zip(CLASSES.items(), ("tab:blue", "tab:red")):
        sel = [r for r in rows if r["coeff"] == coeff]
        ax.plot(spans, [r["p95"] for r in sel], "o-", color=colour, label=f"brvean p95, worst speed, {label}")
        ax.plot(spans, [r["mean"] for r in sel], "s--", color=colour, alpha=0.6,
                label=f"brvean mean, worst speed, {label}")
    fine = [10 + 0.5 * k for k in range(41)]
    ax.plot(fine, [aashto(s) for s in fine], "k-", lw=2, label="AASHTO 1 + 15.24/(L + 38.1)")
    sel = [r for r in rows if r["coeff"] == 6.4e-07]
    ax.plot(spans, [r["ohbdc"] for r in sel], "kD:", lw=1.5, label="OHBDC 1 + DLA(f1)")
    ax.set_xlabel("span L (m)")
    ax.set_ylabel("dynamic amplification of midspan moment (-)")
    ax.set_title("Impact factor vs span (Table 1 bridges and vehicles, 5-30 m/s, 10 roads each)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"impact_vs_span.{ext}"), dpi=110)
    print(f"plot: wrote {os.path.join(out, 'impact_vs_span')}.png/.svg")


if __name__ == "__main__":
    main()
