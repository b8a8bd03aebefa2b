// The config layer: parsing, defaults, broadcasting, overrides and paths.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "brvean/natural_modes.h"
#include "brvean/rigid_truck.h"
#include "config/config_loader.h"
#include "config/wim_config.h"

namespace brvean {
namespace {

const char* kBeam = R"(
title: t
bridge: {type: beam, span: 20, flexural_rigidity: 1.0e10, mass_per_length: 5000}
vehicles:
  - {model: two_axle_3d, speed: 10, axle_spacing: 4, track_width: 2, axle_mass: [4000, 6000],
     unsprung_mass: 400, tire_stiffness: 1.0e6, suspension_stiffness: [3.0e5, 4.0e5]}
)";

TEST(ConfigLoader, ScalarAppliesToEveryAxle) {
  const Config c = ParseConfig(ConfigDocumentFromString(kBeam, "b.yaml"));
  ASSERT_EQ(c.vehicles.size(), 1u);
  const RigidTruckParameters& t = *c.vehicles[0].get<RigidTruckParameters>();
  EXPECT_EQ(t.unsprung_mass, (std::vector<double>{400, 400}));
  EXPECT_EQ(t.tire_stiffness, (std::vector<double>{1e6, 1e6}));
  EXPECT_EQ(t.axle_offsets, (std::vector<double>{0, 4}));  // axle_spacing: the rear axle's offset
  EXPECT_EQ(c.bridge.mesh_longitudinal, 40);  // documented default
}

// bearings.rotational_stiffness: one value, .inf (clamped), one per line;
// without a vertical stiffness the supports stay vertically rigid; the
// value is a numeric path like any other (calibrate substitutes it).
TEST(ConfigLoader, RotationalStiffnessForms) {
  const std::string beam = "title: t\nbridge: {type: beam, spans: [10, 12], flexural_rigidity: 1.0e10, mass_per_length: 5000,\n"
                           "  bearings: {rotational_stiffness: ROT}}\n";
  auto parse = [&](const std::string& rot) {
    std::string text = beam;
    text.replace(text.find("ROT"), 3, rot);
    return ParseConfig(ConfigDocumentFromString(text, "b.yaml")).bridge;
  };
  EXPECT_EQ(parse("1.0e9").rotational_stiffness, (std::vector<double>{1e9}));
  EXPECT_TRUE(std::isinf(parse(".inf").rotational_at(2)));
  const BridgeConfig b = parse("[.inf, 0, 2.5e8]");
  EXPECT_TRUE(std::isinf(b.rotational_at(0)));
  EXPECT_EQ(b.rotational_at(1), 0.0);
  EXPECT_EQ(b.rotational_at(2), 2.5e8);
  EXPECT_FALSE(b.has_bearings());  // vertically rigid
  std::string text = beam;
  text.replace(text.find("ROT"), 3, "1.0e9");
  ConfigDocument doc = ConfigDocumentFromString(text, "b.yaml");
  ApplyOverride(&doc, "bridge.bearings.rotational_stiffness=3.5e8");
  EXPECT_EQ(ParseConfig(doc).bridge.rotational_stiffness, (std::vector<double>{3.5e8}));
}

TEST(ConfigLoader, SetOverridesValuesListsAndListItems) {
  ConfigDocument doc = ConfigDocumentFromString(kBeam, "b.yaml");
  ApplyOverride(&doc, "vehicles[0].speed=25");
  ApplyOverride(&doc, "vehicles[0].axle_mass[1]=6500");
  ApplyOverride(&doc, "vehicles[0].suspension_stiffness=2.5e5");
  ApplyOverride(&doc, "bridge.span=22.5");
  const Config c = ParseConfig(doc);
  EXPECT_EQ(c.vehicles[0].speed, 25);
  EXPECT_EQ(c.vehicles[0].get<RigidTruckParameters>()->axle_mass, (std::vector<double>{4000, 6500}));
  EXPECT_EQ(c.vehicles[0].get<RigidTruckParameters>()->suspension_stiffness, (std::vector<double>{2.5e5, 2.5e5}));
  EXPECT_EQ(c.bridge.span, 22.5);
}

TEST(ConfigLoader, SetRejectsPathsThatNameNothing) {
  ConfigDocument doc = ConfigDocumentFromString(kBeam, "b.yaml");
  EXPECT_THROW(ApplyOverride(&doc, "vehicles[3].speed=2"), InputError);
  EXPECT_THROW(ApplyOverride(&doc, "bridge.deck.thickness=2"), InputError);
  EXPECT_THROW(ApplyOverride(&doc, "bridge=2"), InputError);
  EXPECT_THROW(ApplyOverride(&doc, "bridge.span"), InputError);
  // A new leaf is created and then judged by the parser: unknown key.
  ApplyOverride(&doc, "bridge.spna=3");
  try {
    ParseConfig(doc);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'span'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(--set)"), std::string::npos) << e.what();
  }
}

// --set reaches a key inside a documented map the config leaves out (the
// map is created), and the parser still judges the key.
TEST(ConfigLoader, SetCreatesDocumentedMapsTheConfigLeavesOut) {
  ConfigDocument doc = ConfigDocumentFromString(kBeam, "b.yaml");
  ApplyOverride(&doc, "bridge.damping.ratio=0.03");
  ApplyOverride(&doc, "bridge.bearings.rotational_stiffness=1.0e9");
  const Config c = ParseConfig(doc);
  EXPECT_EQ(c.bridge.damping.ratio, 0.03);
  EXPECT_EQ(c.bridge.rotational_stiffness, (std::vector<double>{1e9}));
  ApplyOverride(&doc, "bridge.damping.ratoi=0.03");  // a new leaf in the new map: judged
  EXPECT_THROW(ParseConfig(doc), InputError);
  ConfigDocument d2 = ConfigDocumentFromString(kBeam, "b.yaml");
  EXPECT_THROW(ApplyOverride(&d2, "bridge.dampnig.ratio=0.03"), InputError);  // not a documented map
}

TEST(ConfigLoader, PathGrammar) {
  const auto p = ParseConfigPath("vehicles[0].tire_stiffness");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].key, "vehicles");
  EXPECT_EQ(p[0].index, 0);
  EXPECT_EQ(p[1].key, "tire_stiffness");
  EXPECT_EQ(p[1].index, -1);
  EXPECT_THROW(ParseConfigPath("a..b"), InputError);
  EXPECT_THROW(ParseConfigPath("a[x]"), InputError);
  EXPECT_THROW(ParseConfigPath("a[1"), InputError);
}

TEST(ConfigLoader, ClosestMatchSuggestsOnlyNearWords) {
  EXPECT_EQ(ClosestMatch("youngs_modulous", {"youngs_modulus", "density"}), "youngs_modulus");
  EXPECT_EQ(ClosestMatch("colour", {"youngs_modulus", "density"}), "");
}

// Regression, found by the config fuzzer (tests/fuzz): a YAML parser message
// that quotes a control byte of the input (here a newline) made the error two
// lines. Messages now show such bytes escaped.
TEST(ConfigLoader, ErrorMessagesStayOneLineWhateverTheInputHolds) {
  std::ifstream in(std::string(BRVEAN_SOURCE_DIR) + "/tests/fuzz/corpus/config/regress_yaml_escape_newline",
                   std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_FALSE(text.str().empty());
  try {
    ConfigDocumentFromString(text.str(), "f.yaml");
    ADD_FAILURE() << "expected a YAML syntax error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find("f.yaml:"), std::string::npos) << m;
  }
  EXPECT_EQ(OneLineMessage(std::string("a\nb\x01" "c\td")), "a\\nb\\x01c d");
}

// An index too large for an int in a --set path is bad input, not a crash.
TEST(ConfigLoader, HugeIndexInPathIsBadInput) {
  ConfigDocument doc = ConfigDocumentFromString(kBeam, "b.yaml");
  EXPECT_THROW(ApplyOverride(&doc, "vehicles[99999999999].speed=5"), InputError);
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// A config is one YAML document: a second one is refused naming
// the line where it begins; a leading '---', a final '...', comments and a
// %YAML directive are one document. Expectations by the YAML 1.2 grammar.
TEST(ConfigLoader, SecondDocumentIsRefusedAtItsLine) {
  auto problem = [](const std::string& text) -> std::string {
    try {
      ConfigDocumentFromString(text, "c.yaml");
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  };
  for (const std::string one : {"a: 1\n", "---\na: 1\n", "# note\n---\na: 1\n", "%YAML 1.2\n---\na: 1\n",
                                "a: 1\n...\n", "a: 1\n...\n# trailing comment\n", "a: |\n  --- not a marker\n"})
    EXPECT_EQ(problem(one), "") << one;
  for (const auto& [text, line] : std::vector<std::pair<std::string, int>>{
           {"a: 1\n---\nb: 2\n", 2}, {"---\na: 1\n---\n", 3}, {"a: 1\n...\nb: 2\n", 3}, {"a: |\n  text\n---\n", 3},
           {"a: 1\r\n--- \r\nb: 2\r\n", 2}}) {
    const std::string p = problem(text);
    EXPECT_NE(p.find("c.yaml:" + std::to_string(line) + ": a second YAML document"), std::string::npos) << text << p;
  }
}

// An input on which yaml-cpp 0.7's LoadAll never returns (found by
// fuzz_config, tests/fuzz/corpus/config/yaml_cpp_loadall_hang.yaml): the
// loader answers (here: not a config of brvean's shape) instead of hanging.
TEST(ConfigLoader, FuzzedInputThatHungLoadAllIsAnswered) {
  std::ifstream in(std::string(BRVEAN_SOURCE_DIR) + "/tests/fuzz/corpus/config/yaml_cpp_loadall_hang.yaml",
                   std::ios::binary);
  ASSERT_TRUE(in);
  std::stringstream s;
  s << in.rdbuf();
  try {
    ParseConfig(ConfigDocumentFromString(s.str(), "fuzzed.yaml"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fuzzed.yaml"), std::string::npos) << e.what();
  }
}

TEST(ConfigLoader, WimOppositeLaneOnADeckHasItsOwnLines) {
  // A 12 m deck, girders at y = 1, 3, 5 (symmetric about y = 3), the lane at
  // y = 1.5 and the opposite lane at y = 4.5 (its mirror image). Checks
  // from statics and symmetry, not from the loader's own arithmetic: the
  // support reactions (totals) have the same lines for both lanes; girder
  // 1's gauge under the lane equals girder 3's under the opposite lane
  // (mirror), and girder 1 strains more under the near lane than under the
  // far one. The detectors' geometry of the opposite lane is set (the
  // reactions: events at the supports, gain 1).
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("brvean_wim_lanes_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "r.csv") << "time,r0,g1,g3,r1\n0,0,0,0,0\n0.01,0,0,0,0\n";
  std::ofstream(dir / "c.yaml") << R"(bridge:
  type: slab_on_girder
  span: 12.0
  width: 6.0
  deck: {thickness: 0.2, youngs_modulus: 3.0e10, poisson_ratio: 0.2, density: 2400}
  girders: {y: [1.0, 3.0, 5.0], eccentricity: 0.6, area: 0.3, inertia: 0.03, inertia_lateral: 0.005,
            torsion_ratio: 0.1, youngs_modulus: 3.0e10, density: 2500, bottom_fibre: 0.5}
  mesh: {longitudinal: 12, transverse: 6}
outputs:
  gauges: [{name: g1, x: 6.0, girders: [1]}, {name: g3, x: 6.0, girders: [3]}]
  reactions: [{name: r0, support: 0}, {name: r1, support: 1}]
wim:
  measured: {file: r.csv, channels: [r0, g1, g3, r1]}
  detectors: {entry: r0, exit: r1}
  directions: both
  lane_y: 1.5
  opposite_lane_y: 4.5
)";
  const WimSetup w = LoadWim(LoadConfigDocument((dir / "c.yaml").string()));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(w.opposite_lines.x.size(), w.lines.x.size());
  const Eigen::Index mid = static_cast<Eigen::Index>(w.lines.x.size() / 2);
  const double g1_near = w.lines.values(mid, 1), g1_far = w.opposite_lines.values(mid, 1);
  const double g3_far_lane = w.opposite_lines.values(mid, 2);
  const double scale = w.lines.values.col(1).cwiseAbs().maxCoeff();
  EXPECT_NEAR(g1_near, g3_far_lane, 1e-6 * scale);
  EXPECT_GT(g1_near, 1.5 * g1_far);
  for (int c : {0, 3})
    EXPECT_NEAR((w.lines.values.col(c) - w.opposite_lines.values.col(c)).cwiseAbs().maxCoeff(), 0.0, 1e-6);
  EXPECT_NEAR(w.settings.opposite_entry_gain, 1.0, 1e-6);
  EXPECT_NEAR(w.settings.opposite_exit_x, 12.0, 1e-9);
  EXPECT_TRUE(w.settings.both_directions);
}

}  // namespace
// Included vehicles keep their own file and line in every message, and an
// entry's map beside `include` changes only its keys (deep merge): a config
// at line 3 including a copy of configs/vehicles/tractor_3s2.yaml.
TEST(VehicleInclude, MessagesNameTheirFileAndLineAndMapsMerge) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("brvean_include_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream src(std::string(BRVEAN_SOURCE_DIR) + "/configs/vehicles/tractor_3s2.yaml");
  std::stringstream text;
  text << src.rdbuf();
  const std::string vehicle = text.str();
  auto line_of = [&](const std::string& what) {
    const size_t at = vehicle.find(what);
    return 1 + static_cast<int>(std::count(vehicle.begin(), vehicle.begin() + static_cast<long>(at), '\n'));
  };
  auto message = [&](const std::string& vehicle_text, const std::string& entry) {
    std::ofstream(dir / "truck.yaml") << vehicle_text;
    std::ofstream(dir / "c.yaml") << "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.0e10, mass_per_length: 1.0e4}\n"
                                     "vehicles:\n"
                                     "  - {include: truck.yaml, speed: 15.0" + entry + "}\n"
                                     "analysis: {time_step: 0.01}\n"
                                     "outputs: {sections: [{name: mid, x: 10.0}]}\n";
    try {
      ParseConfig(LoadConfigDocument((dir / "c.yaml").string()));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string truck = (dir / "truck.yaml").string(), config = (dir / "c.yaml").string();
  // A bad value inside the included file: its file and line.
  std::string bad = vehicle;
  bad.replace(bad.find("body_mass: 5200"), 15, "body_mass: -5200");
  EXPECT_EQ(message(bad, "").rfind(truck + ":" + std::to_string(line_of("body_mass: 5200")) + ": vehicles[0].tractor.body_mass", 0), 0u)
      << message(bad, "");
  // An unknown key in it: the same.
  std::string unknown = vehicle;
  unknown.replace(unknown.find("  cg_height: 1.1"), 15, "  cg_hieght: 1.1");
  const std::string m_unknown = message(unknown, "");
  EXPECT_EQ(m_unknown.rfind(truck + ":" + std::to_string(line_of("  cg_height: 1.1")) + ": ", 0), 0u) << m_unknown;
  EXPECT_NE(m_unknown.find("cg_hieght"), std::string::npos) << m_unknown;
  // A bad value of the entry's own: the config's line 3.
  EXPECT_EQ(message(vehicle, ", direction: sideways").rfind(config + ":3: vehicles[0].direction", 0), 0u)
      << message(vehicle, ", direction: sideways");
  // `tractor: {body_mass: 6000}` beside the include changes that key only:
  // the config parses, with the file's other tractor values.
  EXPECT_EQ(message(vehicle, ", tractor: {body_mass: 6000}"), "no error");
  const Config c = ParseConfig(LoadConfigDocument(config));
  const auto* ts = c.vehicles[0].get<TractorSemitrailerParameters>();
  ASSERT_NE(ts, nullptr);
  ASSERT_TRUE(ts->tractor.body_mass.has_value());
  EXPECT_EQ(*ts->tractor.body_mass, 6000.0);
  EXPECT_EQ(ts->tractor.axle_mass.size(), 3u);
  // ... and a bad value there names the config's line.
  EXPECT_EQ(message(vehicle, ", tractor: {body_mass: -1}").rfind(config + ":3: vehicles[0].tractor.body_mass", 0), 0u)
      << message(vehicle, ", tractor: {body_mass: -1}");
  // `--set vehicles[0].include=OTHER` swaps the file under the entry's own
  // keys: the other file's body mass (5300, not the first file's 5200), the
  // entry's speed; the entry's own tractor.body_mass still wins over both.
  std::string other = vehicle;
  other.replace(other.find("body_mass: 5200"), 15, "body_mass: 5300");
  std::ofstream(dir / "other.yaml") << other;
  message(vehicle, "");
  ConfigDocument doc = LoadConfigDocument(config);
  ApplyOverride(&doc, "vehicles[0].include=other.yaml");
  const Config swapped = ParseConfig(doc);
  EXPECT_EQ(*swapped.vehicles[0].get<TractorSemitrailerParameters>()->tractor.body_mass, 5300.0);
  EXPECT_EQ(swapped.vehicles[0].speed, 15.0);
  message(vehicle, ", tractor: {body_mass: 6000}");
  ConfigDocument own = LoadConfigDocument(config);
  ApplyOverride(&own, "vehicles[0].include=other.yaml");
  EXPECT_EQ(*ParseConfig(own).vehicles[0].get<TractorSemitrailerParameters>()->tractor.body_mass, 6000.0);
  ConfigDocument none = LoadConfigDocument(config);
  try {
    ApplyOverride(&none, "vehicles[0].include=absent.yaml");
    ADD_FAILURE() << "an absent vehicle file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.yaml"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace brvean

namespace brvean {
namespace {

// `detector_notch: auto` on a deck picks the mode that rings in the
// detectors, not merely the lowest in the band. On the Ma Tau Wai deck
// (configs/ma_tau_wai.yaml) with its support reactions as detectors, the
// lowest mode in 10-80 Hz is in-plane (15.48 Hz: no vertical reaction). The
// truth, computed here independently of the loader's ranking: a 100 kN
// moving force crosses the lane (y = 2.648 m) at 22.5 m/s (the default
// speed range's middle), and the reactions' derivative in the free
// vibration after it leaves, its amplitude spectrum at each mode's
// frequency (a direct DFT): auto must choose a mode that rings with at
// least half the strongest's amplitude (modes 2.4% apart share the ringing:
// the notch's 5% band covers both), where the lowest mode rings with less
// than a fifth.
TEST(WimConfig, AutoNotchIsTheModeThatRingsInTheDetectors) {
  const std::string mtw = std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai.yaml";
  std::ifstream in(mtw);
  std::stringstream text;
  text << in.rdbuf();
  const std::string full = text.str();
  const std::string bridge = full.substr(full.find("\nbridge:") + 1, full.find("\nvehicles:") - full.find("\nbridge:"));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("brvean_wim_notch_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "r.csv") << "time,r0,mid,r1\n0,0,0,0\n0.01,0,0,0\n";
  const std::string outputs =
      "outputs:\n  sections: [{name: mid, x: 14.0}]\n  reactions: [{name: r0, support: 0}, {name: r1, support: 1}]\n";
  std::ofstream(dir / "c.yaml") << bridge << outputs
                                << "wim:\n  measured: {file: r.csv, channels: [r0, mid, r1]}\n"
                                   "  detectors: {entry: r0, exit: r1}\n  lane_y: 2.648\n";
  const WimSetup w = LoadWim(LoadConfigDocument((dir / "c.yaml").string()));
  ASSERT_EQ(w.settings.notch_hz.size(), 1u);
  // The truth: the run and its spectrum.
  std::ofstream(dir / "run.yaml")
      << bridge << outputs
      << "vehicles: [{model: moving_force, speed: 22.5, axle_offsets: [0], axle_load: [1e5], centreline_y: 2.648}]\n"
         "road: {approach: 5.0}\n"
         "analysis: {time_step: 0.001, method: modal, modes: 30, free_vibration: 1.5}\n";
  const Config run_config = LoadConfig((dir / "run.yaml").string(), {});
  std::filesystem::remove_all(dir);
  const SimulationResult run = Simulate(run_config);
  const double leave = (5.0 + 28.0) / 22.5 + 0.05;  // the force leaves the span (its approach 5 m)
  // The amplitude spectrum of the two reactions' derivative after the force
  // leaves (Hann window, direct DFT), summed over the two.
  auto amplitude = [&](double f) {
    double total = 0;
    for (const char* name : {"reaction:r0", "reaction:r1"}) {
      const int c = static_cast<int>(std::find(run.output_columns.begin(), run.output_columns.end(), name) -
                                     run.output_columns.begin());
      double re = 0, im = 0;
      const double t1 = run.time.back();
      for (size_t k = 1; k + 1 < run.time.size(); ++k) {
        if (run.time[k] < leave) continue;
        const double rate = (run.outputs(static_cast<Eigen::Index>(k + 1), c) -
                             run.outputs(static_cast<Eigen::Index>(k - 1), c)) / (run.time[k + 1] - run.time[k - 1]);
        const double hann = 0.5 - 0.5 * std::cos(2 * M_PI * (run.time[k] - leave) / (t1 - leave));
        re += hann * rate * std::cos(2 * M_PI * f * run.time[k]);
        im += hann * rate * std::sin(2 * M_PI * f * run.time[k]);
      }
      total += std::hypot(re, im);
    }
    return total;
  };
  const Vector modes = SolveNaturalModes(*BuildBridgeModel(run_config.bridge, {}), 12, false).frequencies_hz();
  double strongest = 0, chosen = 0, lowest = -1;
  for (Eigen::Index m = 0; m < modes.size(); ++m) {
    if (modes(m) < 10.0 || modes(m) > 80.0) continue;
    const double a = amplitude(modes(m));
    std::printf("mode %.3f Hz: ringing %.4g\n", modes(m), a);
    strongest = std::max(strongest, a);
    if (lowest < 0) lowest = a;
    if (std::abs(modes(m) - w.settings.notch_hz[0]) < 1e-9) chosen = a;
  }
  std::printf("auto notch %.3f Hz: ringing %.3g of the strongest\n", w.settings.notch_hz[0], chosen / strongest);
  // The chosen mode rings with at least half the strongest's amplitude; the
  // lowest in the band (the old rule's) with less than a fifth.
  EXPECT_GT(chosen, 0.5 * strongest);
  EXPECT_LT(lowest, 0.2 * strongest);
  EXPECT_GT(w.settings.notch_hz[0], 15.6);  // not the in-plane 15.48 Hz mode the lowest-in-band rule took
}

}  // namespace
}  // namespace brvean
