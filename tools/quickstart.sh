#!/usr/bin/env bash
# The README's main job on the shipped default data: set up and build, then
# the Ma Tau Wai model's natural modes, static influence lines, the coupled
# crossing of the control vehicle and the spectra of the simulated records.
# Then it calibrates the model to the synthetic Test 3 record, predicts the
# crossing at three other speeds with the calibrated values, identifies the
# axle forces from the same record, runs an impact-factor sweep and the
# impact study across spans, and draws every figure (PNG and SVG next to each
# output).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
build/bin/brvean modes configs/ma_tau_wai.yaml -o out/ma_tau_wai --count 10
build/bin/brvean influence configs/ma_tau_wai.yaml -o out/ma_tau_wai
build/bin/brvean simulate configs/ma_tau_wai.yaml -o out/ma_tau_wai
build/bin/brvean spectrum out/ma_tau_wai/response.csv -o out/ma_tau_wai --fmax 30
build/bin/brvean calibrate configs/ma_tau_wai_calibrate.yaml -o out/ma_tau_wai/calibrate
for v in 6 12 18; do
  build/bin/brvean simulate out/ma_tau_wai/calibrate/calibrated.yaml -q -o out/ma_tau_wai/predict_${v}ms \
    --set vehicles[0].speed=$v
done
echo "predictions with the calibrated model: out/ma_tau_wai/predict_{6,12,18}ms/summary.yaml"
build/bin/brvean identify configs/ma_tau_wai_identify.yaml -o out/ma_tau_wai/identify
build/bin/brvean sweep configs/impact_study_20m.yaml -q -o out/ma_tau_wai/impact \
  --vary vehicles[0].speed=5:30:6 --vary road.roughness.seed=1:10:10
tools/scripts/impact_study.sh out/impact_study
tools/plot.py out/ma_tau_wai --truth datasets/ma_tau_wai/test3_true_wheel_forces.csv
