// The config layer's YAML reading toolkit, shared by the section readers
// (bridge, vehicles, road, analysis, outputs, calibration, identification):
// typed access to one mapping with unknown/duplicate-key detection, value
// ranges with unit hints, and one error format, "FILE:LINE: KEY: what is
// wrong" (or "FILE (--set): KEY: ..." for values given on the command line).
// Internal to tools/config.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace brvean {

// "%g" with six digits, for messages.
std::string FormatNumber(double v);
std::string Join(const std::string& path, const std::string& key);

// Everything a reader needs to say where a problem is.
struct Context {
  const std::string* file;
  const std::map<std::string, std::string>* overridden;
  // Paths whose values came from another file (an included vehicle file):
  // path -> file; a message about the path or anything inside it names it.
  const std::map<std::string, std::string>* origins = nullptr;
};

[[noreturn]] void Fail(const Context& ctx, const YAML::Node& node, const std::string& path, const std::string& what);

// A value range with a message; `lo`/`hi` may be open or closed.
struct Range {
  double lo = -INFINITY, hi = INFINITY;
  bool lo_open = false, hi_open = false;
  std::string hint;  // appended to out-of-range messages (units, typical value)
};
Range Positive(std::string hint = "");
Range Between(double lo, double hi, std::string hint = "");

double ToNumber(const Context& ctx, const YAML::Node& node, const std::string& path, const Range& range);
int ToInteger(const Context& ctx, const YAML::Node& node, const std::string& path, int lo, int hi);
std::string ToString(const Context& ctx, const YAML::Node& node, const std::string& path);
bool ToBool(const Context& ctx, const YAML::Node& node, const std::string& path);

// Reads one YAML mapping: rejects unknown and duplicate keys on construction
// and offers typed accessors for the known ones.
class MapReader {
 public:
  MapReader(const Context& ctx, const YAML::Node& node, std::string path, std::vector<std::string> allowed);

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) const { return node_[key]; }
  std::string path(const std::string& key) const { return Join(path_, key); }
  const YAML::Node& node() const { return node_; }
  const Context& ctx() const { return ctx_; }

  YAML::Node require(const std::string& key) const;
  double number(const std::string& key, const Range& r) const;
  double number(const std::string& key, const Range& r, double fallback) const;
  std::optional<double> optional_number(const std::string& key, const Range& r) const;
  int integer(const std::string& key, int lo, int hi, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::string choice(const std::string& key, const std::vector<std::string>& options,
                     const std::string& fallback = "") const;
  // A scalar (applies to all `count` items) or a list of exactly `count`.
  std::vector<double> per_item(const std::string& key, size_t count, const Range& r, const std::string& item) const;
  std::vector<double> per_item(const std::string& key, size_t count, const Range& r, const std::string& item,
                               double fallback) const;
  std::vector<double> list(const std::string& key, const Range& r) const;
  MapReader map(const std::string& key, std::vector<std::string> allowed) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const Context& ctx_;
  YAML::Node node_;
  std::string path_;
};

// Refuses the keys of `node` that are not in `allowed` with the message
// `what` (e.g. "not used by vehicle model sprung_mass"), and a "did you
// mean" guess if `guess`.
void RefuseKeysOutside(const Context& ctx, const YAML::Node& node, const std::string& path,
                       const std::vector<std::string>& allowed, const std::string& what, bool guess);

// Closest candidate by edit distance, or "" if none is close.
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace brvean
