#!/usr/bin/env bash
# The impact-factor study across span, speed and road roughness (
# after the seed's companion paper, Part II): the seed's Table 1 bridges of
# 10, 20 and 30 m as slab-on-girder decks with their Table 1 vehicles
# (configs/impact_study_{10,20,30}m.yaml), 6 speeds (5-30 m/s), two road
# classes (A_r = 0.64e-6, the seed's "good" road = ISO class B, and 4x that,
# class C), 10 roughness samples each: 360 coupled runs. Then a table and a
# figure comparing the 95th-percentile amplification of the midspan moment
# with AASHTO's 15.24/(L+38.1) and OHBDC's frequency-based allowance.
# Usage: tools/scripts/impact_study.sh [OUT] [VEHICLE]
#   OUT      default out/impact_study (~15 s with the Table 1 vehicles)
#   VEHICLE  a file of configs/vehicles/ (e.g. tractor_3s2.yaml): every run
#            uses that vehicle instead, on the deck's central girder line
#            (the 3S2: ~2 min)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT="${1:-out/impact_study}"
VEHICLE="${2:-}"
BRVEAN="${BRVEAN:-build/bin/brvean}"
mkdir -p "$OUT"
for span in 10 20 30; do
  config="configs/impact_study_${span}m.yaml"
  if [ -n "$VEHICLE" ]; then
    # The same config with its vehicles section replaced by the library's
    # vehicle, included by absolute path, in the Table 1 vehicle's lane.
    with="$OUT/impact_study_${span}m_$(basename "$VEHICLE" .yaml).yaml"
    python3 - "$config" "$PWD/configs/vehicles/$(basename "$VEHICLE")" "$with" <<'PY'
import re, sys
src, vehicle, dst = sys.argv[1:]
text = open(src).read()
lane = re.search(r"centreline_y:\s*([0-9.]+)", text).group(1)
head, rest = text.split("\nvehicles:\n", 1)
tail = rest[rest.index("\nroad:\n") + 1:]
open(dst, "w").write(head + "\nvehicles:\n  - {include: %s, speed: 15.0, centreline_y: %s}\n" % (vehicle, lane) + tail)
PY
    config="$with"
  fi
  "$BRVEAN" modes "$config" --count 3 -q -o "$OUT/modes_${span}m"
  "$BRVEAN" sweep "$config" -q -o "$OUT/sweep_${span}m" \
    --vary vehicles[0].speed=5:30:6 --vary road.roughness.coefficient=0.64e-6:2.56e-6:2 \
    --vary road.roughness.seed=1:10:10
done
tools/scripts/impact_table.py "$OUT"
