// The `wim` section (brvean wim): a continuous record streamed
// from its file, the channels that weigh, the two near-support channels that
// find the axles, the influence lines, the detector's settings and the
// reference list of weighed vehicles. See docs/wim.md.
#pragma once

#include <string>
#include <vector>

#include "brvean/config.h"
#include "brvean/wim.h"
#include "config/config_loader.h"

namespace brvean {

struct WimSetup {
  Config config;                      // the bridge and its outputs (vehicles, if any, unused)
  std::string record;                 // the record file (resolved against the config)
  std::string units = "si";           // strain | microstrain | si
  std::vector<std::string> columns;   // the record's columns for the channels
  WimSettings settings;               // channels named as the outputs
  InfluenceLineTable lines;           // per channel, per N, 0 .. span
  InfluenceLineTable opposite_lines;  // the opposite lane's (directions: both on a deck; empty: `lines`)
  std::string influence_lines = "model";
  std::string reference;              // "" if none
  double confidence = 0.95;           // pi0 of the accuracy classes
};

// Throws InputError naming the file, line and key.
WimSetup LoadWim(const ConfigDocument& doc);

}  // namespace brvean
