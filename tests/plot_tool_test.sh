#!/usr/bin/env bash
# Runs short brvean jobs into a temporary directory and checks that
# tools/plot.py draws each figure kind from them (PNG and SVG).
set -euo pipefail
BRVEAN=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
CFG=$SRC/configs/ma_tau_wai.yaml
FAST="--set analysis.method=modal --set analysis.free_vibration=0.2"
"$BRVEAN" modes "$CFG" -q -o "$OUT/run" --count 4
"$BRVEAN" influence "$CFG" -q -o "$OUT/run"
"$BRVEAN" simulate "$CFG" -q -o "$OUT/run" $FAST
"$BRVEAN" spectrum "$OUT/run/response.csv" -q -o "$OUT/run"
"$BRVEAN" sweep "$CFG" -q -o "$OUT/sweep" $FAST --vary "vehicles[0].speed=8:12:2" --vary road.roughness.seed=1:2:2
"$BRVEAN" plan "$SRC/configs/plan_ma_tau_wai.yaml" -q -o "$OUT/plan" --set plan.simulated_tests=0 \
  --set plan.rate=50 --set plan.roads=2 --set plan.search.budget=2
"$SRC/tools/plot.py" "$OUT" > "$OUT/log"
for f in run/response run/spectrum run/modes sweep/sweep plan/plan; do
  for ext in png svg; do
    test -s "$OUT/$f.$ext" || { echo "missing $f.$ext"; cat "$OUT/log"; exit 1; }
  done
done
echo "plot tool: all figure kinds drawn"
