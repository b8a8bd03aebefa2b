// The `measured` block of calibration and identification: a record file in
// SI, its channels and noise. See sections.h and calibration_config.h.
#include <algorithm>
#include <filesystem>

#include "brvean/outputs.h"
#include "config/calibration_config.h"
#include "config/sections.h"
#include "io/csv_table.h"

namespace brvean {

MeasuredRecord ReadMeasuredRecord(const std::string& file, const std::vector<std::string>& channels,
                                  const std::string& units) {
  return MeasuredRecordFromTable(ReadCsv(file), channels, units);
}

MeasuredRecord MeasuredRecordFromTable(const CsvTable& t, const std::vector<std::string>& channels,
                                       const std::string& units) {
  const std::string& file = t.file;
  const int ct = t.require_column("time");
  RequireIncreasing(t, ct);
  MeasuredRecord r;
  r.file = file;
  r.channels = channels;
  r.lines = t.lines;
  r.time.resize(t.values.rows());
  for (Eigen::Index k = 0; k < t.values.rows(); ++k) r.time[k] = t.values(k, ct);
  const double factor = units == "microstrain" ? 1e-6 : 1.0;
  r.values.resize(t.values.rows(), static_cast<int>(channels.size()));
  for (size_t c = 0; c < channels.size(); ++c) r.values.col(c) = factor * t.values.col(t.require_column(channels[c]));
  return r;
}

// The `measured` block of calibration / identification: the record file
// (relative to the config), its units and channels (outputs of `base`), and
// optional per-channel noise; returns the record in SI.
MeasuredRecord ParseMeasured(const Context& ctx, const MapReader& meas, const ConfigDocument& doc,
                             const Config& base, std::string* units_out) {
  std::filesystem::path file(meas.text("file"));
  if (file.is_relative()) file = std::filesystem::path(doc.directory) / file;
  const std::string units = meas.choice("units", {"strain", "microstrain", "si"}, "si");
  const YAML::Node chn = meas.require("channels");
  if (!chn.IsSequence() || chn.size() == 0) meas.fail("channels", "expected a list of output names");
  // A channel is an output's name, or its response.csv column
  // (moment:<name>, deflection:<name>, strain:<name>) when a section and a
  // deflection share a name.
  std::vector<std::string> names, columns, channels;
  for (const auto& o : OutputNames(base.outputs)) names.push_back(o.name), columns.push_back(o.column);
  for (size_t k = 0; k < chn.size(); ++k) {
    const std::string where = meas.path("channels") + "[" + std::to_string(k) + "]";
    const std::string ch = ToString(ctx, chn[k], where);
    const long by_name = std::count(names.begin(), names.end(), ch);
    if (by_name == 0 && std::find(columns.begin(), columns.end(), ch) == columns.end()) {
      std::string what = "'" + ch + "' is not an output of this config (outputs: sections, deflections, gauges, accelerations, reactions, shears, rotations)";
      const std::string guess = ClosestMatch(ch, names);
      if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
      Fail(ctx, chn[k], where, what);
    }
    if (by_name > 1) {
      std::string which;
      for (size_t n = 0; n < names.size(); ++n)
        if (names[n] == ch) which += (which.empty() ? "" : " or ") + columns[n];
      Fail(ctx, chn[k], where, "'" + ch + "' names more than one output; write " + which);
    }
    channels.push_back(ch);
  }
  if (!doc.read_files) meas.fail("file", "reading files is disabled for this document");
  const std::string problem = InputFileProblem(file.string());
  if (!problem.empty()) meas.fail("file", "measured record '" + file.string() + "': " + problem);
  MeasuredRecord record = ReadMeasuredRecord(file.string(), channels, units);
  if (meas.has("noise")) {
    const double factor = units == "microstrain" ? 1e-6 : 1.0;
    for (double v : meas.per_item("noise", channels.size(), Positive("in the record's units"), "channel"))
      record.noise.push_back(v * factor);
  }
  *units_out = units;
  return record;
}

}  // namespace brvean
