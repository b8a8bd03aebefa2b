// The work of brvean identify. See identify_run.h.
#include "cli/identify_run.h"

namespace brvean {

IdentifyRun RunIdentification(IdentificationSetup* setup) {
  IdentifyRun run;
  const KinematicsEstimate& est = setup->estimate;
  run.estimated = est.speed || est.spacing || est.entry_time || est.lateral;
  if (run.estimated) {
    Config updated;
    run.kinematics = EstimateAxleKinematics(setup->config, setup->record, est, &updated);
    setup->config = updated;
  }
  // Influence lines for Moses: the model's, calibrated now from this record of
  // a known truck, or read from a calibrated file.
  const bool moses = setup->method == "moses";
  // tikhonov removes the record's drift itself (IdentifyForces); Moses' fits
  // take the record with it removed.
  BaselineReport baseline;
  if (moses) baseline = RemoveBaseline(setup->config, setup->spec.baseline, &setup->record);
  run.calibrated_lines = moses && setup->influence_lines == "calibrate";
  if (run.calibrated_lines)
    run.lines =
        CalibrateInfluenceLines(setup->config, setup->record, setup->influence_line_intervals);
  const InfluenceLineTable* table =
      run.calibrated_lines ? &run.lines
                           : (moses && setup->influence_lines != "model" ? &setup->table : nullptr);
  run.result = moses ? IdentifyStaticWeights(setup->config, setup->record, table)
                     : IdentifyForces(setup->config, setup->record, setup->spec);
  if (moses) run.result.baseline = baseline;
  if (setup->discretization_check && !moses) {
    run.checked = true;
    run.discretization = CheckDiscretization(setup->config, setup->record, setup->spec, run.result);
    const std::string& w = run.discretization.warning;
    if (!w.empty())
      run.result.warning = run.result.warning.empty() ? w : run.result.warning + "; " + w;
  }
  return run;
}

CalibrationSetup LoadCalibrationForRun(const ConfigDocument& doc) {
  CalibrationSetup setup = LoadCalibration(doc);
  for (const std::string& w : ScreenChannels(&setup.record)) setup.warnings.push_back(w);
  return setup;
}

}  // namespace brvean
