// The section readers of a config, one file each (bridge_section.cpp,
// vehicle_section.cpp, road_section.cpp, analysis_section.cpp,
// outputs_section.cpp, measured_section.cpp): YAML to the plain structs of
// brvean/config.h. Internal to tools/config; ParseConfig (config_loader.h)
// composes them.
#pragma once

#include <string>
#include <vector>

#include "brvean/calibration.h"
#include "brvean/config.h"
#include "config/config_loader.h"
#include "config/yaml_reader.h"

namespace brvean {

// The top-level keys of a config file.
const std::vector<std::string>& TopLevelKeys();
// The keys of the calibration section (its parser and the other commands'
// key check).
const std::vector<std::string>& CalibrationKeys();
const std::vector<std::string>& IdentificationKeys();

void ParseBridge(const MapReader& top, BridgeConfig* bridge);
void ParseVehicle(const Context& ctx, const YAML::Node& node, const std::string& path, const BridgeConfig& bridge,
                  VehicleConfig* vehicle);
// The YAML path of a vehicle field named by the library's validation
// (validation.h), e.g. axle_offsets[1] of two_axle_3d -> axle_spacing.
std::string VehicleYamlField(const VehicleConfig& vehicle, const std::string& field);
void ParseRoad(const MapReader& top, const std::string& config_dir, bool read_files, RoadConfig* road);
void ParseAnalysis(const MapReader& top, AnalysisConfig* analysis);
void ParseOutputs(const MapReader& top, const BridgeConfig& bridge, OutputsConfig* outputs);

// The `measured` block of calibration / identification: the record file
// (relative to the config), its units and channels (outputs of `base`), and
// optional per-channel noise; returns the record in SI.
MeasuredRecord ParseMeasured(const Context& ctx, const MapReader& measured, const ConfigDocument& doc,
                             const Config& base, std::string* units);

// The node at a path, or an undefined node (const lookups: nothing is created).
YAML::Node NodeAt(const YAML::Node& root, const std::string& path);
// %.17g: a value written back into a YAML tree.
std::string Number17(double v);

}  // namespace brvean
