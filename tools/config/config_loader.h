// The config layer: the only code that reads YAML. It loads a config file,
// applies `--set PATH=VALUE` overrides, and maps the tree onto the plain
// structs of brvean/config.h, validating every key in one place. Any problem
// is an InputError whose message is one line: "FILE:LINE: KEY: what is wrong".
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "brvean/config.h"

namespace brvean {

// A parsed YAML config and where it came from. The tree is kept so that
// commands can write an updated, complete config (calibrated.yaml).
struct ConfigDocument {
  std::string file;
  std::string directory;  // for resolving relative paths inside the config
  YAML::Node root;
  // Paths whose value was set on top of the file, and by what ("--set",
  // "--vary", "calibration bound"): messages name that instead of a line.
  std::map<std::string, std::string> overridden;
  // false: keys naming files (road profile, measured record) are refused
  // instead of read; the fuzz harness uses this to stay off the filesystem.
  bool read_files = true;
  // Values that came from an included vehicle file (vehicles[i].include):
  // their path ("vehicles[0].tractor.axle_mass") -> that file, so messages
  // name the file and line they were written in.
  std::map<std::string, std::string> origins;
};

ConfigDocument LoadConfigDocument(const std::string& file);
// `vehicles[i].include: FILE` entries replaced by the file's keys with the
// entry's own on top, maps merged key by key (a `tractor: {speed...}` in the
// entry changes those keys of the file's tractor, not the whole map); the
// file's values keep their file and line for messages (`origins`).
// LoadConfigDocument does it; for documents made from strings, with
// `directory` set for relative paths.
void ExpandVehicleIncludes(ConfigDocument* doc);
ConfigDocument ConfigDocumentFromString(const std::string& text, const std::string& name);

// Applies one "PATH=VALUE" override, e.g. "vehicles[0].speed=20" or
// "bridge.girders.y[2]=4.5". A list target is replaced by the single value
// (which then applies to every axle/girder). Throws InputError.
void ApplyOverride(ConfigDocument* doc, const std::string& assignment, const std::string& source = "--set");

// Validates and converts. Throws InputError.
Config ParseConfig(const ConfigDocument& doc);

// Convenience: load, apply overrides in order, parse.
Config LoadConfig(const std::string& file, const std::vector<std::string>& overrides);

// Path segments of "a.b[2].c": {"a"}, {"b", 2}, {"c"}.
struct PathSegment {
  std::string key;
  int index = -1;  // -1: no index
};
std::vector<PathSegment> ParseConfigPath(const std::string& path);

// Closest candidate by edit distance, or "" if none is close.
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace brvean
