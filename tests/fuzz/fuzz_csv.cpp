// libFuzzer target: the CSV reader used for measured records, road profiles
// and time histories. On any bytes it must return a rectangular table of
// finite numbers or throw InputError with one line naming "fuzz.csv" and,
// for row defects, the line. Then the record checks the commands apply:
// strictly increasing `time` (and `x`), conversion to a MeasuredRecord of
// every other column.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "brvean/errors.h"
#include "config/calibration_config.h"
#include "io/csv_table.h"

namespace {
[[noreturn]] void Finding(const std::string& what) {
  std::cerr << what << "\n";
  std::abort();
}
void Check(const brvean::InputError& e) {
  const std::string m = e.what();
  if (m.empty() || m.find('\n') != std::string::npos) Finding("error message is not one line: [" + m + "]");
  if (m.rfind("fuzz.csv", 0) != 0) Finding("error message does not name the file: [" + m + "]");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const brvean::CsvTable t = brvean::ParseCsv(in, "fuzz.csv");
    if (t.values.rows() == 0 || t.values.cols() != static_cast<Eigen::Index>(t.header.size()))
      Finding("table shape does not match its header");
    if (t.lines.size() != static_cast<size_t>(t.values.rows())) Finding("a row without its line number");
    for (size_t r = 1; r < t.lines.size(); ++r)
      if (t.lines[r] <= t.lines[r - 1]) Finding("row line numbers do not increase");
    for (Eigen::Index r = 0; r < t.values.rows(); ++r)
      for (Eigen::Index c = 0; c < t.values.cols(); ++c)
        if (!std::isfinite(t.values(r, c))) Finding("non-finite value accepted");
    if (t.column("x") >= 0) brvean::RequireIncreasing(t, t.column("x"));
    std::vector<std::string> channels;
    for (const auto& h : t.header)
      if (h != "time") channels.push_back(h);
    if (t.column("time") >= 0) {
      const brvean::MeasuredRecord r = brvean::MeasuredRecordFromTable(t, channels, "microstrain");
      if (r.values.rows() != t.values.rows()) Finding("record lost rows");
    } else {
      (void)t.require_column("time");  // must throw
      Finding("require_column returned for an absent column");
    }
  } catch (const brvean::InputError& e) {
    Check(e);
  }
  return 0;
}
