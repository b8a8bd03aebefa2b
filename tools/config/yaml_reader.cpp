// The config layer's YAML reading toolkit. See yaml_reader.h.
#include "config/yaml_reader.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "brvean/errors.h"

namespace brvean {
namespace {

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  return best_d <= limit ? best : "";
}

void Fail(const Context& ctx, const YAML::Node& node, const std::string& path, const std::string& what) {
  std::ostringstream s;
  // The file the value was written in: the longest origin that is the path
  // or contains it.
  const std::string* file = ctx.file;
  size_t best = 0;
  if (ctx.origins)
    for (const auto& [prefix, origin] : *ctx.origins)
      if (prefix.size() > best && path.compare(0, prefix.size(), prefix) == 0 &&
          (path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[')) {
        best = prefix.size();
        file = &origin;
      }
  s << *file;
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  // The value itself or an item/key inside a value given on top of the file.
  auto set_by = ctx.overridden->find(path);
  for (auto it = ctx.overridden->begin(); set_by == ctx.overridden->end() && it != ctx.overridden->end(); ++it)
    if (path.size() > it->first.size() && path.compare(0, it->first.size(), it->first) == 0 &&
        (path[it->first.size()] == '[' || path[it->first.size()] == '.'))
      set_by = it;
  if (set_by == ctx.overridden->end() && mark.line >= 0)
    s << ":" << mark.line + 1;
  else if (set_by != ctx.overridden->end())
    s << " (" << set_by->second << ")";
  s << ": " << path << ": " << what;
  throw InputError(s.str());
}

Range Positive(std::string hint) { return {0.0, INFINITY, true, false, std::move(hint)}; }
Range Between(double lo, double hi, std::string hint) { return {lo, hi, false, false, std::move(hint)}; }

double ToNumber(const Context& ctx, const YAML::Node& node, const std::string& path, const Range& range) {
  if (!node.IsScalar()) Fail(ctx, node, path, "expected a number");
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(ctx, node, path, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) Fail(ctx, node, path, "must be a finite number, got " + node.Scalar());
  const bool below = range.lo_open ? v <= range.lo : v < range.lo;
  const bool above = range.hi_open ? v >= range.hi : v > range.hi;
  if (below || above) {
    std::string what;
    if (range.lo == 0.0 && range.lo_open && range.hi == INFINITY)
      what = "must be positive";
    else if (range.lo == 0.0 && range.hi == INFINITY)
      what = "must not be negative";
    else
      what = std::string("must be in ") + (range.lo_open ? "(" : "[") + FormatNumber(range.lo) + ", " +
             FormatNumber(range.hi) + (range.hi_open ? ")" : "]");
    what += " (got " + FormatNumber(v) + ")";
    if (!range.hint.empty()) what += "; " + range.hint;
    Fail(ctx, node, path, what);
  }
  return v;
}

int ToInteger(const Context& ctx, const YAML::Node& node, const std::string& path, int lo, int hi) {
  const double v = ToNumber(ctx, node, path, Between(lo, hi));
  if (v != std::floor(v)) Fail(ctx, node, path, "must be a whole number (got " + node.Scalar() + ")");
  return static_cast<int>(v);
}

std::string ToString(const Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) Fail(ctx, node, path, "expected a text value");
  return node.Scalar();
}

bool ToBool(const Context& ctx, const YAML::Node& node, const std::string& path) {
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(ctx, node, path, "expected true or false");
  }
}

MapReader::MapReader(const Context& ctx, const YAML::Node& node, std::string path, std::vector<std::string> allowed)
    : ctx_(ctx), node_(node), path_(std::move(path)) {
  if (!node.IsMap()) Fail(ctx, node, path_.empty() ? "(top level)" : path_, "expected a mapping of keys");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) Fail(ctx, kv.first, Join(path_, key), "duplicate key");
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string what = "unknown key";
      const std::string guess = ClosestMatch(key, allowed);
      if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
      Fail(ctx, kv.first, Join(path_, key), what);
    }
  }
}

YAML::Node MapReader::require(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (!n) Fail(ctx_, node_, path(key), "required key is missing");
  if (n.IsNull()) Fail(ctx_, n, path(key), "has no value (null): give a value, or leave the key out for its default");
  return n;
}

double MapReader::number(const std::string& key, const Range& r) const {
  return ToNumber(ctx_, require(key), path(key), r);
}

double MapReader::number(const std::string& key, const Range& r, double fallback) const {
  return has(key) ? number(key, r) : fallback;
}

std::optional<double> MapReader::optional_number(const std::string& key, const Range& r) const {
  if (!has(key)) return std::nullopt;
  return number(key, r);
}

int MapReader::integer(const std::string& key, int lo, int hi, int fallback) const {
  return has(key) ? ToInteger(ctx_, node_[key], path(key), lo, hi) : fallback;
}

bool MapReader::boolean(const std::string& key, bool fallback) const {
  return has(key) ? ToBool(ctx_, node_[key], path(key)) : fallback;
}

std::string MapReader::text(const std::string& key) const { return ToString(ctx_, require(key), path(key)); }

std::string MapReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string MapReader::choice(const std::string& key, const std::vector<std::string>& options,
                              const std::string& fallback) const {
  if (!has(key) && !fallback.empty()) return fallback;
  const std::string v = text(key);
  if (std::find(options.begin(), options.end(), v) == options.end()) {
    std::string list;
    for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
    std::string what = "'" + v + "' is not one of " + list;
    const std::string guess = ClosestMatch(v, options);
    if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
    Fail(ctx_, node_[key], path(key), what);
  }
  return v;
}

std::vector<double> MapReader::per_item(const std::string& key, size_t count, const Range& r,
                                        const std::string& item) const {
  const YAML::Node n = require(key);
  if (n.IsScalar()) return std::vector<double>(count, ToNumber(ctx_, n, path(key), r));
  if (!n.IsSequence()) Fail(ctx_, n, path(key), "expected a number or a list of numbers");
  if (n.size() != count)
    Fail(ctx_, n, path(key),
         "expected " + std::to_string(count) + " values (one per " + item + "), got " + std::to_string(n.size()));
  std::vector<double> v;
  for (size_t k = 0; k < count; ++k) v.push_back(ToNumber(ctx_, n[k], path(key) + "[" + std::to_string(k) + "]", r));
  return v;
}

std::vector<double> MapReader::per_item(const std::string& key, size_t count, const Range& r, const std::string& item,
                                        double fallback) const {
  return has(key) ? per_item(key, count, r, item) : std::vector<double>(count, fallback);
}

std::vector<double> MapReader::list(const std::string& key, const Range& r) const {
  const YAML::Node n = require(key);
  if (n.IsScalar()) return {ToNumber(ctx_, n, path(key), r)};
  if (!n.IsSequence() || n.size() == 0) Fail(ctx_, n, path(key), "expected a list of numbers");
  std::vector<double> v;
  for (size_t k = 0; k < n.size(); ++k) v.push_back(ToNumber(ctx_, n[k], path(key) + "[" + std::to_string(k) + "]", r));
  return v;
}

MapReader MapReader::map(const std::string& key, std::vector<std::string> allowed) const {
  return MapReader(ctx_, require(key), path(key), std::move(allowed));
}

void MapReader::fail(const std::string& key, const std::string& what) const {
  Fail(ctx_, has(key) ? node_[key] : node_, path(key), what);
}

void RefuseKeysOutside(const Context& ctx, const YAML::Node& node, const std::string& path,
                       const std::vector<std::string>& allowed, const std::string& what, bool guess) {
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string message = what;
    const std::string g = guess ? ClosestMatch(key, allowed) : "";
    if (!g.empty()) message += " (did you mean '" + g + "'?)";
    Fail(ctx, kv.first, Join(path, key), message);
  }
}

}  // namespace brvean
