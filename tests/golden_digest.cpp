// Golden digests. See golden_digest.h.
#include "golden_digest.h"
#include "test_files.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace brvean_test {
namespace {

constexpr double kCsvTolerance = 1e-9;   // of the column's scale
// A column whose every |value| is below kZeroColumn is zero but for
// round-off (the roll of a symmetric vehicle on the centre line: ~1e-16 rad,
// moving by its own size whenever the arithmetic is reordered): it is held
// to kZeroColumnTolerance absolute, i.e. to staying zero. No quantity brvean
// writes in SI units is physically this small.
constexpr double kZeroColumn = 1e-12, kZeroColumnTolerance = 1e-12;
constexpr double kYamlTolerance = 2e-9;  // of the value (1e-9 number + 1e-9 printing)

// Shortest of %.15g .. %.17g that reads back as v.
std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string Tolerance(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

bool ParseNumber(const std::string& s, double* v) {
  if (s == ".nan" || s == ".NaN" || s == "nan") {
    *v = NAN;
    return true;
  }
  if (s.empty()) {  // an empty cell: no value (vehicles.csv past a vehicle's axles)
    *v = NAN;
    return true;
  }
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return *end == '\0';
}

// Fields between commas, a trailing empty one kept (vehicles.csv's empty
// flag), a quoted field's commas and doubled quotes read (RFC 4180).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      cells.emplace_back();
    } else if (ch != '\r') {
      cells.back() += ch;
    }
  }
  return cells;
}

std::vector<int> SampleRows(int rows, int samples) {
  std::vector<int> r;
  if (rows <= samples) {
    for (int i = 0; i < rows; ++i) r.push_back(i);
    return r;
  }
  for (int i = 0; i < samples; ++i) r.push_back(static_cast<int>(std::lround(i * (rows - 1.0) / (samples - 1))));
  return r;
}

// Values that round-off is amplified into, with the relative tolerance they
// are determined to (of the value, or of the list's scale for a list). The
// smooth prior's GCV and L-curve points at weights far below the chosen one
// solve a system of condition number ~1e12: between two machines (other
// CPUs, same build and libraries) lcurve_solution at the smallest weight
// moved by 0.66%, gcv by 2.5e-5, lcurve_residual by 5.5e-6 relative, the
// effective parameter count by 6.1e-8 and the smooth prior's log evidence by
// 5.7e-9, while forces, weights and the chosen weight stayed within 1e-9.
// The tolerances are 3x (1e-6: 16x) those measured differences.
double RoundOffAmplifiedTolerance(const std::string& path) {
  const std::vector<std::pair<std::string, double>> loose = {
      {".curves.lcurve_solution[", 2e-2}, {".curves.gcv[", 1e-4}, {".curves.lcurve_residual[", 2e-5},
      {".effective_parameters", 1e-6},    {".log_evidence", 1e-6}};
  for (const auto& [key, tolerance] : loose)
    if (path.find(key) != std::string::npos) return tolerance;
  return kYamlTolerance;
}

void WalkYaml(const YAML::Node& node, const std::string& path, const std::vector<std::string>& skip,
              std::vector<DigestEntry>* out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
      WalkYaml(kv.second, path + "." + key, skip, out);
    }
  } else if (node.IsSequence()) {
    // A list of numbers shares one scale (a correlation row, frequencies).
    double scale = 0;
    bool numbers = true;
    for (const auto& item : node) {
      double v = 0;
      if (!item.IsScalar() || !ParseNumber(item.Scalar(), &v)) {
        numbers = false;
        break;
      }
      if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
    }
    // Long lists of numbers (the GCV curve) are sampled like a CSV column.
    std::vector<int> items = numbers ? SampleRows(static_cast<int>(node.size()), 17) : SampleRows(static_cast<int>(node.size()), 1 << 30);
    for (int i : items) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (numbers) {
        DigestEntry e;
        e.key = p;
        ParseNumber(node[i].Scalar(), &e.value);
        e.tolerance = RoundOffAmplifiedTolerance(p) * scale;
        out->push_back(e);
      } else {
        WalkYaml(node[i], p, skip, out);
      }
    }
  } else if (node.IsScalar()) {
    DigestEntry e;
    e.key = path;
    if (ParseNumber(node.Scalar(), &e.value)) {
      e.tolerance = std::isfinite(e.value) ? RoundOffAmplifiedTolerance(path) * std::abs(e.value) : 0.0;
    } else {
      e.numeric = false;
      e.text = node.Scalar();
    }
    out->push_back(e);
  }
}

}  // namespace

void Digest::add_csv(const std::string& path, const std::string& label, int samples) {
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot read " << path;
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsv(line);
  std::vector<std::vector<std::string>> cells;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    cells.push_back(SplitCsv(line));
    ASSERT_EQ(cells.back().size(), header.size()) << path << ":" << line_no;
  }
  // Numeric columns as numbers; a column with a cell that is not a number
  // (vehicles.csv's class and flag) as text, compared exactly.
  std::vector<bool> text(header.size(), false);
  for (const auto& row : cells)
    for (size_t c = 0; c < header.size(); ++c) {
      double v = 0;
      text[c] = text[c] || !ParseNumber(row[c], &v);
    }
  std::vector<std::string> numeric;
  for (size_t c = 0; c < header.size(); ++c)
    if (!text[c]) numeric.push_back(header[c]);
  brvean::Matrix m(static_cast<int>(cells.size()), static_cast<int>(numeric.size()));
  for (size_t r = 0; r < cells.size(); ++r)
    for (size_t c = 0, k = 0; c < header.size(); ++c)
      if (!text[c]) ParseNumber(cells[r][c], &m(static_cast<int>(r), static_cast<int>(k++)));
  add_matrix(label, numeric, m, samples);
  const std::vector<int> rows = SampleRows(static_cast<int>(cells.size()), samples);
  for (size_t c = 0; c < header.size(); ++c)
    if (text[c])
      for (int r : rows) add_text(label + "|" + header[c] + "|row " + std::to_string(r), cells[r][c]);
}

void Digest::add_matrix(const std::string& label, const std::vector<std::string>& columns, const brvean::Matrix& m,
                        int samples) {
  std::string names;
  for (const auto& c : columns) names += (names.empty() ? "" : ",") + c;
  add_text(label + "|columns", names);
  add_text(label + "|rows", std::to_string(m.rows()));
  const std::vector<int> rows = SampleRows(static_cast<int>(m.rows()), samples);
  for (int c = 0; c < m.cols(); ++c) {
    double scale = 0;
    for (int r = 0; r < m.rows(); ++r)
      if (std::isfinite(m(r, c))) scale = std::max(scale, std::abs(m(r, c)));
    for (int r : rows) {
      DigestEntry e;
      e.key = label + "|" + (c < static_cast<int>(columns.size()) ? columns[c] : std::to_string(c)) + "|row " +
              std::to_string(r);
      e.value = m(r, c);
      e.tolerance = scale < kZeroColumn ? kZeroColumnTolerance : kCsvTolerance * scale;
      entries_.push_back(e);
    }
  }
}

void Digest::add_yaml(const std::string& path, const std::string& label, const std::vector<std::string>& skip) {
  YAML::Node root;
  try {
    root = YAML::Load(Slurp(path));
  } catch (const YAML::Exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
    return;
  }
  WalkYaml(root, label, skip, &entries_);
}

void Digest::add_number(const std::string& key, double value, double relative_tolerance) {
  DigestEntry e;
  e.key = key;
  e.value = value;
  e.tolerance = std::isfinite(value) ? relative_tolerance * std::abs(value) : 0.0;
  entries_.push_back(e);
}

void Digest::add_number_within(const std::string& key, double value, double absolute_tolerance) {
  DigestEntry e;
  e.key = key;
  e.value = value;
  e.tolerance = absolute_tolerance;
  entries_.push_back(e);
}

void Digest::add_text(const std::string& key, const std::string& text) {
  DigestEntry e;
  e.key = key;
  e.numeric = false;
  e.text = text;
  entries_.push_back(e);
}

std::string Digest::serialize() const {
  std::string s =
      "# brvean golden digest (tests/golden_digest.h): key, value, tolerance.\n"
      "# Refresh with tools/scripts/refresh_golden.sh when a change is meant to move numbers.\n";
  for (const DigestEntry& e : entries_) {
    std::string text = e.text;
    for (char& ch : text)
      if (ch == '\n' || ch == '\t') ch = ' ';
    s += e.key + "\t" + (e.numeric ? Number(e.value) + "\t" + Tolerance(e.tolerance) : "text\t" + text) + "\n";
  }
  return s;
}

Digest Digest::parse(const std::string& text) {
  Digest d;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t a = line.find('\t'), b = line.find('\t', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    DigestEntry e;
    e.key = line.substr(0, a);
    const std::string first = line.substr(a + 1, b - a - 1), second = line.substr(b + 1);
    if (first == "text") {
      e.numeric = false;
      e.text = second;
    } else {
      ParseNumber(first, &e.value);
      ParseNumber(second, &e.tolerance);
    }
    d.entries_.push_back(e);
  }
  return d;
}

std::vector<std::string> CompareDigests(const Digest& golden, const Digest& fresh, int limit) {
  std::vector<std::string> diffs;
  int more = 0;
  auto report = [&](const std::string& line) {
    if (static_cast<int>(diffs.size()) < limit)
      diffs.push_back(line);
    else
      ++more;
  };
  std::map<std::string, const DigestEntry*> now;
  for (const DigestEntry& e : fresh.entries()) now[e.key] = &e;
  std::map<std::string, bool> seen;
  for (const DigestEntry& g : golden.entries()) {
    seen[g.key] = true;
    const auto it = now.find(g.key);
    if (it == now.end()) {
      report(g.key + ": missing from the fresh outputs");
      continue;
    }
    const DigestEntry& f = *it->second;
    if (!g.numeric || !f.numeric) {
      const std::string gt = g.numeric ? Number(g.value) : g.text, ft = f.numeric ? Number(f.value) : f.text;
      if (gt != ft) report(g.key + ": '" + ft + "', golden '" + gt + "'");
      continue;
    }
    const bool both_nan = std::isnan(g.value) && std::isnan(f.value);
    if (both_nan) continue;
    const double diff = std::abs(f.value - g.value);
    if (!(diff <= g.tolerance))
      report(g.key + ": " + Number(f.value) + ", golden " + Number(g.value) + " (difference " + Number(diff) +
             ", tolerance " + Number(g.tolerance) + ")");
  }
  for (const DigestEntry& f : fresh.entries())
    if (!seen.count(f.key)) report(f.key + ": new, not in the golden digest");
  if (more > 0) diffs.push_back("... and " + std::to_string(more) + " more differences");
  return diffs;
}

void CheckGolden(const std::string& name, const Digest& fresh) {
  const std::string path = std::string(BRVEAN_SOURCE_DIR) + "/tests/golden/" + name + ".digest";
  const char* refresh = std::getenv("BRVEAN_GOLDEN_REFRESH");
  if (refresh && std::string(refresh) == "1") {
    std::ofstream(path, std::ios::binary) << fresh.serialize();
    std::printf("golden: wrote %s (%zu entries)\n", path.c_str(), fresh.entries().size());
    return;
  }
  const std::string stored = Slurp(path);
  ASSERT_FALSE(stored.empty()) << "no golden digest " << path
                               << " (make it with tools/scripts/refresh_golden.sh)";
  const Digest golden = Digest::parse(stored);
  const std::vector<std::string> diffs = CompareDigests(golden, fresh);
  // BRVEAN_GOLDEN_REPORT=1: how far from the golden values the fresh ones
  // are (0: bit-identical), as a fraction of the tolerance.
  const char* report = std::getenv("BRVEAN_GOLDEN_REPORT");
  if (report && std::string(report) == "1") {
    std::map<std::string, double> now;
    for (const DigestEntry& e : fresh.entries())
      if (e.numeric) now[e.key] = e.value;
    double worst = 0, worst_diff = 0;
    std::string worst_key;
    int moved = 0;
    for (const DigestEntry& g : golden.entries()) {
      const auto it = now.find(g.key);
      if (!g.numeric || it == now.end() || (std::isnan(g.value) && std::isnan(it->second))) continue;
      const double diff = std::abs(it->second - g.value);
      moved += diff > 0;
      const double ratio = g.tolerance > 0 ? diff / g.tolerance : (diff > 0 ? INFINITY : 0.0);
      if (ratio > worst) worst = ratio, worst_key = g.key, worst_diff = diff;
    }
    std::printf("golden report %s: %d values moved, largest %.3g of its tolerance (%s, by %.3g)\n", name.c_str(),
                moved, worst, worst_key.c_str(), worst_diff);
  }
  std::string all;
  for (const auto& d : diffs) all += "\n  " + d;
  EXPECT_TRUE(diffs.empty()) << name << ": the outputs moved from the golden digest" << all
                             << "\n(if the change is meant to move them: tools/scripts/refresh_golden.sh, and say "
                                "why in the commit message)";
}

}  // namespace brvean_test
