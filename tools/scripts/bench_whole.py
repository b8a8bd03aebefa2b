#!/usr/bin/python3
"""Whole-process benchmark (prints numbers; not a pass/fail test).

Times the README's commands and a VBI-2D-sized case as a user runs them:
a fresh process each time, CSV files written, start-up and exit included.
For every command: the best and the median of N runs of CPU time (user +
system of the child, from getrusage) and wall time, and the CPU time as a
ratio to `brvean --version` run in the same loop (the process start-up
floor: dynamic loading of the libraries). Runs of the commands are
interleaved round by round, so that the box's drift hits them alike.

Usage: tools/scripts/bench_whole.py [--build build] [--rounds 5] [--quick]
  --quick  leaves out calibrate and identify (the slow ones)
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(cmd, cwd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit("bench_whole: %s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.decode()[-500:]))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    exe = os.path.join(a.build, "bin", "brvean")
    if not os.access(exe, os.X_OK):
        sys.exit("bench_whole: no %s (build first)" % exe)
    out = tempfile.mkdtemp(prefix="brvean-bench-")
    cfg = os.path.join(ROOT, "configs")
    sprung = os.path.join(ROOT, "tests", "golden", "configs", "beam_sprung_mass_profile.yaml")
    cases = [
        ("start-up (--version)", [exe, "--version"]),
        # VBI-2D's SprungVeh verification size: 60 beam elements, 1000 steps/s,
        # a damped sprung mass on a kinked profile, full FE, CSVs written.
        ("sprung mass, 60-el beam, 1 ms, full", [exe, "simulate", sprung, "-q", "-o", out + "/sprung"]),
        ("modes Ma Tau Wai (10)", [exe, "modes", cfg + "/ma_tau_wai.yaml", "--count", "10", "-q", "-o", out + "/m"]),
        ("influence Ma Tau Wai", [exe, "influence", cfg + "/ma_tau_wai.yaml", "-q", "-o", out + "/i"]),
        ("simulate Ma Tau Wai full", [exe, "simulate", cfg + "/ma_tau_wai.yaml", "-q", "-o", out + "/f"]),
        ("simulate Ma Tau Wai modal", [exe, "simulate", cfg + "/ma_tau_wai.yaml", "-q", "-o", out + "/mo",
                                       "--set", "analysis.method=modal"]),
        ("wim 2 min (shipped)", [exe, "wim", cfg + "/wim_20m_beam.yaml", "-q", "-o", out + "/w"]),
    ]
    if not a.quick:
        cases += [
            ("identify Ma Tau Wai (7 ch, 1 kHz)", [exe, "identify", cfg + "/ma_tau_wai_identify.yaml", "-q",
                                                   "-o", out + "/id"]),
            ("calibrate Ma Tau Wai Test 3", [exe, "calibrate", cfg + "/ma_tau_wai_calibrate.yaml", "-q",
                                             "-o", out + "/cal"]),
        ]
    cpu = {name: [] for name, _ in cases}
    wall = {name: [] for name, _ in cases}
    for name, cmd in cases:  # warm-up: page cache, first-run costs
        run(cmd, ROOT)
    for r in range(a.rounds):
        for name, cmd in cases:
            c, w = run(cmd, ROOT)
            cpu[name].append(c)
            wall[name].append(w)
    floor = statistics.median(cpu[cases[0][0]])
    print("bench_whole: %s, %d rounds (interleaved), CPU = user + system of the process" % (exe, a.rounds))
    print("%-38s %10s %10s %10s %10s %12s" % ("command", "cpu_best_ms", "cpu_med_ms", "wall_best", "wall_med",
                                             "cpu/start-up"))
    for name, _ in cases:
        print("%-38s %10.1f %10.1f %10.1f %10.1f %12.1f" % (
            name, 1e3 * min(cpu[name]), 1e3 * statistics.median(cpu[name]), 1e3 * min(wall[name]),
            1e3 * statistics.median(wall[name]), statistics.median(cpu[name]) / floor if floor > 0 else 0))
    subprocess.run(["rm", "-rf", out])


if __name__ == "__main__":
    main()
