#!/usr/bin/env bash
# Regenerates datasets/field/: records of a structure richer than the models
# that fit them (configs/field/beam20_as_built*.yaml: partially fixed ends,
# a mesh twice as fine, full FE at half the time step). Three gauges at
# 200 Hz with 2% noise (E_p of make_record): the known 3-axle truck's
# calibration crossing (seed 1) and a 3S2 tractor-semitrailer to identify
# (seed 2), each with its true wheel forces.
# Usage: tools/scripts/make_field_records.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${1:-build}/bin
CH="--channel g1 --channel g2 --channel g3"
mkdir -p datasets/field
$BIN/make_record configs/field/beam20_as_built.yaml $CH --rate 200 --noise 0.02 --seed 1 --units strain \
  -o datasets/field/known_truck.csv --wheel-forces datasets/field/known_truck_wheel_forces.csv
$BIN/make_record configs/field/beam20_as_built_3s2.yaml $CH --rate 200 --noise 0.02 --seed 2 --units strain \
  -o datasets/field/tractor_3s2.csv --wheel-forces datasets/field/tractor_3s2_wheel_forces.csv
