#!/usr/bin/env bash
# The synthetic B-WIM dataset: traffic of the vehicle library on
# the 20 m beam of configs/wim_20m_beam.yaml, recorded by brvean's forward
# model on a 4x finer mesh (80 elements, full FE, 1/2048 s), 512 Hz, 2%
# noise, zero drift; the reference list of the vehicles' static weights.
# Two directions: FLOW heavy vehicles per hour entering at x = 0, OPPOSITE
# per hour entering at the far support (meeting traffic).
#   tools/scripts/make_wim_dataset.sh                     # the shipped 2 minutes (datasets/wim/beam20_2min)
#   tools/scripts/make_wim_dataset.sh /tmp/hour 3600 2026 300 300   # an hour, on demand (~2.5 min, ~110 MB)
# Arguments: OUT DURATION SEED FLOW OPPOSITE. Same arguments, same files.
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT="${1:-datasets/wim/beam20_2min}"; DURATION="${2:-120}"; SEED="${3:-5}"; FLOW="${4:-500}"; OPPOSITE="${5:-400}"
B="${BRVEAN_BUILD:-build}/bin"
"$B/make_wim_record" configs/wim_20m_beam.yaml -o "$OUT" --duration "$DURATION" --seed "$SEED" --flow "$FLOW" --opposite-flow "$OPPOSITE" \
  --noise 0.02 --drift 0.03 --digits 6 --set bridge.mesh.longitudinal=80 --set analysis.method=full
