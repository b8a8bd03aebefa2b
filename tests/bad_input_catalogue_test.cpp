// The bad-input catalogue, run through the real `brvean`
// executable as a user runs it. Every case must:
//   - exit with status 2 (bad input), not crash, hang or exit 0/1;
//   - print exactly one line on stderr, containing the expected phrase and
//     naming where the problem is (the file - config, record or profile - with
//     its line or key, or the command-line option);
//   - leave the output directory as it was: the directory exists beforehand
//     with one file in it, and afterwards holds exactly that file, unchanged.
// The cases cover YAML syntax, types, unknown/duplicate/missing keys, wrong
// units, huge/negative/NaN/inf values, mesh too large for memory, vehicles off
// or wider than the deck, --set paths, measured records (missing, empty,
// ragged, NaN, non-monotonic or duplicated times, absent channels, unknown
// units), road profile files, calibration parameters and bounds,
// identification timing, spectrum inputs and sweep specifications.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "small_deck.h"
#include "test_files.h"
#include <sstream>

namespace fs = std::filesystem;

namespace {

using brvean_test::Slurp;

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t pos = s.find(from);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "mutation target not found: " << from;
    return s;
  }
  s.replace(pos, from.size(), to);
  return s;
}

// The small deck of the CLI tests, with an analysis section.
const std::string kConfig =
    brvean_test::kSmallDeck + "analysis: {time_step: 0.002, free_vibration: 0.2, method: modal}\n";

const std::string kCalibration = R"(calibration:
  measured: {file: rec.csv, units: microstrain, channels: [g1]}
  parameters:
    - {path: "vehicles[0].tire_stiffness", initial: 2.0e6, bounds: [1.0e6, 4.0e6]}
)";

const std::string kIdentification = R"(identification:
  measured: {file: rec.csv, units: si, channels: [moment:mid, g1]}
  regularization: {order: 1, weight: gcv}
  rate_hz: 100
)";

// `n` output sections 5 mm apart from x = 5 mm (YAML flow list).
std::string ManySections(int n) {
  std::string s = "sections: [";
  for (int k = 0; k < n; ++k) s += (k ? ", " : "") + std::string("{name: s") + std::to_string(k) + ", x: " + std::to_string(0.005 * (k + 1)) + "}";
  return s + "]";
}

// A beam whose spans the cases add (bridge.spans, then more keys).
const std::string kTwoSpanBeam = "bridge:\n  type: beam\n  flexural_rigidity: 1.0e10\n  mass_per_length: 5000\n";

// A record of 2 s at 100 Hz with the channels the configs above name.
std::string Record(const std::string& header = "time,moment:mid,g1") {
  std::string r = header + "\n";
  for (int k = 0; k <= 200; ++k)
    r += std::to_string(0.01 * k) + "," + std::to_string(1.0 + 0.01 * k) + "," + std::to_string(2.0 - 0.005 * k) + "\n";
  return r;
}

// The small deck's truck replaced by a 3S2 tractor-semitrailer (and one
// mutation of it).
std::string Semitrailer(const std::string& c, const std::string& from, const std::string& to) {
  const size_t begin = c.find("  - model: two_axle_3d"), end = c.find("outputs:");
  const std::string truck = R"(  - model: tractor_semitrailer_3d
    speed: 10.0
    centreline_y: 3.0
    kingpin: 4.25
    tractor: {axle_offsets: [0.0, 3.6, 4.9], axle_mass: [5500, 8500, 8500], unsprung_mass: [600, 1000, 1000],
              tire_stiffness: 1.8e6, suspension_stiffness: 6.0e5, track_width: 2.0}
    trailer: {axle_offsets: [11.6, 12.9], axle_mass: 8500, unsprung_mass: 800, tire_stiffness: 3.5e6,
              suspension_stiffness: 1.0e6, track_width: 2.0}
)";
  return c.substr(0, begin) + Replace(truck, from, to) + c.substr(end);
}

struct Case {
  std::string name;
  std::string command;                        // brvean subcommand
  std::map<std::string, std::string> files;   // written into the case directory
  std::string args;                           // after "<command> <input>"
  std::string expect;                         // phrase of the error line
  std::string where;                          // what the line must name
  std::string input = "c.yaml";               // the command's input file
};

Case Config(const std::string& name, const std::string& config, const std::string& expect,
            const std::string& where = "c.yaml:", const std::string& args = "") {
  return {name, "influence", {{"c.yaml", config}}, args, expect, where};
}

std::vector<Case> Catalogue() {
  const std::string c = kConfig;
  std::vector<Case> k = {
      // ---- config: YAML, keys, types, values, units
      Config("yaml_syntax", Replace(c, "y: [1.0, 3.0, 5.0]", "y: [1.0, 3.0, 5.0"), "YAML syntax error"),
      Config("yaml_tab_indent", Replace(c, "  span: 12.0", "\tspan: 12.0"), "YAML syntax error"),
      Config("yaml_bad_escape", Replace(c, "title: small deck", "title: \"small\\q deck\""), "YAML syntax error"),
      Config("binary_garbage", std::string("\x01\x02\xff\xfe\x00garbage", 12), "c.yaml"),
      Config("unknown_key_hint", Replace(c, "span: 12.0", "spna: 12.0"), "did you mean 'span'", "c.yaml:4: bridge.spna"),
      Config("unknown_top_key", "colour: red\n" + c, "colour", "c.yaml:1"),
      Config("missing_key", Replace(c, "  span: 12.0\n", ""), "bridge.span: required key is missing"),
      Config("wrong_type", Replace(c, "span: 12.0", "span: twelve"), "bridge.span: expected a number", "c.yaml:4:"),
      Config("list_for_scalar", Replace(c, "span: 12.0", "span: [12.0]"), "bridge.span"),
      Config("negative_thickness", Replace(c, "thickness: 0.2", "thickness: -0.2"), "bridge.deck.thickness", "c.yaml:6:"),
      Config("huge_span", Replace(c, "span: 12.0", "span: 1.0e9"), "bridge.span"),
      Config("negative_speed", Replace(c, "speed: 10.0", "speed: -10.0"), "vehicles[0].speed"),
      Config("poisson_out_of_range", Replace(c, "poisson_ratio: 0.2", "poisson_ratio: 0.5"), "poisson_ratio"),
      Config("nan_value", Replace(c, "youngs_modulus: 3.0e10, poisson", "youngs_modulus: .nan, poisson"), "finite"),
      Config("inf_value", Replace(c, "span: 12.0", "span: .inf"), "finite"),
      Config("wrong_unit_gpa", Replace(c, "youngs_modulus: 3.0e10, poisson", "youngs_modulus: 30, poisson"),
             "SI units expected"),
      Config("wrong_unit_tonnes_per_m3", Replace(c, "density: 2400}", "density: 2.4}"), "SI units expected (kg/m^3)",
             "bridge.deck.density"),
      Config("duplicate_key", Replace(c, "  span: 12.0\n", "  span: 12.0\n  span: 13.0\n"), "duplicate key"),
      Config("girder_off_deck", Replace(c, "y: [1.0, 3.0, 5.0]", "y: [1.0, 3.0, 7.0]"), "bridge.girders.y[2]"),
      Config("list_wrong_length", Replace(c, "area: 0.3", "area: [0.3, 0.3]"), "expected 3 values (one per girder)"),
      Config("torsion_both", Replace(c, "torsion_ratio: 0.1", "torsion_ratio: 0.1\n    torsion_constant: 0.01"),
             "not both"),
      Config("mesh_zero", Replace(c, "longitudinal: 12", "longitudinal: 0"), "bridge.mesh.longitudinal"),
      Config("mesh_fraction", Replace(c, "longitudinal: 12", "longitudinal: 12.5"), "whole number"),
      Config("mesh_too_large",
             Replace(Replace(c, "longitudinal: 12", "longitudinal: 90000"), "transverse: 6", "transverse: 9000"),
             "GB for its factorization", "bridge.mesh"),
      // lines that outputs add count. 200 x 100 alone is about
      // 201 x 104 nodes x 42 kB = 0.9 GB; 2000 sections add 2000 x lines:
      // 2201 x 104 x 42 kB = 9.7 GB, over the 8 GB limit.
      Config("mesh_too_large_with_output_lines",
             Replace(Replace(Replace(c, "longitudinal: 12", "longitudinal: 200"), "transverse: 6", "transverse: 100"),
                     "sections: [{name: mid, x: 6.0}]", ManySections(2000)),
             "(with the outputs' and girders' lines) would need about 10 GB", "bridge.mesh"),
      Config("vehicle_off_deck", Replace(c, "centreline_y: 3.0", "centreline_y: 0.5"), "off the deck"),
      Config("vehicle_wider_than_deck", Replace(c, "track_width: 2.0", "track_width: 6.5"), "vehicles[0]"),
      Config("unknown_vehicle_model", Replace(c, "model: two_axle_3d", "model: three_axle"), "is not one of"),
      // ---- traffic
      Config("direction_unknown", Replace(c, "    speed: 10.0", "    speed: 10.0\n    direction: sideways"),
             "is not one of", "vehicles[0].direction"),
      Config("rigid_truck_offsets_not_increasing",
             Replace(Replace(c, "model: two_axle_3d", "model: rigid_truck_3d"), "axle_spacing: 4.0",
                     "axle_offsets: [0.0, 4.0, 3.0]"),
             "offsets must increase strictly", "vehicles[0].axle_offsets"),
      Config("rigid_truck_list_wrong_length",
             Replace(Replace(c, "model: two_axle_3d", "model: rigid_truck_3d"), "axle_spacing: 4.0",
                     "axle_offsets: [0.0, 4.0, 5.3]"),
             "expected 3 values (one per axle)", "vehicles[0].axle_mass"),
      Config("acceleration_out_of_range", Replace(c, "    speed: 10.0", "    speed: 10.0\n    acceleration: -25"),
             "m/s^2 along the direction of travel", "vehicles[0].acceleration"),
      Config("axle_hop_without_axles",
             kTwoSpanBeam + "  span: 10.0\nvehicles: [{model: sprung_mass, mass: 1000, stiffness: 1.0e6, speed: 10, "
                            "axle_hop: true}]\noutputs: {sections: [{name: m, x: 5.0}]}\n",
             "needs a rigid-body truck", "vehicles[0].axle_hop"),
      Config("speed_profile_with_speed", Replace(c, "    speed: 10.0", "    speed: 10.0\n    speed_profile: [[0, 10], [5, 8]]"),
             "not with speed_profile", "vehicles[0].speed"),
      Config("speed_profile_descending", Replace(c, "    speed: 10.0", "    speed_profile: [[5, 10], [0, 8]]"),
             "must be ascending", "vehicles[0].speed_profile[1]"),
      Config("speed_profile_zero_inside", Replace(c, "    speed: 10.0", "    speed_profile: [[0, 10], [3, 0], [6, 5]]"),
             "only the last speed may be 0", "vehicles[0].speed_profile[1]"),
      Config("speed_profile_not_pairs", Replace(c, "    speed: 10.0", "    speed_profile: [[0, 10, 3], [6, 5]]"),
             "expected [x, speed]", "vehicles[0].speed_profile[0]"),
      // ---- articulated and damped vehicles, road filters
      Config("semitrailer_kingpin_behind_trailer_axles", Semitrailer(c, "kingpin: 4.25", "kingpin: 12.0"),
             "ahead of the trailer's first axle", "vehicles[0].kingpin"),
      Config("semitrailer_trailer_body_mass", Semitrailer(c, "trailer: {", "trailer: {body_mass: 9000, "),
             "unknown key", "vehicles[0].trailer.body_mass"),
      Config("semitrailer_tractor_too_heavy", Semitrailer(c, "tractor: {", "tractor: {body_mass: 30000, "),
             "so that the kingpin carries a load", "vehicles[0].tractor.body_mass"),
      Config("semitrailer_one_tractor_axle",
             Semitrailer(c, "tractor: {axle_offsets: [0.0, 3.6, 4.9]", "tractor: {axle_offsets: [0.0]"),
             "expected 2 to 8 axles", "vehicles[0].tractor.axle_offsets"),
      Config("negative_damping", Replace(c, "    interleaf_friction: 0.1", "    suspension_damping: -5"),
             "vehicles[0].suspension_damping"),
      Config("tyre_patch_too_long",
             Replace(c, "vehicles:", "road: {roughness: {model: iso8608, class: B, tyre_patch: 3.0}}\nvehicles:"),
             "the tyre's contact length", "road.roughness.tyre_patch"),
      Config("random_level_with_gd0",
             Replace(c, "vehicles:",
                     "road: {roughness: {model: iso8608, class: B, gd0: 1.0e-5, random_level: true}}\nvehicles:"),
             "not with gd0 given", "road.roughness.random_level"),
      Config("vehicle_include_missing", Replace(c, "  - model: two_axle_3d\n", "  - include: nowhere.yaml\n"),
             "vehicle file not found", "vehicles[0].include"),
      Config("rigid_truck_with_axle_spacing", Replace(c, "model: two_axle_3d", "model: rigid_truck_3d"),
             "not used by vehicle model rigid_truck_3d", "vehicles[0].axle_spacing"),
      Config("unsprung_too_heavy", Replace(c, "unsprung_mass: [400, 600]", "unsprung_mass: [6000, 600]"),
             "unsprung_mass"),
      Config("output_beyond_span", Replace(c, "sections: [{name: mid, x: 6.0}]", "sections: [{name: mid, x: 16.0}]"),
             "outputs.sections[0].x"),
      Config("gauge_bad_girder", Replace(c, "girders: all}", "girders: [4]}"), "outputs.gauges[0].girders[0]"),
      Config("duplicate_output_name",
             Replace(c, "sections: [{name: mid, x: 6.0}]", "sections: [{name: mid, x: 6.0}, {name: mid, x: 3.0}]"),
             "used twice"),
      Config("negative_time_step", Replace(c, "time_step: 0.002", "time_step: -0.002"), "analysis.time_step"),
      Config("unknown_method", Replace(c, "method: modal", "method: exact"), "analysis.method"),
      Config("beam_with_slab_key",
             "bridge: {type: beam, span: 10, flexural_rigidity: 1e9, mass_per_length: 1000, width: 3}\n",
             "not used by bridge type beam"),
      // ---- spans, bearings, accelerations, reactions
      Config("span_and_spans", Replace(c, "span: 12.0", "span: 12.0\n  spans: [6.0, 6.0]"),
             "give span (one span) or spans (a list of span lengths), not both", "bridge.spans"),
      Config("skew_out_of_range", Replace(c, "span: 12.0", "span: 12.0\n  skew: 70"), "|skew| <= 60", "bridge.skew"),
      Config("output_off_the_skewed_deck",
             Replace(Replace(c, "span: 12.0", "span: 12.0\n  skew: 30"), "deflections: [{name: mid, x: 6.0, y: 3.0}]",
                     "deflections: [{name: mid, x: 0.2, y: 5.5}]"),
             "is off the skewed deck", "outputs.deflections[0].x"),
      Config("bearings_lists_per_line_wrong_count",
             Replace(c, "span: 12.0", "spans: [6.0, 6.0]\n  bearings: {stiffness: [[1.0e9, 1.0e9, 1.0e9], [1.0e9, 1.0e9, 1.0e9]]}"),
             "one list per support line (3)", "bridge.bearings.stiffness"),
      Config("bearings_per_girder_wrong_count",
             Replace(c, "span: 12.0", "span: 12.0\n  bearings: {stiffness: [[1.0e9, 1.0e9], [1.0e9, 1.0e9, 1.0e9]]}"),
             "one bearing per girder (3)", "bridge.bearings.stiffness[0]"),
      Config("bearing_list_not_a_list",
             Replace(c, "span: 12.0", "span: 12.0\n  bearings: {stiffness: [[1.0e9, 1.0e9, 1.0e9], 2.0e9]}"),
             "expected a list of bearing stiffnesses", "bridge.bearings.stiffness[1]"),
      // ---- road features
      Config("feature_unknown_type", kTwoSpanBeam + "  span: 20.0\nroad: {features: [{type: pothole, x: 3.0}]}\n",
             "is not one of", "road.features[0].type"),
      Config("feature_step_with_length",
             kTwoSpanBeam + "  span: 20.0\nroad: {features: [{type: step, x: 3.0, height: 0.01, length: 1.0}]}\n",
             "unknown key", "road.features[0].length"),
      Config("feature_bump_without_length",
             kTwoSpanBeam + "  span: 20.0\nroad: {features: [{type: bump, x: 3.0, height: 0.02}]}\n",
             "required key is missing", "road.features[0].length"),
      Config("feature_height_in_mm",
             kTwoSpanBeam + "  span: 20.0\nroad: {features: [{type: bump, x: 3.0, length: 1.0, height: 20}]}\n",
             "must be in [-0.5, 0.5]", "road.features[0].height"),
      // ---- rotational restraint of the supports
      Config("rotational_negative", kTwoSpanBeam + "  span: 20.0\n  bearings: {rotational_stiffness: -1.0e9}\n",
             "must be in [0", "bridge.bearings.rotational_stiffness"),
      Config("rotational_not_a_number", kTwoSpanBeam + "  span: 20.0\n  bearings: {rotational_stiffness: stiff}\n",
             "expected a number", "bridge.bearings.rotational_stiffness"),
      Config("rotational_per_line_wrong_count",
             kTwoSpanBeam + "  spans: [10.0, 10.0]\n  bearings: {rotational_stiffness: [1.0e9, .inf]}\n",
             "one per support line (3)", "bridge.bearings.rotational_stiffness"),
      Config("rotational_per_girder_on_a_beam",
             kTwoSpanBeam + "  span: 20.0\n  bearings: {rotational_stiffness: [[1.0e9], [1.0e9]]}\n",
             "needs a slab_on_girder deck", "bridge.bearings.rotational_stiffness"),
      Config("rotational_per_girder_wrong_count",
             Replace(c, "span: 12.0", "span: 12.0\n  bearings: {rotational_stiffness: [[1.0e9, 1.0e9], [1.0e9, 1.0e9, 1.0e9]]}"),
             "one value per girder (3)", "bridge.bearings.rotational_stiffness[0]"),
      Config("bearings_empty", kTwoSpanBeam + "  span: 20.0\n  bearings: {}\n",
             "stiffness (vertical, N/m) or rotational_stiffness", "bridge.bearings"),
      Config("spans_negative", kTwoSpanBeam + "  spans: [10.0, -5.0]\n", "SI units expected (m)", "bridge.spans[1]"),
      Config("bearings_per_line_wrong_count", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  bearings: {stiffness: [1.0e9, 1.0e9]}\n",
             "one per support line (3)", "bridge.bearings.stiffness"),
      Config("bearings_in_wrong_units", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  bearings: {stiffness: 2.0}\n",
             "SI units expected (N/m per bearing)", "bridge.bearings.stiffness"),
      Config("continuity_unknown", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  continuity: hinged\n", "is not one of",
             "bridge.continuity"),
      Config("reaction_on_missing_support",
             kTwoSpanBeam + "  spans: [10.0, 10.0]\noutputs: {reactions: [{name: r, support: 3}]}\n", "outputs.reactions[0].support"),
      Config("reaction_without_support", kTwoSpanBeam + "  spans: [10.0, 10.0]\noutputs: {reactions: [{name: r}]}\n",
             "required key is missing", "outputs.reactions[0].support"),
      Config("reaction_on_a_missing_deck_support",
             Replace(c, "sections: [{name: mid, x: 6.0}]", "reactions: [{name: r, support: 2}]"),
             "support", "outputs.reactions[0].support"),
      Config("acceleration_off_the_bridge", kTwoSpanBeam + "  spans: [10.0, 10.0]\noutputs: {accelerations: [{name: a, x: 25.0}]}\n",
             "on the span", "outputs.accelerations[0].x"),
      Config("segment_beyond_the_bridge", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  segments: [{from: 15, to: 25, stiffness_factor: 0.8}]\n",
             "on the bridge", "bridge.segments[0].to"),
      Config("segment_backwards", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  segments: [{from: 8, to: 5, stiffness_factor: 0.8}]\n",
             "must be greater than from", "bridge.segments[0].to"),
      Config("segment_factor_zero", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  segments: [{from: 5, to: 8, stiffness_factor: 0}]\n",
             "a multiplier of EI", "bridge.segments[0].stiffness_factor"),
      Config("segment_mass_factor_zero", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  segments: [{from: 5, to: 8, mass_factor: 0}]\n",
             "a multiplier of the mass", "bridge.segments[0].mass_factor"),
      Config("segment_without_factor", kTwoSpanBeam + "  spans: [10.0, 10.0]\n  segments: [{from: 5, to: 8}]\n",
             "needs stiffness_factor or mass_factor", "bridge.segments[0].stiffness_factor"),
      Config("support_twist_unknown", Replace(c, "span: 12.0", "span: 12.0\n  support_twist: loose"), "is not one of",
             "bridge.support_twist"),
      Config("shear_off_the_bridge", kTwoSpanBeam + "  spans: [10.0, 10.0]\noutputs: {shears: [{name: v, x: 25.0}]}\n",
             "on the span", "outputs.shears[0].x"),
      Config("rotation_off_the_deck",
             Replace(c, "  sections: [{name: mid, x: 6.0}]", "  sections: [{name: mid, x: 6.0}]\n  rotations: [{name: r, x: 6.0, y: 7.0}]"),
             "on the deck: 0 <= y <= width", "outputs.rotations[0].y"),
      Config("diaphragm_off_the_bridge",
             Replace(c, "span: 12.0", "span: 12.0\n  diaphragms: [{x: 15, area: 0.3, inertia: 0.02, eccentricity: 0.5, "
                                      "youngs_modulus: 3.0e10, density: 2500}]"),
             "on the bridge", "bridge.diaphragms[0].x"),
      Config("diaphragm_missing_inertia",
             Replace(c, "span: 12.0", "span: 12.0\n  diaphragms: [{x: 6, area: 0.3, eccentricity: 0.5, "
                                      "youngs_modulus: 3.0e10, density: 2500}]"),
             "required key is missing", "bridge.diaphragms[0].inertia"),
      Config("diaphragm_on_a_beam", kTwoSpanBeam + "  span: 10.0\n  diaphragms: []\n", "not used by bridge type beam",
             "bridge.diaphragms"),
      Config("not_a_mapping", "- just\n- a list\n", "YAML mapping"),
      Config("empty_file", "", "empty"),
      Config("whitespace_file", "  \n\n", "empty"),
      // ---- command line
      Config("set_unknown_path", c, "does not exist", "bridge.deck.thicknes", "--set bridge.deck.thicknes.x=3"),
      Config("set_malformed", c, "expected PATH=VALUE", "bridge.span", "--set bridge.span"),
      Config("set_bad_value", c, "(--set): bridge.span: expected a number", "c.yaml", "--set bridge.span=abc"),
      Config("set_bad_index", c, "vehicles[3]", "vehicles[3]", "--set vehicles[3].speed=5"),
      Config("set_huge_index", c, "index must be a whole number", "--set", "--set vehicles[99999999999].speed=5"),
      Config("unknown_cli_option", c, "frobnicate", "--frobnicate", "--frobnicate"),
      {"missing_config_file", "influence", {}, "", "config file not found", "nope.yaml", "nope.yaml"},
      {"config_is_directory", "influence", {{"d/x", ""}}, "", "is a directory", "d", "d"},
      // ---- road profile files (simulate)
      {"profile_missing", "simulate", {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}}, "",
       "not found", "c.yaml"},
      {"profile_empty", "simulate", {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}, {"p.csv", ""}},
       "", "empty", "p.csv"},
      {"profile_nan", "simulate",
       {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}, {"p.csv", "x,elevation\n0,0\n1,nan\n"}},
       "", "not finite", "p.csv:3"},
      {"profile_no_elevation", "simulate",
       {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}, {"p.csv", "x,z\n0,0\n1,0\n"}}, "",
       "no column 'elevation'", "p.csv"},
      {"profile_not_increasing", "simulate",
       {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}, {"p.csv", "x,elevation\n0,0\n-1,0\n"}},
       "", "must increase strictly", "p.csv:3"},
      {"profile_ragged", "simulate",
       {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}, {"p.csv", "x,elevation\n0,0\n1\n"}}, "",
       "row has 1 values", "p.csv:3"},
      // ---- measured records and calibration parameters (calibrate)
  };
  const std::string cal = c + kCalibration;
  auto Cal = [&](const std::string& name, const std::string& config, const std::string& record,
                 const std::string& expect, const std::string& where) {
    Case x{name, "calibrate", {{"c.yaml", config}}, "", expect, where};
    if (!record.empty()) x.files["rec.csv"] = record;
    return x;
  };
  const std::string rec = Record();
  const std::vector<Case> calibration = {
      Cal("record_missing", cal, "", "not found", "c.yaml"),
      Cal("record_empty", cal, "\n", "empty", "rec.csv"),
      Cal("record_header_only", cal, "time,g1\n", "no data rows", "rec.csv"),
      Cal("record_ragged", cal, "time,g1\n0,1\n0.01,2,3\n", "row has 3 values", "rec.csv:3"),
      Cal("record_nan", cal, "time,g1\n0,1\n0.01,nan\n", "not finite", "rec.csv:3"),
      Cal("record_inf", cal, "time,g1\n0,1\n0.01,-inf\n", "not finite", "rec.csv:3"),
      Cal("record_text_cell", cal, "time,g1\n0,1\n0.01,1.2.3\n", "not a number", "rec.csv:3"),
      Cal("record_time_backwards", cal, "time,g1\n0,1\n0.02,2\n0.01,3\n", "must increase strictly", "rec.csv:4"),
      Cal("record_time_duplicated", cal, "time,g1\n0,1\n0.01,2\n0.01,3\n", "must increase strictly", "rec.csv:4"),
      Cal("record_no_time", cal, "t,g1\n0,1\n0.01,2\n", "no column 'time'", "rec.csv"),
      Cal("channel_absent_in_record", cal, "time,g2\n0,1\n0.01,2\n", "no column 'g1'", "rec.csv"),
      Cal("channel_not_an_output", Replace(cal, "channels: [g1]", "channels: [g9]"), rec, "'g9' is not an output",
          "c.yaml"),
      Cal("units_unknown", Replace(cal, "units: microstrain", "units: kN"), rec, "is not one of", "units"),
      Cal("path_no_value", Replace(cal, "vehicles[0].tire_stiffness", "vehicles[0].tyre_stiffness"), rec,
          "names no numeric value", "c.yaml"),
      Cal("path_not_numeric", Replace(cal, "vehicles[0].tire_stiffness", "vehicles[0].model"), rec,
          "names no numeric value", "c.yaml"),
      Cal("bounds_inverted", Replace(cal, "bounds: [1.0e6, 4.0e6]", "bounds: [4.0e6, 1.0e6]"), rec, "lower < upper",
          "c.yaml"),
      Cal("initial_outside_bounds", Replace(cal, "initial: 2.0e6", "initial: 5.0e6"), rec, "must lie within bounds",
          "c.yaml"),
      Cal("bound_invalid_value", Replace(cal, "bounds: [1.0e6, 4.0e6]", "bounds: [1.0, 4.0e6]"), rec,
          "at a calibration bound", "c.yaml (calibration.parameters): vehicles[0].tire_stiffness"),
      Cal("calibration_unknown_key", Replace(cal, "  parameters:", "  paramters: []\n  parameters:"), rec,
          "did you mean 'parameters'", "c.yaml"),
      Cal("loss_without_scale", cal + "  loss: {type: huber}\n", rec, "needs a scale", "c.yaml"),
      Cal("unknown_profile_jacobian", cal + "  profile_jacobian: adjoint\n", rec, "is not one of", "c.yaml"),
      Cal("unknown_bridge_jacobian", cal + "  bridge_jacobian: adjoint\n", rec, "is not one of", "c.yaml"),
      Cal("no_calibration_section", c, rec, "calibration: required key is missing", "c.yaml"),
      Cal("channel_gains_not_a_flag", cal + "  channel_gains: maybe\n", rec, "channel_gains", "c.yaml"),
      Cal("channel_gain_std_without_gains", cal + "  channel_gain_std: 0.05\n", rec, "applies with channel_gains",
          "c.yaml"),
      Cal("channel_gain_std_out_of_range", cal + "  channel_gains: true\n  channel_gain_std: 2.0\n", rec,
          "must be in (0, 0.5]", "c.yaml"),
  };
  k.insert(k.end(), calibration.begin(), calibration.end());
  // ---- identification (identify)
  const std::string id = c + kIdentification;
  k.push_back({"identify_never_on_span", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set vehicles[0].entry_time=100", "is never on the span", "c.yaml"});
  std::string nonuniform = rec;
  nonuniform.insert(nonuniform.find('\n', nonuniform.find('\n', nonuniform.find('\n') + 1) + 1) + 1,
                    "0.0150,1,1\n");
  // a dense system of the whole record (a 1000 s record at
  // 1 kHz reached 15.7 GB and was killed). Here 40 s at 1 kHz and a truck at
  // 1 m/s: each axle is 12 s on the 12 m span, so about 2 x 12000 unknowns:
  // 8 B x 15 x 24000^2 = 69 GB, over the 8 GB limit.
  std::string long_record = "time,moment:mid,g1\n";
  // (values that vary: a constant channel is left out as dead before the size check)
  for (int k = 0; k <= 40000; ++k)
    long_record += std::to_string(0.001 * k) + "," + std::to_string(1 + k % 7) + "," + std::to_string(2 + k % 5) + "\n";
  k.push_back({"identify_system_too_large", "identify", {{"c.yaml", id}, {"rec.csv", long_record}},
               "--set vehicles[0].speed=1 --set identification.rate_hz=1000", "would hold dense matrices",
               "rec.csv"});
  // The known-vehicle prior simulates the vehicle on other roads of the
  // config's roughness: a road without one (the small deck has none) is
  // refused, and `roads` belongs to that prior alone.
  const std::string known = Replace(id, "regularization: {order: 1, weight: gcv}", "regularization: {prior: known_vehicle}");
  k.push_back({"identify_known_vehicle_without_roughness", "identify", {{"c.yaml", known}, {"rec.csv", rec}}, "",
               "the known-vehicle prior simulates the vehicle on other roads", "c.yaml"});
  k.push_back({"identify_roads_for_another_prior", "identify",
               {{"c.yaml", Replace(id, "regularization: {order: 1, weight: gcv}", "regularization: {prior: vehicle, roads: 4}")},
                {"rec.csv", rec}},
               "", "applies to prior: known_vehicle", "c.yaml"});
  k.push_back({"identify_known_vehicle_roads_zero", "identify",
               {{"c.yaml", Replace(id, "regularization: {order: 1, weight: gcv}", "regularization: {prior: known_vehicle, roads: 0}")},
                {"rec.csv", rec}},
               "", "roads", "c.yaml"});
  // road_classes: ISO 8608 classes, for that prior, on an ISO 8608 road
  // (the small deck has none: the loader says so before any work).
  k.push_back({"identify_road_classes_for_another_prior", "identify",
               {{"c.yaml", Replace(id, "regularization: {order: 1, weight: gcv}",
                                   "regularization: {prior: vehicle, road_classes: [A, B]}")},
                {"rec.csv", rec}},
               "", "road_classes: applies to prior: known_vehicle", "c.yaml"});
  k.push_back({"identify_road_classes_without_iso_road", "identify",
               {{"c.yaml", Replace(id, "regularization: {order: 1, weight: gcv}",
                                   "regularization: {prior: known_vehicle, road_classes: [A, B]}")},
                {"rec.csv", rec}},
               "", "needs road.roughness.model: iso8608", "c.yaml"});
  k.push_back({"identify_road_classes_not_a_class", "identify",
               {{"c.yaml", Replace(Replace(id, "regularization: {order: 1, weight: gcv}",
                                           "regularization: {prior: known_vehicle, road_classes: [B, Z]}"),
                                   "vehicles:", "road: {roughness: {model: iso8608, class: B}}\nvehicles:")},
                {"rec.csv", rec}},
               "", "'Z' is not an ISO 8608 class", "c.yaml"});
  k.push_back({"identify_road_classes_twice", "identify",
               {{"c.yaml", Replace(Replace(id, "regularization: {order: 1, weight: gcv}",
                                           "regularization: {prior: known_vehicle, road_classes: [B, C, B]}"),
                                   "vehicles:", "road: {roughness: {model: iso8608, class: B}}\nvehicles:")},
                {"rec.csv", rec}},
               "", "class B is given twice", "c.yaml"});
  k.push_back({"identify_accelerometers_only", "identify",
               {{"c.yaml", Replace(Replace(id, "channels: [moment:mid, g1]", "channels: [acc]"),
                                   "gauges:", "accelerations: [{name: acc, x: 6.0, y: 3.0}]\n  gauges:")},
                {"rec.csv", Record("time,moment:mid,acc")}},
               "", "needs at least one channel with a static response", "rec.csv"});
  k.push_back({"identify_time_not_uniform", "identify", {{"c.yaml", id}, {"rec.csv", nonuniform}}, "", "not uniform",
               "rec.csv"});
  k.push_back({"identify_channel_ambiguous", "identify",
               {{"c.yaml", Replace(id, "channels: [moment:mid, g1]", "channels: [mid, g1]")}, {"rec.csv", rec}}, "",
               "'mid' names more than one output; write moment:mid or deflection:mid",
               "identification.measured.channels[0]"});
  k.push_back({"identify_discrepancy_without_noise", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.weight=discrepancy", "discrepancy needs the records' noise",
               "identification.regularization.weight"});
  k.push_back({"identify_unknown_scale", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.scale=dlc", "is not one of",
               "identification.regularization.scale"});
  k.push_back({"identify_negative_correlation_time", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.correlation_time=-0.03", "s (0 = off)",
               "identification.regularization.correlation_time"});
  k.push_back({"identify_unknown_prior", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.prior=kalman", "is not one of",
               "identification.regularization.prior"});
  k.push_back({"identify_smooth_key_with_spectral_prior", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.prior=spectral", "applies to prior: smooth or auto",
               "identification.regularization.order"});
  k.push_back({"identify_smooth_key_with_vehicle_prior", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.prior=vehicle", "hyperparameters come from the evidence",
               "identification.regularization.order"});
  k.push_back({"identify_max_frequency_with_smooth_prior", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.max_frequency=20", "applies to prior: spectral or auto",
               "identification.regularization.max_frequency"});
  k.push_back({"identify_max_frequency_above_nyquist", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.regularization.prior=auto --set identification.regularization.max_frequency=5000",
               "Nyquist", "identification.regularization.max_frequency"});
  k.push_back({"identify_unknown_method", "identify", {{"c.yaml", id + "  method: kalman\n"}, {"rec.csv", rec}}, "",
               "is not one of", "identification.method"});
  k.push_back({"identify_estimate_unknown", "identify",
               {{"c.yaml", id + "  estimate: [speed, weight]\n"}, {"rec.csv", rec}}, "",
               "'weight' is not one of speed, spacing, entry_time", "identification.estimate[1]"});
  k.push_back({"identify_estimate_lateral_on_a_beam", "identify",
               {{"c.yaml",
                 "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.4e10, mass_per_length: 8600, bottom_fibre: "
                 "0.6, mesh: {longitudinal: 20}}\n"
                 "outputs: {sections: [{name: mid, x: 10.0}], gauges: [{name: g1, x: 5.0}]}\n"
                 "vehicles: [{model: moving_force, speed: 10, axle_load: [5e4], axle_offsets: [0]}]\n"
                 "analysis: {time_step: 0.01}\n" + kIdentification + "  estimate: [lateral]\n"},
                {"rec.csv", rec}},
               "", "lateral needs a slab_on_girder deck", "identification.estimate[0]"});
  k.push_back({"identify_estimate_not_list", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.estimate=speed", "expected a list", "(--set): identification.estimate"});
  std::string dead_record = "time,moment:mid,g1\n";
  for (int k = 0; k <= 50; ++k) dead_record += std::to_string(0.01 * k) + ",3,4\n";
  k.push_back({"identify_every_channel_dead", "identify", {{"c.yaml", id}, {"rec.csv", dead_record}}, "",
               "no usable channel", "rec.csv"});
  k.push_back({"identify_baseline_unknown", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.measured.baseline=quadratic", "is not one of",
               "identification.measured.baseline"});
  k.push_back({"identify_gains_count", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.measured.gains=[1.0,1.0,1.0]", "values (one per channel), got 3",
               "identification.measured.gains"});
  k.push_back({"identify_gain_zero", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.measured.gains=0", "a gain near 1", "identification.measured.gains"});
  k.push_back({"identify_offset_not_a_number", "identify", {{"c.yaml", id}, {"rec.csv", rec}},
               "--set identification.measured.offsets=zero", "", "identification.measured.offsets"});
  k.push_back({"identify_discretization_check_moses", "identify",
               {{"c.yaml", id + "  method: moses\n  discretization_check: true\n"}, {"rec.csv", rec}}, "",
               "applies to method: tikhonov", "identification.discretization_check"});
  k.push_back({"identify_lines_not_for_tikhonov", "identify",
               {{"c.yaml", id + "  influence_lines: calibrate\n"}, {"rec.csv", rec}}, "", "only used by method: moses",
               "identification.influence_lines"});
  k.push_back({"identify_lines_file_missing", "identify",
               {{"c.yaml", id + "  method: moses\n  influence_lines: il.csv\n"}, {"rec.csv", rec}}, "",
               "is not model, calibrate or an existing influence_lines.csv", "identification.influence_lines"});
  k.push_back({"identify_lines_wrong_extent", "identify",
               {{"c.yaml", id + "  method: moses\n  influence_lines: il.csv\n"}, {"rec.csv", rec},
                {"il.csv", "x,moment:mid,g1\n0,0,0\n5,1,1\n10,0,0\n"}},
               "", "must run from 0 to the span", "il.csv"});
  // ---- spectrum of a time history
  auto Spec = [](const std::string& name, const std::string& csv, const std::string& expect,
                 const std::string& where, const std::string& args = "") {
    return Case{name, "spectrum", {{"h.csv", csv}}, args, expect, where, "h.csv"};
  };
  const std::string h = "time,a\n0,1\n0.1,2\n0.2,1\n0.3,1\n0.4,1\n0.5,1\n0.6,1\n0.7,1\n";
  const std::vector<Case> spectrum = {
      Spec("history_empty", "", "empty", "h.csv"),
      Spec("history_no_rows", "time,a\n", "no data rows", "h.csv"),
      Spec("history_ragged", "time,a\n0,1\n0.1,2,3\n", "row has 3 values", "h.csv:3"),
      Spec("history_nan", "time,a\n0,1\n0.1,nan\n", "not finite", "h.csv:3"),
      Spec("history_not_increasing", Replace(h, "0.1,2\n0.2,1", "0.2,2\n0.1,1"), "must increase strictly", "h.csv:4"),
      Spec("history_no_time", Replace(h, "time,a", "t,a"), "no column 'time'", "h.csv"),
      Spec("history_not_uniform", Replace(h, "0.4,1", "0.45,1"), "not uniform", "h.csv"),
      Spec("history_column_absent", h, "no column 'b'", "h.csv", "--column b"),
      Spec("history_empty_header_cell", "time,,a\n0,1,2\n", "empty column name", "h.csv:1"),
  };
  k.insert(k.end(), spectrum.begin(), spectrum.end());
  // ---- hostile files, numerical extremes, options
  const std::string long_name(300, 'n');
  std::string milliseconds = "time,g1\n", late_gap = "time,a\n";  // time in ms; a gap at row 40 (line 42)
  for (int k = 0; k <= 200; ++k) milliseconds += std::to_string(10 * k) + "," + std::to_string(1.0 + 0.01 * k) + "\n";
  for (int k = 0; k < 60; ++k) late_gap += std::to_string(0.1 * k + (k >= 40 ? 0.1 : 0.0)) + ",1\n";
  const std::vector<Case> hostile = {
      {"config_fifo", "influence", {{"c.yaml", "<fifo>"}}, "", "not a regular file", "c.yaml"},
      {"config_symlink_loop", "influence", {{"c.yaml", "<symlink:c.yaml>"}}, "", "symbolic links", "c.yaml"},
      {"config_name_too_long", "influence", {}, "", "too long", long_name, long_name + ".yaml"},
      {"config_too_large", "influence", {{"c.yaml", "<bytes:17000000>"}}, "", "more than 16 MB", "c.yaml"},
      Config("config_second_document", c + "---\ntitle: another\n", "a second YAML document", "c.yaml:"),
      Config("config_latin1_title", Replace(c, "title: small deck", "title: pont \xe9troit"), "not UTF-8 text (byte 0xE9)",
             "c.yaml:1:"),
      Config("config_null_optional", Replace(c, "free_vibration: 0.2", "free_vibration: null"),
             "has no value (null)", "analysis.free_vibration"),
      Config("influence_step_overflow", c, "load positions (more than 1e7)", "--step", "--step 1e-10"),
      {"simulate_crawl_speed", "simulate", {{"c.yaml", c}}, "--set vehicles[0].speed=1e-6",
       "the run would take", "analysis.time_step"},
      {"simulate_tiny_time_step", "simulate", {{"c.yaml", kConfig}}, "--set analysis.time_step=1e-9",
       "the run would take", "analysis.time_step"},
      {"simulate_histories_too_large", "simulate", {{"c.yaml", kConfig}}, "--set vehicles[0].speed=0.002",
       "GB of histories", "analysis.time_step"},
      {"profile_symlink_loop", "simulate",
       {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}, {"p.csv", "<symlink:p.csv>"}}, "",
       "symbolic links", "road.roughness.file"},
      {"profile_fifo", "simulate",
       {{"c.yaml", c + "road: {roughness: {model: profile, file: p.csv}}\n"}, {"p.csv", "<fifo>"}}, "",
       "not a regular file", "road.roughness.file"},
      Cal("record_cr_line_ends", cal, "time,g1\r0,1\r0.01,2\r", "CR alone", "rec.csv"),
      Cal("record_comment_line", cal, "time,g1\n# from the logger\n0,1\n0.01,2\n", "starting with '#'",
          "rec.csv:2"),
      Cal("record_nul_in_number", cal, std::string("time,g1\n0,1\n0.01,2\0" "5\n", 22), "a NUL byte", "rec.csv:3"),
      Cal("record_unclosed_quote", cal, "time,g1\n0,\"1\n0.01,2\n", "quoted field is not closed", "rec.csv:2"),
      Cal("record_overflow_cell", cal, "time,g1\n0,1\n0.01,1e400\n", "out of the range", "rec.csv:3"),
      Cal("record_in_milliseconds", cal, milliseconds, "samples fall inside", "rec.csv"),
      Cal("record_one_sample", cal, "time,g1\n0.5,1\n", "too short a record", "rec.csv"),
      {"spectrum_fmin_nan", "spectrum", {{"h.csv", h}}, "--fmin nan", "--fmin", "--fmin", "h.csv"},
      {"spectrum_fmax_negative", "spectrum", {{"h.csv", h}}, "--fmax -1", "--fmax", "--fmax", "h.csv"},
      {"spectrum_fmin_above_fmax", "spectrum", {{"h.csv", h}}, "--fmin 5 --fmax 1", "below --fmax", "--fmin", "h.csv"},
      {"spectrum_column_twice", "spectrum", {{"h.csv", h}}, "--column a --column a", "given twice", "--column a",
       "h.csv"},
      {"spectrum_gap_named_at_its_line", "spectrum", {{"h.csv", late_gap}}, "", "not uniform", "h.csv:42", "h.csv"},
      {"output_not_writable", "simulate", {{"c.yaml", c}}, "-o /proc/self", "cannot write into the output directory",
       "/proc/self"},
  };
  k.insert(k.end(), hostile.begin(), hostile.end());
  // ---- sweep specifications
  for (const auto& [name, vary, expect] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"vary_two_fields", "vehicles[0].speed=8:12", "vehicles[0].speed"},
           {"vary_unknown_path", "vehicles[0].sped=8:12:2", "c.yaml (--vary): vehicles[0].sped"},
           {"vary_fractional_mesh", "bridge.mesh.longitudinal=10.5:11.5:2", "bridge.mesh.longitudinal"},
           {"vary_negative_speed", "vehicles[0].speed=-1:12:2", "vehicles[0].speed"},
       })
    k.push_back({name, "sweep", {{"c.yaml", c}}, "--vary " + vary, expect, expect});
  k.push_back({"sweep_negative_jobs", "sweep", {{"c.yaml", c}}, "-j -1 --vary vehicles[0].speed=8:12:2", "--jobs", "--jobs"});
  // ---- batch manifests (brvean batch m.csv c.yaml): the manifest and every
  // row's config and record are checked before anything runs
  const std::string id_config = c + kIdentification;
  const std::string record = Record();
  for (const auto& [name, manifest, expect, where] : std::vector<std::tuple<std::string, std::string, std::string, std::string>>{
           {"batch_no_record_column", "file,speed\nrec.csv,10\n", "no 'record' column", "m.csv:1"},
           {"batch_missing_record", "record\nrec.csv\nnope.csv\n", "not found", "m.csv:3"},
           {"batch_ragged_row", "record,speed\nrec.csv\n", "1 fields, the header has 2", "m.csv:2"},
           {"batch_duplicate_id", "id,record\na,rec.csv\na,rec.csv\n", "appears twice", "m.csv:3"},
           {"batch_id_escapes_folder", "id,record\n../x,rec.csv\n", "a folder name", "m.csv:2"},
           {"batch_duplicate_column", "record,speed,speed\nrec.csv,1,2\n", "appears twice", "m.csv:1"},
           {"batch_unknown_path_column", "record,vehicles[0].sped\nrec.csv,10\n", "vehicles[0].sped", "m.csv:2"},
           {"batch_nan_speed", "record,speed\nrec.csv,nan\n", "vehicles[0].speed", "m.csv:2"},
           {"batch_negative_speed_row_3", "record,speed\nrec.csv,10\nrec.csv,-3\n", "vehicles[0].speed", "m.csv:3"},
           {"batch_unclosed_quote", "record\n\"rec.csv\n", "quoted field is not closed", "m.csv:2"},
           {"batch_empty_manifest", "", "empty", "m.csv"},
           {"batch_header_only", "record\n", "no records", "m.csv"},
           {"batch_bad_record_in_a_row", "record\nrec.csv\nbad.csv\n", "bad.csv:3", "m.csv:3"},
           // Every row's config values are checked before any record is read.
           {"batch_config_values_before_records", "record,speed\nbad.csv,10\nrec.csv,-3\n", "vehicles[0].speed", "m.csv:3"},
           {"batch_column_overrides_the_record", "record,identification.measured.file\nrec.csv,bad.csv\n",
            "would override the record column", "m.csv:1"},
           {"batch_bom_and_crlf_then_ragged", "\xEF\xBB\xBFrecord,speed\r\nrec.csv\r\n", "1 fields, the header has 2", "m.csv:2"},
       })
    k.push_back({name, "batch", {{"c.yaml", id_config}, {"rec.csv", record}, {"bad.csv", "time,moment:mid,g1\n0,1,2\n0.01,1\n"},
                                 {"m.csv", manifest}}, "c.yaml", expect, where, "m.csv"});
  k.push_back({"batch_config_without_section", "batch", {{"c.yaml", c}, {"rec.csv", record}, {"m.csv", "record\nrec.csv\n"}},
               "c.yaml", "needs the 'identification' section", "c.yaml", "m.csv"});
  k.push_back({"batch_unknown_command", "batch", {{"c.yaml", id_config}, {"rec.csv", record}, {"m.csv", "record\nrec.csv\n"}},
               "c.yaml --command simulate", "--command", "--command", "m.csv"});
  k.push_back({"batch_negative_jobs", "batch", {{"c.yaml", id_config}, {"rec.csv", record}, {"m.csv", "record\nrec.csv\n"}},
               "c.yaml -j -1", "--jobs", "--jobs", "m.csv"});
  // ---- brvean wim: the section, the detectors, the streamed record, the reference
  const std::string beam = "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.4e10, mass_per_length: 8600, "
                           "mesh: {longitudinal: 20}}\n"
                           "outputs:\n  sections: [{name: q1, x: 5.0}, {name: mid, x: 10.0}]\n"
                           "  reactions: [{name: r0, support: 0}, {name: r1, support: 1}]\n"
                           "wim:\n  measured: {file: r.csv, channels: [r0, q1, mid, r1]}\n"
                           "  detectors: {entry: r0, exit: r1}\n";
  auto wim_record = [](int rows, const std::string& bad_row = "", int at = -1) {
    std::string r = "time,r0,q1,mid,r1\n";
    for (int k = 0; k < rows; ++k) {
      if (k == at) {
        r += bad_row + "\n";
        continue;
      }
      r += std::to_string(0.01 * k) + ",1,2,3,4\n";
    }
    return r;
  };
  for (const auto& [name, config, record, expect, where] :
       std::vector<std::tuple<std::string, std::string, std::string, std::string, std::string>>{
           {"wim_time_backwards", beam, wim_record(300, "0.5,1,2,3,4", 200), "does not increase", "r.csv:202"},
           {"wim_nan_in_record", beam, wim_record(300, "2.0,1,nan,3,4", 200), "not finite", "r.csv:202"},
           {"wim_ragged_record", beam, wim_record(300, "2.0,1,2,3", 200), "values, header has 5", "r.csv:202"},
           {"wim_uneven_step", beam, wim_record(300, "2.005,1,2,3,4", 200), "sampled uniformly", "r.csv:202"},
           {"wim_record_lacks_a_channel", beam, "time,r0,q1,mid\n0,1,2,3\n", "no column 'r1'", "r.csv:1"},
           {"wim_detector_far_from_support", Replace(beam, "entry: r0", "entry: q1"), wim_record(10),
            "entry detector must be", "wim.detectors.entry"},
           {"wim_detectors_the_same", Replace(beam, "exit: r1", "exit: r0"), wim_record(10), "must be another channel",
            "wim.detectors.exit"},
           {"wim_microstrain_on_reactions", Replace(beam, "{file: r.csv, channels", "{file: r.csv, units: microstrain, channels"),
            wim_record(10), "'r0' is not a strain gauge", "wim.measured.channels[0]"},
           {"wim_overhangs", Replace(beam, "span: 20.0,", "span: 20.0, overhangs: [2.0, 0.0],"), wim_record(10),
            "not available yet on a bridge with overhangs", "bridge"},
           {"wim_unknown_channel", Replace(beam, "channels: [r0, q1, mid, r1]", "channels: [r0, q2, mid, r1]"),
            wim_record(10), "'q2' is not an output", "wim.measured.channels[1]"},
           {"wim_reference_lacks_speed", beam + "  reference: ref.csv\n", wim_record(300), "no column 'speed'", "ref.csv"},
           {"wim_speed_range_reversed", beam + "  speed_range: [30, 5]\n", wim_record(10), "min < max",
            "wim.speed_range"},
           {"wim_unknown_direction", beam + "  directions: sideways\n", wim_record(10), "forward, both",
            "wim.directions"},
           {"wim_opposite_lane_on_a_beam", beam + "  directions: both\n  opposite_lane_y: 3.0\n", wim_record(10),
            "only for decks", "wim.opposite_lane_y"},
           {"wim_opposite_lane_one_way", beam + "  opposite_influence_lines: il.csv\n", wim_record(10),
            "only with directions: both", "wim.opposite_influence_lines"},
           {"wim_notch_above_nyquist", beam + "  detector_notch: [80]\n", wim_record(300), "above the record's Nyquist",
            "wim.detector_notch"},
           {"wim_notch_not_a_list", beam + "  detector_notch: sometimes\n", wim_record(10), "auto, none",
            "wim.detector_notch"},
       })
    k.push_back({name, "wim", {{"c.yaml", config}, {"r.csv", record}, {"ref.csv", "time,axles\n1,2\n"}}, "", expect,
                 where});
  // ---- plan: the section, its channels, rates, search and the road it needs
  const std::string plan_base =
      "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.4e10, mass_per_length: 8600, mesh: {longitudinal: 10}}\n"
      "outputs: {sections: [{name: q1, x: 5.0}, {name: mid, x: 10.0}], accelerations: [{name: acc, x: 10.0}]}\n"
      "vehicles: [{include: " + std::string(BRVEAN_SOURCE_DIR) + "/configs/vehicles/control_truck.yaml, speed: 15}]\n"
      "road: {approach: 10.0, roughness: {model: iso8608, class: B, seed: 3}}\n"
      "analysis: {time_step: 0.002, method: modal, modes: 10}\n";
  const std::string plan = plan_base + "plan:\n  channels: [q1, mid]\n";
  for (const auto& [name, config, args, expect, where] : std::vector<std::tuple<std::string, std::string, std::string,
                                                                                 std::string, std::string>>{
           {"plan_without_section", plan_base, "", "needs a plan section", "c.yaml"},
           {"plan_unknown_key", plan + "  gauges: 5\n", "", "gauges", "plan.gauges"},
           {"plan_unknown_channel", Replace(plan, "[q1, mid]", "[q1, q2]"), "", "'q2' is not an output", "plan"},
           {"plan_acceleration", Replace(plan, "[q1, mid]", "[q1, acc]"), "", "no static response", "plan"},
           {"plan_channel_twice", Replace(plan, "[q1, mid]", "[q1, q1]"), "", "listed twice", "plan"},
           {"plan_rate_above_record_rate", plan + "  rate: 2000\n", "", "must not exceed record_rate", "plan.rate"},
           {"plan_roads_one", plan + "  roads: 1\n", "", "2", "plan.roads"},
           {"plan_noise_negative", plan + "  noise: -0.02\n", "", "fraction", "plan.noise"},
           {"plan_noise_unknown_kind", plan + "  noise: {strian: 1e-6}\n", "", "strian", "plan.noise"},
           {"plan_budget_beyond_candidates", plan + "  search: {candidates: [q1, mid], budget: 3}\n", "", "2",
            "plan.search.budget"},
           {"plan_search_without_budget", plan + "  search: {candidates: [q1, mid]}\n", "", "how many",
            "plan.search.budget"},
           {"plan_unknown_criterion", plan + "  search: {candidates: [q1, mid], budget: 1, criterion: cost}\n", "",
            "dynamic, static", "plan.search.criterion"},
           {"plan_calibration_without_section", plan + "  calibration: true\n", "", "calibration section",
            "plan.calibration"},
           {"plan_road_without_roughness", Replace(plan, ", roughness: {model: iso8608, class: B, seed: 3}", ""), "",
            "brvean plan simulates the vehicle on other roads", "c.yaml: road.roughness"},
           {"plan_moving_force",
            Replace(plan, "{include: " + std::string(BRVEAN_SOURCE_DIR) + "/configs/vehicles/control_truck.yaml, speed: 15}",
                    "{model: moving_force, speed: 15, axle_load: [5e4], axle_offsets: [0]}"),
            "", "needs the vehicle's dynamics", "c.yaml: vehicles"},
           {"plan_speed_zero", plan + "  speeds: [10, 0]\n", "", "(0, 150]", "plan.speeds[1]"},
           {"plan_vehicle_file_missing", plan + "  vehicles: [{include: nowhere.yaml}]\n", "",
            "vehicle file not found", "plan.vehicles[0].include"},
           {"plan_vehicles_not_a_list", plan + "  vehicles: control_truck\n", "", "expected a list",
            "plan.vehicles"},
           {"plan_not_a_number_by_set", plan, "--set plan.record_rate=fast", "expected a number",
            "(--set): plan.record_rate"},
       })
    k.push_back({name, "plan", {{"c.yaml", config}}, args, expect, where});
  return k;
}

class BadInputCatalogue : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brvean_catalogue_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(BadInputCatalogue, EveryCaseExitsTwoWithOneLineAndLeavesOutputAlone) {
  const std::vector<Case> cases = Catalogue();
  EXPECT_GE(cases.size(), 40u);
  std::set<std::string> names;
  for (const Case& bad : cases) {
    SCOPED_TRACE(bad.name);
    EXPECT_TRUE(names.insert(bad.name).second) << "case name used twice";
    const fs::path here = dir_ / bad.name;
    fs::create_directories(here);
    for (const auto& [name, text] : bad.files) {
      fs::create_directories((here / name).parent_path());
      if (text == "<fifo>") {
        mkfifo((here / name).c_str(), 0644);  // no writer: opening it for reading would block
      } else if (text.rfind("<symlink:", 0) == 0) {
        fs::create_symlink(text.substr(9, text.size() - 10), here / name);
      } else if (text.rfind("<bytes:", 0) == 0) {
        std::ofstream big(here / name, std::ios::binary);
        const std::string line = "# " + std::string(98, 'x') + "\n";
        for (long n = std::stol(text.substr(7)); n > 0; n -= static_cast<long>(line.size())) big << line;
      } else if (fs::path(name).filename() != "x") {
        std::ofstream(here / name, std::ios::binary) << text;
      }
    }
    const fs::path out = here / "out";
    fs::create_directories(out);
    std::ofstream(out / "keep.txt") << "an earlier result\n";
    const std::string output = bad.args.rfind("-o ", 0) == 0 ? " " : " -o out ";
    const std::string cmd = "cd " + here.string() + " && " + BRVEAN_EXE + " " + bad.command + " " + bad.input +
                            output + bad.args + " >stdout 2>stderr </dev/null";
    const int raw = std::system(cmd.c_str());
    const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    const std::string err = Slurp(here / "stderr");
    if (std::getenv("BRVEAN_SHOW_CATALOGUE")) std::printf("%-28s %s", bad.name.c_str(), err.c_str());
    EXPECT_EQ(status, 2) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(bad.expect), std::string::npos) << err;
    EXPECT_NE(err.find(bad.where), std::string::npos) << "does not name '" << bad.where << "': " << err;
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(out)) left.push_back(e.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"keep.txt"}) << "output directory changed";
    EXPECT_EQ(Slurp(out / "keep.txt"), "an earlier result\n");
  }
  std::printf("bad-input catalogue: %zu cases\n", cases.size());
}

// A time step too coarse for the retained modes is not an error but a warning
// on stderr and in summary.yaml; the run completes.
TEST_F(BadInputCatalogue, CoarseTimeStepIsWarnedNotRefused) {
  std::ofstream(dir_ / "c.yaml") << Replace(Replace(kConfig, "time_step: 0.002", "time_step: 0.02"),
                                            "method: modal", "method: modal, modes: 20");
  const std::string cmd = "cd " + dir_.string() + " && " + BRVEAN_EXE +
                          " simulate c.yaml -o out >stdout 2>stderr </dev/null";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 0) << Slurp(dir_ / "stderr");
  EXPECT_NE(Slurp(dir_ / "stderr").find("warning"), std::string::npos);
  EXPECT_NE(Slurp(dir_ / "out" / "summary.yaml").find("steps per period"), std::string::npos);
}

}  // namespace
