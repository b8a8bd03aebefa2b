// modes and influence commands.
#include "cli/commands.h"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "brvean/bridge_model.h"
#include "brvean/errors.h"
#include "brvean/influence.h"
#include "brvean/natural_modes.h"
#include "brvean/outputs.h"
#include "brvean/slab_girder_model.h"
#include "config/config_loader.h"
#include "io/output_set.h"

namespace brvean {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void EmitMeshInfo(YAML::Emitter& out, const BridgeModel& model) {
  out << YAML::Key << "model" << YAML::Value << model.description();
  out << YAML::Key << "dofs" << YAML::Value << model.dof_count();
  if (const auto* s = dynamic_cast<const SlabGirderModel*>(&model)) {
    out << YAML::Key << "mesh" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "longitudinal" << YAML::Value << s->nx() << YAML::Key << "transverse" << YAML::Value
        << s->ny() << YAML::EndMap;
  }
}

}  // namespace

std::string OneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int RunModes(const CommonOptions& common, const ModesOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Config config = LoadConfig(common.config, common.overrides);
  if (options.count < 1) throw InputError("--count: must be at least 1");
  OutputSet outputs(common.output_dir);
  const auto model = BuildBridgeModel(config.bridge, RequiredMeshLinesX(config.outputs));
  const int needed = std::max(options.count, std::max(config.bridge.damping.modes[0],
                                                      config.bridge.damping.modes[1]));
  const NaturalModes modes = SolveNaturalModes(*model, needed);
  const int count = std::min<int>(options.count, static_cast<int>(modes.omega.size()));
  const Vector f = modes.frequencies_hz();

  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::BeginMap;
  out << YAML::Key << "title" << YAML::Value << config.title;
  EmitMeshInfo(out, *model);
  out << YAML::Key << "frequencies_hz" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < count; ++k) out << f(k);
  out << YAML::EndSeq;
  out << YAML::Key << "modes" << YAML::Value << YAML::BeginSeq;
  for (int k = 0; k < count; ++k) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "number" << YAML::Value << k + 1
        << YAML::Key << "frequency_hz" << YAML::Value << f(k) << YAML::Key << "kind"
        << YAML::Value << modes.labels[k].kind << YAML::Key << "half_waves" << YAML::Value
        << modes.labels[k].half_waves << YAML::EndMap;
  }
  out << YAML::EndSeq;
  const auto& dm = config.bridge.damping.modes;
  if (static_cast<int>(modes.omega.size()) >= std::max(dm[0], dm[1])) {
    const RayleighCoefficients r =
        RayleighDamping(config.bridge.damping.ratio, modes.omega(dm[0] - 1), modes.omega(dm[1] - 1));
    out << YAML::Key << "damping" << YAML::Value << YAML::BeginMap << YAML::Key << "ratio"
        << YAML::Value << config.bridge.damping.ratio << YAML::Key << "modes" << YAML::Value
        << YAML::Flow << YAML::BeginSeq << dm[0] << dm[1] << YAML::EndSeq << YAML::Key
        << "rayleigh_alpha" << YAML::Value << r.alpha << YAML::Key << "rayleigh_beta"
        << YAML::Value << r.beta << YAML::EndMap;
  }
  out << YAML::Key << "mode_shapes" << YAML::Value
      << "mode_shapes.csv: vertical deck deflection (downward) of the mass-normalised modes";
  out << YAML::Key << "wall_time_s" << YAML::Value << Seconds(start);
  out << YAML::EndMap;

  // Mode shapes: one row per deck node.
  const bool beam = config.bridge.type == BridgeType::kBeam;
  std::vector<std::string> header = {"x"};
  if (!beam) header.push_back("y");
  for (int k = 0; k < count; ++k) header.push_back("mode:" + std::to_string(k + 1));
  const auto field0 = model->deck_deflection(modes.shapes.col(0));
  Matrix table(static_cast<int>(field0.x.size()), static_cast<int>(header.size()));
  for (size_t n = 0; n < field0.x.size(); ++n) {
    table(n, 0) = field0.x[n];
    if (!beam) table(n, 1) = field0.y[n];
  }
  const int first = beam ? 1 : 2;
  for (int k = 0; k < count; ++k) {
    const auto field = model->deck_deflection(modes.shapes.col(k));
    for (size_t n = 0; n < field.w.size(); ++n) table(n, first + k) = field.w[n];
  }
  outputs.write_text("modes.yaml", std::string(out.c_str()) + "\n");
  outputs.write_csv("mode_shapes.csv", header, table);
  outputs.commit();
  if (!common.quiet) {
    std::printf("modes: %s\n", model->description().c_str());
    for (int k = 0; k < count; ++k)
      std::printf("  mode %2d  %9.4f Hz  %s (%d half-waves)\n", k + 1, f(k),
                  modes.labels[k].kind.c_str(), modes.labels[k].half_waves);
    std::printf("wrote %s/modes.yaml, mode_shapes.csv (%.2f s)\n", common.output_dir.c_str(),
                Seconds(start));
  }
  return 0;
}

int RunInfluence(const CommonOptions& common, const InfluenceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Config config = LoadConfig(common.config, common.overrides);
  OutputSet files(common.output_dir);
  std::vector<std::string> columns;
  std::string description;
  const InfluenceTable table = ConfigInfluence(config, options.unit, options.step, &columns, &description);
  std::vector<std::string> header = {"position"};
  header.insert(header.end(), columns.begin(), columns.end());
  Matrix rows(table.values.rows(), table.values.cols() + 1);
  rows.col(0) = Eigen::Map<const Vector>(table.position.data(), table.position.size());
  rows.rightCols(table.values.cols()) = table.values;
  files.write_csv("influence.csv", header, rows);
  files.commit();
  if (!common.quiet) {
    std::printf("influence: %s, %zu positions, %s\n", description.c_str(), table.position.size(),
                options.unit ? "unit load" : "static axle loads of vehicle 0");
    for (size_t o = 0; o < columns.size(); ++o) {
      const auto col = table.values.col(static_cast<int>(o));
      std::printf("  %-24s max %.6g  min %.6g\n", columns[o].c_str(), col.maxCoeff(), col.minCoeff());
    }
    std::printf("wrote %s/influence.csv (%.2f s)\n", common.output_dir.c_str(), Seconds(start));
  }
  return 0;
}

}  // namespace brvean
