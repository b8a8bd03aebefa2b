// Loading, overriding and parsing a config document. See config_loader.h;
// each section is read by its own file (sections.h).
#include "config/config_loader.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "brvean/errors.h"
#include "brvean/validation.h"
#include "config/sections.h"
#include "io/csv_table.h"

namespace brvean {

// Here rather than beside the calibration section's parser: the key check
// of the other commands needs it, and that parser needs the inverse layer.
const std::vector<std::string>& CalibrationKeys() {
  static const std::vector<std::string> keys = {
      "measured",        "time_shift",    "parameters",           "loss",
      "max_iterations",  "threads",       "discretization_check", "profile_jacobian",
      "bridge_jacobian", "channel_gains", "channel_offsets",      "channel_gain_std"};
  return keys;
}

const std::vector<std::string>& IdentificationKeys() {
  static const std::vector<std::string> keys = {
      "measured", "method",          "regularization",           "rate_hz",
      "estimate", "influence_lines", "influence_line_intervals", "discretization_check"};
  return keys;
}

namespace {

// Sections that other commands read; here only their keys are checked.
void CheckKeysOnly(const MapReader& top) {
  if (top.has("calibration")) top.map("calibration", CalibrationKeys());
  if (top.has("identification")) top.map("identification", IdentificationKeys());
}

// YAML is UTF-8 text: the line and byte of the first invalid sequence (a
// Latin-1 accent, say), or 0 if the text is valid.
int InvalidUtf8Line(const std::string& text, unsigned char* byte) {
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    const int extra = c < 0x80           ? 0
                      : (c >> 5) == 0x6  ? 1
                      : (c >> 4) == 0xE  ? 2
                      : (c >> 3) == 0x1E ? 3
                                         : -1;
    bool ok = extra >= 0 && i + extra < text.size() && !(c == 0xC0 || c == 0xC1 || c > 0xF4);
    for (int k = 1; ok && k <= extra; ++k)
      ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (!ok) {
      *byte = c;
      return line;
    }
    i += extra + 1;
  }
  return 0;
}

// The line (1-based) where a second YAML document begins, or 0: a start
// marker '---' after the first document has begun (content or its own
// '---'), or content after an end marker '...'. Markers count at column 0
// only, where YAML 1.2 reads them as markers even inside a block scalar.
// A scan of the text rather than YAML::LoadAll, which in yaml-cpp 0.7 never
// returns on some malformed inputs (found by fuzz_config: an endless stream
// of empty documents) where YAML::Load does.
int SecondDocumentLine(const std::string& text) {
  bool begun = false, ended = false;
  int line = 0;
  for (size_t at = 0; at <= text.size();) {
    size_t eol = text.find('\n', at);
    if (eol == std::string::npos) eol = text.size();
    std::string l = text.substr(at, eol - at);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    ++line;
    at = eol + 1;
    auto marker = [&](const char* m) {
      return l.compare(0, 3, m) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t');
    };
    const size_t first = l.find_first_not_of(" \t");
    const bool content =
        first != std::string::npos && l[first] != '#' && !(first == 0 && l[0] == '%');
    if (marker("---")) {
      if (begun || ended) return line;
      begun = true;
    } else if (marker("...")) {
      ended = true;
    } else if (content) {
      if (ended) return line;
      begun = true;
    }
  }
  return 0;
}

YAML::Node Parse(const std::string& text, const std::string& name) {
  unsigned char byte = 0;
  if (const int line = InvalidUtf8Line(text, &byte)) {
    char what[160];
    std::snprintf(what, sizeof what,
                  ":%d: not UTF-8 text (byte 0x%02X); a config is UTF-8 (save it as UTF-8)", line,
                  byte);
    throw InputError(name + what);
  }
  try {
    const YAML::Node root = YAML::Load(text);
    if (const int line = SecondDocumentLine(text)) {
      std::ostringstream s;
      s << name << ":" << line
        << ": a second YAML document (after '---' or '...'): a config is one document";
      throw InputError(s.str());
    }
    return root;
  } catch (const YAML::ParserException& e) {
    std::ostringstream s;
    s << name << ":" << e.mark.line + 1 << ": YAML syntax error: " << e.msg;
    throw InputError(s.str());
  }
}

// The YAML key of a struct path from the library's validation: the struct
// fields that a config writes differently.
std::string YamlPathOf(const Config& c, const std::string& path) {
  static const std::vector<std::pair<std::string, std::string>> kRenamed = {
      {"bridge.mesh_longitudinal", "bridge.mesh.longitudinal"},
      {"bridge.mesh_transverse", "bridge.mesh.transverse"},
      {"analysis.newmark_beta", "analysis.newmark.beta"},
      {"analysis.newmark_gamma", "analysis.newmark.gamma"},
      {"analysis.coupling_tolerance", "analysis.coupling.tolerance"},
      {"analysis.coupling_max_iterations", "analysis.coupling.max_iterations"},
      {"road.roughness.profile_x", "road.roughness.x"},
      {"road.roughness.profile_elevation", "road.roughness.elevation"},
      {"road.roughness.iso_class", "road.roughness.class"},
  };
  for (const auto& [from, to] : kRenamed)
    if (path.rfind(from, 0) == 0) return to + path.substr(from.size());
  if (path.rfind("vehicles[", 0) == 0) {
    const size_t close = path.find(']'), dot = path.find('.', close);
    const size_t v = std::stoul(path.substr(9, close - 9));
    if (dot != std::string::npos && v < c.vehicles.size())
      return path.substr(0, dot + 1) + VehicleYamlField(c.vehicles[v], path.substr(dot + 1));
  }
  return path;
}

// The node at `path`, or at the nearest enclosing key that exists (a list
// given as one value, a key left at its default).
YAML::Node NearestNode(const YAML::Node& root, std::string path) {
  for (;;) {
    const YAML::Node n = NodeAt(root, path);
    if (n) return n;
    const size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) return root;
    path = path.substr(0, cut);
  }
}

}  // namespace

const std::vector<std::string>& TopLevelKeys() {
  static const std::vector<std::string> kKeys = {
      "title",   "bridge",      "vehicles",       "road", "analysis",
      "outputs", "calibration", "identification", "wim",  "plan"};
  return kKeys;
}

YAML::Node NodeAt(const YAML::Node& root, const std::string& path) {
  YAML::Node cur;  // walked with const lookups only: no keys are created
  cur.reset(root);
  for (const PathSegment& s : ParseConfigPath(path)) {
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = static_cast<const YAML::Node&>(cur)[s.key];
    if (!child) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next;
    next.reset(child);
    if (s.index >= 0) {
      if (!next.IsSequence() || s.index >= static_cast<int>(next.size()))
        return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node item = static_cast<const YAML::Node&>(next)[s.index];
      next.reset(item);
    }
    cur.reset(next);
  }
  return cur;
}

std::string Number17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double NumericValueAt(const ConfigDocument& doc, const std::string& path) {
  YAML::Node n = NodeAt(doc.root, path);
  if (n && n.IsSequence() && n.size() > 0) {
    const YAML::Node first = static_cast<const YAML::Node&>(n)[0];
    n.reset(first);
  }
  if (!n || !n.IsScalar())
    throw InputError("path '" + path + "' names no numeric value in " + doc.file);
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError("path '" + path + "' names '" + n.Scalar() + "', not a number, in " +
                     doc.file);
  }
}

ConfigDocument ConfigDocumentFromString(const std::string& text, const std::string& name) {
  ConfigDocument doc;
  doc.file = name;
  doc.directory = std::filesystem::path(name).parent_path().string();
  doc.root = Parse(text, name);
  if (!doc.root.IsMap()) throw InputError(name + ": a config must be a YAML mapping (key: value)");
  return doc;
}

namespace {
// A config file's text (size-capped, not empty).
std::string ReadConfigText(const std::string& file, const std::string& what) {
  const std::string problem = InputFileProblem(file);
  if (!problem.empty()) throw InputError(file + ": " + what + " " + problem);
  // A config is a few kB; a cap keeps a wrong file (a record, an image, a
  // generated list of millions of values) from exhausting memory in the parser.
  constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxConfigBytes)
    throw InputError(file + ": " + what + " of " + std::to_string(size >> 20) +
                     " MB (more than 16 MB): not a config");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open " + what + ": " + std::strerror(errno));
  std::string text(static_cast<size_t>(std::min<std::uintmax_t>(size, kMaxConfigBytes)), '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(file + ": " + what + " is empty");
  return text;
}

}  // namespace

namespace {
// The included map's keys into `into` (the entry's, which win): a key the
// entry lacks is taken whole, its nodes with their marks (the key node too:
// "unknown key" names its line), and recorded as from `file`; a map both have is
// merged key by key; otherwise the entry's value stays.
void MergeIncluded(const YAML::Node& included, const std::string& path, const std::string& file,
                   YAML::Node* into, std::map<std::string, std::string>* origins) {
  for (const auto& kv : included) {
    if (!kv.first.IsScalar()) continue;  // the section reader refuses it by its own rules
    const std::string key = kv.first.Scalar(), child = path + "." + key;
    const YAML::Node mine = static_cast<const YAML::Node&>(*into)[key];
    if (!mine) {
      into->force_insert(kv.first, kv.second);  // the nodes themselves: their marks stay
      (*origins)[child] = file;
    } else if (mine.IsMap() && kv.second.IsMap()) {
      YAML::Node m = (*into)[key];
      MergeIncluded(kv.second, child, file, &m, origins);
    }
  }
}
}  // namespace

// `vehicles[i].include: FILE` (e.g. one of configs/vehicles/): the file's
// keys, then the entry's own on top (speed, lane, ...: the entry wins). The
// path is relative to the config; an included file includes nothing.
void ExpandVehicleIncludes(ConfigDocument* doc) {
  YAML::Node vehicles = doc->root["vehicles"];
  if (!vehicles || !vehicles.IsSequence()) return;
  for (size_t i = 0; i < vehicles.size(); ++i) {
    YAML::Node entry = vehicles[i];
    if (!entry.IsMap() || !entry["include"]) continue;
    const std::string where = doc->file + ": vehicles[" + std::to_string(i) + "].include";
    const YAML::Node name = entry["include"];
    if (!name.IsScalar()) throw InputError(where + ": expected a file name");
    std::filesystem::path p(name.as<std::string>());
    if (p.is_relative()) p = std::filesystem::path(doc->directory) / p;
    if (!doc->read_files) throw InputError(where + ": reading files is disabled for this document");
    std::string text;
    try {
      text = ReadConfigText(p.string(), "vehicle file");
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    const YAML::Node included = Parse(text, p.string());
    if (!included.IsMap())
      throw InputError(p.string() + ": a vehicle file must be a YAML mapping (key: value)");
    if (included["include"])
      throw InputError(p.string() + ": include: a vehicle file cannot include another");
    // The entry (its own marks: messages about it name its line), without
    // `include`, then the file's keys that it does not set, maps merged.
    // Nodes are moved, not cloned: YAML::Clone drops their marks (lines).
    YAML::Node merged(YAML::NodeType::Map);
    for (const auto& kv : entry)
      if (!kv.first.IsScalar() || kv.first.Scalar() != "include")
        merged.force_insert(kv.first, kv.second);
    MergeIncluded(included, "vehicles[" + std::to_string(i) + "]", p.string(), &merged,
                  &doc->origins);
    vehicles[i] = merged;
  }
}
ConfigDocument LoadConfigDocument(const std::string& file) {
  ConfigDocument doc = ConfigDocumentFromString(ReadConfigText(file, "config file"), file);
  ExpandVehicleIncludes(&doc);
  return doc;
}

std::vector<PathSegment> ParseConfigPath(const std::string& path) {
  std::vector<PathSegment> segments;
  size_t pos = 0;
  while (pos < path.size()) {
    size_t end = path.find_first_of(".[", pos);
    PathSegment s;
    s.key = path.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (s.key.empty()) throw InputError("path '" + path + "': empty key");
    pos = end;
    if (pos != std::string::npos && path[pos] == '[') {
      const size_t close = path.find(']', pos);
      if (close == std::string::npos) throw InputError("path '" + path + "': missing ']'");
      const std::string idx = path.substr(pos + 1, close - pos - 1);
      if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || idx.size() > 6)
        throw InputError("path '" + path + "': index must be a whole number below 1000000");
      s.index = std::stoi(idx);
      pos = close + 1;
    }
    segments.push_back(s);
    if (pos == std::string::npos || pos >= path.size()) break;
    if (path[pos] != '.') throw InputError("path '" + path + "': expected '.' after ']'");
    ++pos;
    if (pos >= path.size()) throw InputError("path '" + path + "': ends with '.'");
  }
  if (segments.empty()) throw InputError("empty path");
  return segments;
}

namespace {

// The documented sections and maps a config may leave out, which --set may
// create to reach a key inside them (the parser still judges every key):
// e.g. identification.regularization.prior=vehicle on a config without
// regularization. A misspelt map stays "does not exist".
bool IsOptionalSection(const std::string& path) {
  static const std::vector<std::string> sections = {"road",
                                                    "analysis",
                                                    "outputs",
                                                    "identification",
                                                    "calibration",
                                                    "wim",
                                                    "road.roughness",
                                                    "bridge.bearings",
                                                    "bridge.mesh",
                                                    "bridge.damping",
                                                    "identification.regularization",
                                                    "identification.measured",
                                                    "calibration.measured",
                                                    "calibration.loss",
                                                    "calibration.time_shift"};
  return std::find(sections.begin(), sections.end(), path) != sections.end();
}

// `vehicles[i].include=FILE` on top of a loaded document: the keys the
// entry took from its previous file (its origins) are dropped, so the new
// file's keys come in under the entry's own (speed, lane, ...), as if the
// config had named it.
template <class Missing>
void ReincludeVehicle(ConfigDocument* doc, int i, const std::string& file, Missing missing) {
  YAML::Node vehicles = doc->root["vehicles"];
  if (!vehicles.IsSequence() || i >= static_cast<int>(vehicles.size()) || !vehicles[i].IsMap())
    throw missing();
  YAML::Node entry = vehicles[i];
  const std::string prefix = "vehicles[" + std::to_string(i) + "].";
  for (auto it = doc->origins.begin(); it != doc->origins.end();) {
    if (it->first.compare(0, prefix.size(), prefix) != 0) {
      ++it;
      continue;
    }
    // The origin's keys below the entry: maps all the way (MergeIncluded
    // recurses into maps only).
    std::vector<std::string> keys;
    std::stringstream rest(it->first.substr(prefix.size()));
    for (std::string k; std::getline(rest, k, '.');) keys.push_back(k);
    YAML::Node node = entry;
    for (size_t k = 0; k + 1 < keys.size() && node.IsMap(); ++k)
      node.reset(
          static_cast<const YAML::Node&>(node)[keys[k]]);  // const: a missing key is not created
    if (node.IsMap()) node.remove(keys.back());
    it = doc->origins.erase(it);
  }
  entry["include"] = file;
  ExpandVehicleIncludes(doc);
}

}  // namespace

void ApplyOverride(ConfigDocument* doc, const std::string& assignment, const std::string& source) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size())
    throw InputError(source + " '" + assignment +
                     "': expected PATH=VALUE, e.g. vehicles[0].speed=20");
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  doc->overridden[path] = source;
  std::vector<PathSegment> segments;
  try {
    segments = ParseConfigPath(path);
  } catch (const InputError& e) {
    throw InputError(source + " " + assignment + ": " + e.what());
  }
  auto missing = [&](const std::string& where) {
    return InputError(source + " " + path + ": '" + where + "' does not exist in " + doc->file);
  };
  // A value in brackets is a flow list (identification.estimate=[speed,spacing]).
  auto as_node = [&]() -> YAML::Node {
    if (value.front() != '[') return YAML::Node(value);
    try {
      return YAML::Load(value);
    } catch (const YAML::Exception&) {
      throw InputError(source + " " + path + ": '" + value + "' is not a valid list");
    }
  };
  if (segments.size() == 2 && segments[0].key == "vehicles" && segments[0].index >= 0 &&
      segments[1].index < 0 && segments[1].key == "include") {
    ReincludeVehicle(doc, segments[0].index, value, [&] { return missing(path); });
    return;
  }
  YAML::Node node = doc->root;
  std::string walked;
  for (size_t k = 0; k < segments.size(); ++k) {
    const PathSegment& s = segments[k];
    const bool last_key = k + 1 == segments.size() && s.index < 0;
    walked = Join(walked, s.key);
    if (!node.IsMap()) throw missing(walked);
    if (!node[s.key]) {
      if (!last_key && s.index < 0 && IsOptionalSection(walked)) {
        node[s.key] =
            YAML::Node(YAML::NodeType::Map);  // a documented section the config leaves out
      } else {
        if (!last_key) throw missing(walked);
        node[s.key] = as_node();  // a new leaf: the parser decides whether the key is valid
        return;
      }
    }
    YAML::Node child = node[s.key];
    if (s.index >= 0) {
      walked += "[" + std::to_string(s.index) + "]";
      if (!child.IsSequence() || s.index >= static_cast<int>(child.size())) throw missing(walked);
      child.reset(child[s.index]);  // rebind; operator= would overwrite the tree (yaml-cpp)
    }
    node.reset(child);
  }
  if (node.IsMap())
    throw InputError(source + " " + path + ": names a section, not a value; give a key inside it");
  node = as_node();  // a list set to a scalar becomes one value for all items
}

Config ParseConfig(const ConfigDocument& doc) {
  const Context ctx{&doc.file, &doc.overridden, &doc.origins};
  const MapReader top(ctx, doc.root, "", TopLevelKeys());
  Config c;
  c.source_file = doc.file;
  c.title = top.text("title", "");
  ParseBridge(top, &c.bridge);
  if (top.has("vehicles")) {
    const YAML::Node list = top.get("vehicles");
    if (!list.IsSequence() || list.size() == 0)
      top.fail("vehicles", "expected a list of vehicles (each '- model: ...')");
    for (size_t k = 0; k < list.size(); ++k) {
      VehicleConfig v;
      ParseVehicle(ctx, list[k], "vehicles[" + std::to_string(k) + "]", c.bridge, &v);
      c.vehicles.push_back(v);
    }
  }
  ParseRoad(top, doc.directory, doc.read_files, &c.road);
  ParseAnalysis(top, &c.analysis);
  ParseOutputs(top, c.bridge, &c.outputs);
  CheckKeysOnly(top);
  // The library's own checks of the structs (validation.h), reported at the
  // YAML key they come from.
  const std::vector<ConfigProblem> problems = ConfigProblems(c);
  if (!problems.empty()) {
    const std::string path = YamlPathOf(c, problems.front().path);
    Fail(ctx, NearestNode(doc.root, path), path, problems.front().message);
  }
  return c;
}

Config LoadConfig(const std::string& file, const std::vector<std::string>& overrides) {
  ConfigDocument doc = LoadConfigDocument(file);
  for (const auto& o : overrides) ApplyOverride(&doc, o);
  return ParseConfig(doc);
}

}  // namespace brvean
