// The `calibration` section of a config: parsed and validated here (the
// config layer is the only YAML reader), turned into the inverse layer's plain
// CalibrationSpec, a MeasuredRecord in SI units, and a ConfigFactory that
// substitutes parameter values into the YAML tree and re-validates it.
#pragma once

#include <string>
#include <vector>

#include "brvean/calibration.h"
#include "config/config_loader.h"

namespace brvean {

struct CalibrationSetup {
  CalibrationSpec spec;
  MeasuredRecord record;
  ConfigFactory factory;
  // Writes the document with `values` substituted, file paths made relative
  // to `output_dir`: a complete, runnable config (calibrated.yaml).
  std::function<std::string(const std::vector<double>&, const std::string&)> emit;
  std::vector<std::string> warnings;  // printed by calibrate, written to calibration.yaml
};

// Throws InputError naming the file, line and key. `without_record`: the
// measured record is neither required nor read (record left empty; brvean
// plan simulates one).
CalibrationSetup LoadCalibration(const ConfigDocument& doc, bool without_record = false);

// Reads a measured record (CSV with `time` and the channel columns) and
// converts it to SI. `units`: strain | microstrain | si.
MeasuredRecord ReadMeasuredRecord(const std::string& file, const std::vector<std::string>& channels,
                                  const std::string& units);

// The same from a table already read (the CSV fuzz harness uses this).
struct CsvTable;
MeasuredRecord MeasuredRecordFromTable(const CsvTable& t, const std::vector<std::string>& channels,
                                       const std::string& units);

// Current numeric value at a config path (the first item of a list), or
// InputError if the path names no numeric value.
double NumericValueAt(const ConfigDocument& doc, const std::string& path);

}  // namespace brvean

#include "brvean/force_identification.h"

namespace brvean {

struct IdentificationSetup {
  Config config;
  MeasuredRecord record;
  IdentificationSpec spec;
  std::string method;  // tikhonov | moses
  KinematicsEstimate estimate;  // identification.estimate
  std::string influence_lines = "model";  // model | calibrate | a file (read into `table`)
  InfluenceLineTable table;
  int influence_line_intervals = 0;  // calibrate: intervals of the span (default ~2 m each)
  // measured.gains / measured.offsets (SI), already undone in `record`;
  // empty when not given.
  std::vector<double> channel_gains, channel_offsets;
  bool discretization_check = false;  // identification.discretization_check (tikhonov)
};

// The `identification` section. Throws InputError naming file, line, key.
IdentificationSetup LoadIdentification(const ConfigDocument& doc);

}  // namespace brvean
