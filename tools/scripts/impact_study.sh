#!/usr/bin/env bash
# The impact-factor study across span, speed and road roughness (issue 6;
# after the seed's companion paper, Part II): the seed's Table 1 bridges of
# 10, 20 and 30 m as slab-on-girder decks with their Table 1 vehicles
# (configs/impact_study_{10,20,30}m.yaml), 6 speeds (5-30 m/s), two road
# classes (A_r = 0.64e-6, the seed's "good" road = ISO class B, and 4x that,
# class C), 10 roughness samples each: 360 coupled runs. Then a table and a
# figure comparing the 95th-percentile amplification of the midspan moment
# with AASHTO's 15.24/(L+38.1) and OHBDC's frequency-based allowance.
# Usage: tools/scripts/impact_study.sh [OUT]   (default out/impact_study; ~15 s)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT="${1:-out/impact_study}"
BRVEAN="${BRVEAN:-build/bin/brvean}"
for span in 10 20 30; do
  "$BRVEAN" modes "configs/impact_study_${span}m.yaml" --count 3 -q -o "$OUT/modes_${span}m"
  "$BRVEAN" sweep "configs/impact_study_${span}m.yaml" -q -o "$OUT/sweep_${span}m" \
    --vary vehicles[0].speed=5:30:6 --vary road.roughness.coefficient=0.64e-6:2.56e-6:2 \
    --vary road.roughness.seed=1:10:10
done
tools/scripts/impact_table.py "$OUT"
