// Field records on a deck: calibration and identification on records from a
// richer structure than the model they fit. The structure "as built" is the
// Ma Tau Wai deck (configs/ma_tau_wai.yaml) with what its design model
// lacks:
// - parapets: two concrete upstands 0.25 x 0.80 m along the edges (y = 0.15
//   and width - 0.15, centroid 0.5 m above the deck's mid-plane, E 3.0e10:
//   ASSUMPTION, a typical cast-in-place parapet made continuous with the
//   deck), which stiffen the edges and change the transverse distribution;
// - partially fixed bearings: a rotational spring of 2e8 N m/rad under every
//   girder at both ends (ASSUMPTION: kappa = k L / EI_girder ~ 1.2 of the
//   bare girder);
// - a mesh 1.5 times as fine (84 x 30 against the model's 56 x 20), full FE
//   against modal (with per-girder gauges under the wheels the identified
//   forces converge slowly with the mesh: a 28 x 10 model, Ma Tau Wai's
//   default, is not converged for them, docs/calibration.md);
// - gauge gains of 0.97 - 1.03 (a gauge factor's tolerance);
// - the truck 0.3 m off its stated line (lateral wander).
// Together they raise the first frequency from 4.50 to 5.18 Hz (+15%).
// Channels: a bottom-flange gauge on each of the five girders at midspan and
// at x = 7 m, 200 Hz, 2% noise. A known truck (the seed's control truck,
// weighed) crosses once: the calibration crossing; then a 3-axle rigid truck
// on a class B road is identified. What is checked (the benchmark's targets):
// - the design model (pinned, no parapets; its girders' E fitted) fails the
//   adequacy check (warns) on both records;
// - the engineer's model after an inspection (the parapets as upstands of
//   unknown stiffness, E from 2.0e10; the bearings' restraint from 1e7; the
//   truck's line from the stated one; the gauges' gains) calibrated on the
//   known truck passes it and recovers each unknown: parapet E and the
//   restraint within 5%, the line within 2 cm, every gain within 0.01;
// - with the calibrated model, the record divided by the calibrated gains
//   and the 3-axle truck's line estimated from the girder distribution,
//   identify passes the check: static axle weights within 5%, gross within
//   1%, line within 5 cm, dynamic-part error at most 1.3x that of the same
//   truck on a record without model error (the design deck, pinned, no
//   parapets, exact gauges, same mesh and method as the structure's).
// The calibration's road is the record's (its profile measured): with
// another road realisation the known truck's dynamics differ and the fit
// stalls far from the truth.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "brvean/calibration.h"
#include "brvean/force_identification.h"
#include "brvean/identification_score.h"
#include "brvean/interaction_solver.h"
#include "brvean/model_adequacy.h"
#include "brvean/record.h"
#include "brvean/synthetic_record.h"
#include "brvean/vehicle.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

const std::vector<std::string> kChannels = {"m1", "m2", "m3", "m4", "m5",
                                            "q1", "q2", "q3", "q4", "q5"};
const std::vector<double> kGains = {0.97, 1.02, 1.03, 0.98, 1.01, 1.00, 0.97, 1.03, 0.99, 1.02};
constexpr double kRestraint = 2.0e8;  // per girder and end, N m/rad
constexpr double kDesignE = 4.058e10;

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at == std::string::npos)
    ADD_FAILURE() << "not in the config: " << from;
  else
    s.replace(at, from.size(), to);
  return s;
}

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// What a deck config needs besides the shipped bridge.
struct Deck {
  bool fine = false;      // 84 x 30, full FE (the structure); else 56 x 20, modal (the model)
  bool parapets = false;  // the edge upstands, of Young's modulus parapet_e (left, right)
  std::array<double, 2> parapet_e = {3.0e10, 3.0e10};
  double restraint = 0;  // bearings' rotational stiffness (0: pinned)
  std::string vehicle;   // YAML of the one vehicle (a flow map's entries)
  double speed = 10.0, y = 2.648;
  int road_seed = 1;
};

std::string DeckText(const Deck& d) {
  std::ifstream in(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  s = s.substr(s.find("title:"));
  s = s.substr(0, s.find("vehicles:"));  // the bridge; vehicles, road, analysis, outputs below
  if (d.parapets) {
    const std::string e = Num(kDesignE);
    s = Replace(s, "y: [0.933, 2.799, 4.663, 6.527, 8.393]",
                "y: [0.15, 0.933, 2.799, 4.663, 6.527, 8.393, 9.176]");
    s = Replace(s, "eccentricity: 0.849",
                "eccentricity: [-0.5, 0.849, 0.849, 0.849, 0.849, 0.849, -0.5]");
    s = Replace(s, "area: 0.485", "area: [0.2, 0.485, 0.485, 0.485, 0.485, 0.485, 0.2]");
    s = Replace(s, "inertia: 0.1156",
                "inertia: [0.01067, 0.1156, 0.1156, 0.1156, 0.1156, 0.1156, 0.01067]");
    s = Replace(s, "inertia_lateral: 0.0114",
                "inertia_lateral: [0.00104, 0.0114, 0.0114, 0.0114, 0.0114, 0.0114, 0.00104]");
    s = Replace(s, "    youngs_modulus: 4.058e10\n    density",
                "    youngs_modulus: [" + Num(d.parapet_e[0]) + ", " + e + ", " + e + ", " + e +
                    ", " + e + ", " + e + ", " + Num(d.parapet_e[1]) + "]\n    density");
    s = Replace(s, "bottom_fibre: 0.651",
                "bottom_fibre: [0.4, 0.651, 0.651, 0.651, 0.651, 0.651, 0.4]");
  }
  s = Replace(s, "longitudinal: 28, transverse: 10",
              d.fine ? "longitudinal: 84, transverse: 30" : "longitudinal: 56, transverse: 20");
  if (d.restraint > 0)
    s = Replace(
        s, "  added_mass: 0.0\n",
        "  added_mass: 0.0\n  bearings: {rotational_stiffness: " + Num(d.restraint) + "}\n");
  s += "vehicles: [{" + d.vehicle + ", speed: " + Num(d.speed) + ", centreline_y: " + Num(d.y) +
       "}]\n";
  s += "road: {approach: 20.0, roughness: {model: iso8608, class: B, seed: " +
       std::to_string(d.road_seed) + ", tyre_patch: 0.24}}\n";
  s += std::string("analysis: {time_step: 0.001, method: ") + (d.fine ? "full" : "modal") +
       ", modes: 30, free_vibration: 0.3}\n";
  s += "outputs:\n  gauges:\n";
  const int first = d.parapets ? 2 : 1;  // 1-based; with parapets the first girder line is one
  for (int g = 0; g < 5; ++g) {
    s += "    - {name: m" + std::to_string(g + 1) + ", x: 14.0, girders: [" +
         std::to_string(g + first) + "]}\n";
    s += "    - {name: q" + std::to_string(g + 1) + ", x: 7.0, girders: [" +
         std::to_string(g + first) + "]}\n";
  }
  return s;
}

ConfigDocument Document(const std::string& text) {
  ConfigDocument doc = ConfigDocumentFromString(
      text, std::string(BRVEAN_SOURCE_DIR) + "/configs/field_deck_test.yaml");
  ExpandVehicleIncludes(&doc);
  return doc;
}

// The control truck of configs/ma_tau_wai.yaml (weighed: 6520 / 8860 kg).
const std::string kControlTruck =
    "model: two_axle_3d, axle_spacing: 4.6, track_width: 2.0, axle_mass: [6520, 8860], "
    "unsprung_mass: [500, 500], "
    "tire_stiffness: [3.25e6, 3.25e6], suspension_stiffness: [4.709e5, 7.946e5], "
    "interleaf_friction: 0.1, "
    "radius_of_gyration: {pitch: 1.594, roll: 0.898}";
const std::string kThreeAxle = "include: vehicles/rigid_3axle.yaml";

struct FieldRecord {
  SimulationResult run;
  MeasuredRecord record;
};
// The structure's record (gains applied unless `plain`: a structure without
// model error, the design deck at the finer mesh, its gauges exact).
FieldRecord Record(const Deck& d, unsigned long long noise_seed, bool gains = true) {
  FieldRecord f;
  f.run = Simulate(ParseConfig(Document(DeckText(d))));
  f.record = MakeSyntheticRecord(f.run, kChannels, 200, 0.02, noise_seed);
  if (gains)
    for (size_t c = 0; c < kChannels.size(); ++c) f.record.values.col(c) *= kGains[c];
  return f;
}

std::string WriteRecord(const MeasuredRecord& r, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "brvean_field_deck_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream out(path);
  out << "time";
  for (const auto& c : r.channels) out << "," << c;
  out << "\n";
  out.precision(17);
  for (size_t k = 0; k < r.time.size(); ++k) {
    out << r.time[k];
    for (Eigen::Index c = 0; c < r.values.cols(); ++c) out << "," << r.values(k, c);
    out << "\n";
  }
  return path;
}

// Calibrates a model to the known truck's record. `field`: the model with
// the parapets (seen on site, their effective stiffness unknown: E from
// 2.0e10 each), the bearings' restraint (from a small value), the truck's
// line and the gauges' gains as unknowns; otherwise the design model
// (pinned, no parapets) with the girders' E alone.
CalibrationResult CalibrateDeck(const std::string& file, bool field) {
  Deck d;
  d.vehicle = kControlTruck;
  d.road_seed = 3;  // the record's road (its profile measured)
  d.parapets = field;
  d.parapet_e = {2.0e10, 2.0e10};
  d.restraint = field ? 1e7 : 0;
  std::string text = DeckText(d);
  text += "calibration:\n  measured: {file: " + file +
          ", units: strain, channels: [m1, m2, m3, m4, m5, q1, q2, q3, q4, q5]}\n" +
          std::string(field ? "  channel_gains: true\n" : "") +
          "  time_shift: {initial: 0.0, bounds: [-0.05, 0.05]}\n  parameters:\n";
  if (field)
    text +=
        "    - {path: \"bridge.girders.youngs_modulus[0]\", initial: 2.0e10, bounds: [2.0e9, "
        "8.0e10]}\n"
        "    - {path: \"bridge.girders.youngs_modulus[6]\", initial: 2.0e10, bounds: [2.0e9, "
        "8.0e10]}\n"
        "    - {path: bridge.bearings.rotational_stiffness, initial: 1.0e7, bounds: [1.0e5, "
        "1.0e11]}\n"
        "    - {path: \"vehicles[0].centreline_y\", initial: 2.648, bounds: [1.8, 3.6]}\n";
  else
    text +=
        "    - {path: bridge.girders.youngs_modulus, initial: 4.058e10, bounds: [2.0e10, "
        "9.0e10]}\n";
  const CalibrationSetup s = LoadCalibration(Document(text));
  return Calibrate(s.factory, s.record, s.spec);
}

struct Scores {
  double worst_static = 0, gross = 0, dynamic = 0;
};
Scores Score(const FieldRecord& f, const IdentificationResult& id, const Config& model) {
  std::vector<double> loads;
  for (const auto& a : AxleLayoutOf(model.vehicles[0], model.bridge).axles) loads.push_back(a.load);
  Scores s;
  double gross = 0;
  const std::vector<AxleScore> scores = ScoreIdentification(f.run, id, loads);
  for (const AxleScore& a : scores) {
    s.worst_static = std::max(s.worst_static, std::abs(a.static_error));
    s.dynamic += a.dynamic_error / scores.size();
  }
  for (double l : loads) gross += l;
  s.gross = id.gross_weight / gross - 1;
  return s;
}

// Estimates the truck's line from the record, then identifies (auto).
IdentificationResult IdentifyOnItsLine(const Config& model, const MeasuredRecord& record, double* y,
                                       double* y_std) {
  KinematicsEstimate what;
  what.lateral = true;
  Config updated;
  const KinematicsResult k = EstimateAxleKinematics(model, record, what, &updated);
  *y = k.centreline_y;
  *y_std = k.centreline_y_std;
  return IdentifyForces(updated, record, IdentificationSpec{});
}

TEST(FieldDeck, CalibrateOnTheKnownTruckThenIdentify) {
  Deck built;
  built.fine = true;
  built.parapets = true;
  built.restraint = kRestraint;
  built.vehicle = kControlTruck;
  built.y = 2.648 + 0.3;
  built.road_seed = 3;
  const FieldRecord known = Record(built, 1);
  const std::string file = WriteRecord(known.record, "known_truck.csv");

  // The design model, E alone: the check must fail.
  const CalibrationResult design = CalibrateDeck(file, false);
  std::printf("design model: E %.4g, adequacy %.2f (%s)\n", design.estimate[0],
              design.adequacy.ratio, design.adequacy.adequate ? "passes" : "warns");
  EXPECT_FALSE(design.adequacy.adequate);

  const CalibrationResult cal = CalibrateDeck(file, true);
  std::printf(
      "field calibration: parapet E %.4g +- %.2g / %.4g +- %.2g (true 3e10), k %.4g +- %.2g (true "
      "%.3g), y "
      "%.4f +- %.4f (true %.3f), adequacy %.2f (%s), %d iterations\n",
      cal.estimate[0], cal.std_dev[0], cal.estimate[1], cal.std_dev[1], cal.estimate[2],
      cal.std_dev[2], kRestraint, cal.estimate[3], cal.std_dev[3], built.y, cal.adequacy.ratio,
      cal.adequacy.adequate ? "passes" : "warns", cal.iterations);
  ASSERT_EQ(cal.channel_gain.size(), kChannels.size());
  double worst_gain_z = 0;
  for (size_t c = 0; c < kChannels.size(); ++c) {
    std::printf("  gain %s %.4f +- %.4f (true %.2f)\n", kChannels[c].c_str(), cal.channel_gain[c],
                cal.channel_gain_std_dev[c], kGains[c]);
    worst_gain_z = std::max(
        worst_gain_z, std::abs(cal.channel_gain[c] - kGains[c]) / cal.channel_gain_std_dev[c]);
  }
  std::printf("  worst gain error %.2f std devs\n", worst_gain_z);
  for (const auto& w : cal.warnings) std::printf("  warning: %s\n", w.c_str());
  EXPECT_TRUE(cal.adequacy.adequate) << cal.adequacy.warning;
  EXPECT_NEAR(cal.estimate[0] / 3.0e10, 1.0, 0.05);
  EXPECT_NEAR(cal.estimate[1] / 3.0e10, 1.0, 0.05);
  EXPECT_NEAR(cal.estimate[2] / kRestraint, 1.0, 0.05);
  EXPECT_NEAR(cal.estimate[3], built.y, 0.02);
  for (size_t c = 0; c < kChannels.size(); ++c)
    EXPECT_NEAR(cal.channel_gain[c], kGains[c], 0.01) << kChannels[c];

  // The 3-axle truck 0.3 m right of its stated line 6.2.
  Deck three = built;
  three.vehicle = kThreeAxle;
  three.speed = 12.0;
  three.y = 6.2 - 0.3;
  three.road_seed = 5;
  const FieldRecord five = Record(three, 2);
  Deck model_deck;
  model_deck.vehicle = kThreeAxle;
  model_deck.speed = 12.0;
  model_deck.y = 6.2;
  model_deck.road_seed = 5;
  // Uncalibrated design model on the raw record: warns.
  const Config design_model = ParseConfig(Document(DeckText(model_deck)));
  double y = 0, y_std = 0;
  const IdentificationResult raw = IdentifyOnItsLine(design_model, five.record, &y, &y_std);
  const Scores r = Score(five, raw, design_model);
  std::printf(
      "design model: y %.3f +- %.3f, worst static %.2f%%, gross %+.2f%%, dynamic %.3f, adequacy "
      "%.2f\n",
      y, y_std, 100 * r.worst_static, 100 * r.gross, r.dynamic, raw.adequacy.ratio);
  std::printf("  warning: %s\n", raw.warning.c_str());
  EXPECT_FALSE(raw.adequacy.adequate);

  // Calibrated model, the record corrected by the calibrated gains.
  model_deck.parapets = true;
  model_deck.parapet_e = {cal.estimate[0], cal.estimate[1]};
  model_deck.restraint = cal.estimate[2];
  const Config calibrated = ParseConfig(Document(DeckText(model_deck)));
  MeasuredRecord corrected = five.record;
  CorrectChannels(&corrected, cal.channel_gain, {});
  const IdentificationResult id = IdentifyOnItsLine(calibrated, corrected, &y, &y_std);
  const Scores c = Score(five, id, calibrated);
  std::printf(
      "calibrated: y %.3f +- %.3f (true %.3f), worst static %.2f%%, gross %+.2f%%, dynamic %.3f, "
      "adequacy %.2f "
      "(%s), prior %s\n  warning: %s\n",
      y, y_std, three.y, 100 * c.worst_static, 100 * c.gross, c.dynamic, id.adequacy.ratio,
      id.adequacy.adequate ? "passes" : "warns", ForcePriorName(id.prior), id.warning.c_str());
  EXPECT_TRUE(id.adequacy.adequate) << id.adequacy.warning;
  EXPECT_NEAR(y, three.y, 0.05);
  EXPECT_LT(c.worst_static, 0.05);
  EXPECT_LT(std::abs(c.gross), 0.01);

  // Without model error: the design deck at the finer mesh (full FE), no
  // parapets, pinned, exact gauges, the same truck, road and wander.
  Deck plain = three;
  plain.parapets = false;
  plain.restraint = 0;
  const FieldRecord base = Record(plain, 2, false);
  const IdentificationResult bid = IdentifyOnItsLine(design_model, base.record, &y, &y_std);
  const Scores b = Score(base, bid, design_model);
  std::printf(
      "without model error: y %.3f +- %.3f, worst static %.2f%%, gross %+.2f%%, dynamic %.3f, "
      "adequacy %.2f; "
      "dynamic ratio %.2f\n",
      y, y_std, 100 * b.worst_static, 100 * b.gross, b.dynamic, bid.adequacy.ratio,
      c.dynamic / b.dynamic);
  EXPECT_TRUE(bid.adequacy.adequate) << bid.adequacy.warning;
  EXPECT_LT(c.dynamic, 1.3 * b.dynamic);
}

}  // namespace
}  // namespace brvean
namespace brvean {
namespace {

// The identification's discretisation check (CheckDiscretization) on the
// 3-axle truck's record of a deck without field error (56 x 20, full FE).
// The 28 x 10 model's gross weight is about 20% off there and the 42 x 15
// model's about 1% (docs/calibration.md, mesh convergence on decks): each
// check must state a gross-weight error of the size of the realised one
// (between half and three times it: a Richardson estimate from one
// refinement, not a bound), and the 28 x 10 model must be said not to be
// converged.
TEST(FieldDeck, DiscretizationCheckSaysWhenTheMeshIsTooCoarse) {
  Deck d;
  d.vehicle = kThreeAxle;
  d.speed = 12.0;
  d.y = 5.9;
  d.road_seed = 5;
  FieldRecord f;
  f.run = Simulate(ParseConfig(Document(Replace(DeckText(d), "method: modal", "method: full"))));
  f.record = MakeSyntheticRecord(f.run, kChannels, 200, 0.02, 2);
  for (const char* mesh :
       {"longitudinal: 28, transverse: 10", "longitudinal: 42, transverse: 15"}) {
    const Config model =
        ParseConfig(Document(Replace(DeckText(d), "longitudinal: 56, transverse: 20", mesh)));
    const IdentificationResult id = IdentifyForces(model, f.record, IdentificationSpec{});
    const DiscretizationCheck c = CheckDiscretization(model, f.record, IdentificationSpec{}, id);
    const Scores s = Score(f, id, model);
    double true_gross = 0;
    for (const auto& a : AxleLayoutOf(model.vehicles[0], model.bridge).axles) true_gross += a.load;
    const double stated = c.gross_weight_error / true_gross;
    std::printf("%s: gross error %+.2f%% (stated %.2f%%), worst axle %.2f%%; %s\n", mesh,
                100 * s.gross, 100 * stated, 100 * s.worst_static,
                c.warning.empty() ? "converged" : c.warning.c_str());
    EXPECT_GT(stated, 0.5 * std::abs(s.gross)) << mesh;
    EXPECT_LT(stated, 3.0 * std::abs(s.gross)) << mesh;
    if (std::string(mesh).find("28") != std::string::npos) EXPECT_FALSE(c.warning.empty());
  }
}

}  // namespace
}  // namespace brvean
