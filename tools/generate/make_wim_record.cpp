// Makes a synthetic continuous B-WIM record with brvean's forward
// model: traffic of the vehicle library crossing the bridge of CONFIG (which
// gives the bridge — at a finer discretisation than the one that weighs —
// its outputs, the road and the analysis), with Poisson arrivals, vehicles
// whose crossings overlap simulated together (following traffic, multiple
// presence), white noise and a slow temperature-like drift of each
// channel's zero. Writes DIR/record.csv (time and the channels, SI) and
// DIR/reference.csv (per vehicle: time its front axle reaches x = 0, speed,
// axles, spacings, static axle weights, gross weight, type, vehicles on the
// span together), the reference `brvean wim` checks its accuracy against.
//
// Traffic (ASSUMPTIONS, typical of a European motorway's heavy traffic, not a
// measured site): types and shares 2-axle (control_truck) 25%, 3-axle rigid
// 20%, 4-axle rigid 10%, 3S2 35%, 3S3 10%; loading: 30% empty (axle loads x
// N(0.45, 0.05)), 70% laden (x N(0.95, 0.07)), clipped to [0.3, 1.15];
// speed N(22, 2.5) m/s clipped to [14, 30]; arrivals at --flow vehicles
// per hour, headways shifted exponential (1.5 s + exponential: a Poisson
// stream with a minimum gap). Meeting traffic: --opposite-flow vehicles per
// hour of the same mix in the opposite direction (entering at the far
// support; arrivals drawn from their own stream of the seed, so the forward
// traffic does not depend on it), on the deck's --opposite-lane-y (a beam:
// the same axis; the road profile along x is the same for both: an
// ASSUMPTION, a second lane's wheel tracks would have their own). Noise: --noise x the channel's
// RMS while vehicles are on the span; drift: --drift x the channel's peak, a sine of period 20-60
// min with a random phase per channel. Same arguments and seed, same files.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <random>

#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "brvean/thread_pool.h"
#include "brvean/trajectory.h"
#include "config/config_loader.h"
#include "io/output_set.h"

namespace {

using brvean::Matrix;

struct Traffic {
  std::string type;   // library file stem
  double time = 0.0;  // front axle at x = 0
  double speed = 0.0;
  double load = 1.0;                     // factor on the library's axle loads
  int direction = 1;                     // -1: enters at the far support
  std::vector<double> offsets, weights;  // axles: behind the front, static N
  int presence = 1;
};

const std::vector<std::pair<std::string, double>> kMix = {{"control_truck", 0.25},
                                                          {"rigid_3axle", 0.20},
                                                          {"rigid_4axle", 0.10},
                                                          {"tractor_3s2", 0.35},
                                                          {"tractor_3s3", 0.10}};

// The library vehicle `type` at `speed`, axle loads scaled by `load`,
// entering at `entry` (its front at x = -approach then, or at the far end +
// approach for the opposite direction), on its lane's centre line (decks;
// NaN: the library's): `opposite_lane_y` if it goes backward, `lane_y` if not.
YAML::Node Vehicle(const std::string& library, const Traffic& t, double entry,
                   double opposite_lane_y = NAN, double lane_y = NAN) {
  YAML::Node v = YAML::LoadFile(library + "/" + t.type + ".yaml");
  auto scale = [&](YAML::Node body) {
    YAML::Node m = body["axle_mass"];
    for (size_t k = 0; k < m.size(); ++k) m[k] = m[k].as<double>() * t.load;
    if (body["body_mass"]) body["body_mass"] = body["body_mass"].as<double>() * t.load;
  };
  if (v["tractor"]) {
    scale(v["tractor"]);
    scale(v["trailer"]);
  } else {
    scale(v);
  }
  v["speed"] = t.speed;
  v["entry_time"] = entry;
  if (t.direction < 0) v["direction"] = "backward";
  const double y = t.direction < 0 ? opposite_lane_y : lane_y;
  if (!std::isnan(y)) v["centreline_y"] = y;
  return v;
}

// What the command line sets.
struct Options {
  std::string config, output, library;
  std::vector<std::string> sets;
  double duration = 600, rate = 512, flow = 300, noise = 0.02, drift = 0.03, opposite_flow = 0;
  double lane_y = NAN, opposite_lane_y = NAN;
  unsigned long long seed = 1;
  int jobs = 0, digits = 7;
};

// The random streams: one engine and the distributions drawn from it (the
// normal distribution keeps a spare value between calls: one object for
// the whole record keeps the sequence).
struct Random {
  explicit Random(unsigned long long seed) : rng(seed) {}
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
};

// When a vehicle's front reaches the span (its time at x = 0: on entry
// forward, on leaving backward).
double OnSpan(const Traffic& v, double span) {
  return v.direction > 0 ? v.time : v.time - span / v.speed;
}

// The traffic of both directions, drawn first (the simulations then run in
// any order), in order of reaching the span.
std::vector<Traffic> DrawTraffic(const Options& o, double span, Random* random) {
  std::normal_distribution<double>& normal = random->normal;
  std::uniform_real_distribution<double>& uniform = random->uniform;
  std::vector<Traffic> traffic;
  // One direction's stream: front axle entering the span at Poisson times.
  auto draw = [&](std::mt19937_64& rng, double per_hour, int direction) {
    double t = 5.0;
    for (;;) {
      // Shifted exponential headways (at least 1.5 s, mean 3600/flow s).
      t += 1.5 + std::max(0.0, 3600.0 / per_hour - 1.5) * -std::log(1.0 - uniform(rng));
      if (t > o.duration - 8.0) break;
      Traffic v;
      double u = uniform(rng), acc = 0.0;
      v.type = kMix.back().first;
      for (const auto& [name, share] : kMix)
        if (u < (acc += share)) {
          v.type = name;
          break;
        }
      const bool empty = uniform(rng) < 0.3;
      v.load = std::clamp(empty ? 0.45 + 0.05 * normal(rng) : 0.95 + 0.07 * normal(rng), 0.3, 1.15);
      v.speed = std::clamp(22.0 + 2.5 * normal(rng), 14.0, 30.0);
      v.direction = direction;
      v.time = direction > 0 ? t : t + span / v.speed;
      traffic.push_back(v);
    }
  };
  draw(random->rng, o.flow, 1);
  if (o.opposite_flow > 0) {
    std::mt19937_64 opposite_rng(o.seed ^ 0x9e3779b97f4a7c15ULL);
    draw(opposite_rng, o.opposite_flow, -1);
  }
  std::stable_sort(traffic.begin(), traffic.end(), [&](const Traffic& p, const Traffic& q) {
    return OnSpan(p, span) < OnSpan(q, span);
  });
  return traffic;
}

// Axles and static weights of each vehicle, from the model's own static loads.
void AddAxles(const brvean::ConfigDocument& base, const Options& o, std::vector<Traffic>* traffic) {
  for (Traffic& v : *traffic) {
    brvean::ConfigDocument d = base;
    d.root.reset(YAML::Clone(base.root));
    d.root["vehicles"].push_back(Vehicle(o.library, v, 0.0, o.opposite_lane_y, o.lane_y));
    const brvean::Config c = brvean::ParseConfig(d);
    for (const brvean::WheelLoad& w : brvean::StaticWheelLoads(c.vehicles[0], c.bridge)) {
      // (A backward vehicle's offsets are negative: its rear is at larger x.)
      if (w.axle > static_cast<int>(v.offsets.size()))
        v.offsets.push_back(std::abs(w.offset)), v.weights.push_back(0.0);
      v.weights[w.axle - 1] += w.force;
    }
  }
}

// Groups simulated together: fronts entering while the group is on the span
// (a vehicle has left it 2 m after its last axle). Sets each one's presence.
std::vector<std::pair<size_t, size_t>> Groups(double span, std::vector<Traffic>* traffic_out) {
  std::vector<Traffic>& traffic = *traffic_out;
  std::vector<std::pair<size_t, size_t>> groups;
  for (size_t a = 0; a < traffic.size();) {
    size_t b = a + 1;
    auto leave = [&](const Traffic& v) {
      return OnSpan(v, span) + (span + v.offsets.back() + 2.0) / v.speed;
    };
    double until = leave(traffic[a]);
    while (b < traffic.size() && OnSpan(traffic[b], span) < until)
      until = std::max(until, leave(traffic[b++]));
    for (size_t k = a; k < b; ++k) traffic[k].presence = static_cast<int>(b - a);
    groups.push_back({a, b});
    a = b;
  }
  return groups;
}

// The output columns a record carries, in the config's order of kinds.
std::vector<std::string> RecordChannels(const brvean::OutputsConfig& outputs) {
  std::vector<std::string> channels;
  for (const auto& s : outputs.sections) channels.push_back("moment:" + s.name);
  for (const auto& s : outputs.deflections) channels.push_back("deflection:" + s.name);
  for (const auto& s : outputs.gauges) channels.push_back("strain:" + s.name);
  for (const auto& s : outputs.reactions) channels.push_back("reaction:" + s.name);
  for (const auto& s : outputs.shears) channels.push_back("shear:" + s.name);
  for (const auto& s : outputs.rotations) channels.push_back("rotation:" + s.name);
  return channels;
}

// The noise-free record (samples x channels) and whether a vehicle is on
// the span at each sample: every group simulated, its response added in
// group order (the sum's rounding then does not depend on the threads' timing).
struct Clean {
  Matrix values;
  std::vector<bool> on;
};
Clean SimulateGroups(const brvean::ConfigDocument& base, const Options& o,
                     const std::vector<Traffic>& traffic,
                     const std::vector<std::pair<size_t, size_t>>& groups,
                     const std::vector<std::string>& channels, double span, double approach,
                     int stride, long samples) {
  // A vehicle's simulation starts at -approach (or the far end + approach).
  auto begin = [&](const Traffic& v) { return OnSpan(v, span) - approach / v.speed; };
  struct Part {
    long first = 0;
    Matrix values;
    std::vector<bool> on;
  };
  std::vector<Part> parts(groups.size());
  std::mutex mutex;
  brvean::ParallelFor(
      groups.size(), o.jobs > 0 ? o.jobs : brvean::HardwareThreads(), [&](size_t g) {
        const auto [a, b] = groups[g];
        // The group's simulation starts when its first vehicle is at the
        // start of its approach.
        double start = begin(traffic[a]);
        for (size_t k = a; k < b; ++k) start = std::min(start, begin(traffic[k]));
        brvean::ConfigDocument d = base;
        {
          std::lock_guard<std::mutex> lock(
              mutex);  // yaml-cpp nodes are not safe to read from two threads
          d.root.reset(YAML::Clone(base.root));
          for (size_t k = a; k < b; ++k)
            d.root["vehicles"].push_back(Vehicle(o.library, traffic[k], begin(traffic[k]) - start,
                                                 o.opposite_lane_y, o.lane_y));
        }
        const brvean::Config c = brvean::ParseConfig(d);
        const brvean::SimulationResult run = brvean::Simulate(c);
        std::vector<int> cols;
        for (const auto& name : channels)
          cols.push_back(static_cast<int>(
              std::find(run.output_columns.begin(), run.output_columns.end(), name) -
              run.output_columns.begin()));
        Part& part = parts[g];
        const Eigen::Index rows =
            (static_cast<Eigen::Index>(run.time.size()) + stride - 1) / stride;
        part.values.resize(rows, static_cast<int>(channels.size()));
        part.on.assign(rows, false);
        for (Eigen::Index k = 0, r = 0; k < static_cast<Eigen::Index>(run.time.size());
             k += stride, ++r) {
          for (size_t ch = 0; ch < channels.size(); ++ch)
            part.values(r, static_cast<int>(ch)) = run.outputs(k, cols[ch]);
          for (size_t v = 0; v < b - a; ++v) {
            const double x = run.front_x(k, static_cast<int>(v)),
                         length = traffic[a + v].offsets.back();
            if (traffic[a + v].direction > 0 ? x > 0 && x < span + length : x < span && x > -length)
              part.on[r] = true;
          }
        }
        // The sample grid: the run starts at `start`, sample i at i / rate.
        part.first = std::lround((start + run.time[0]) * o.rate);
      });
  Clean clean{Matrix::Zero(samples, static_cast<int>(channels.size())),
              std::vector<bool>(samples, false)};
  for (const Part& part : parts)
    for (Eigen::Index r = 0; r < part.values.rows(); ++r) {
      const long i = part.first + static_cast<long>(r);
      if (i < 0 || i >= samples) continue;
      clean.values.row(i) += part.values.row(r);
      if (part.on[r]) clean.on[i] = true;
    }
  return clean;
}

// White noise (std dev `noise` times the channel's RMS with vehicles on)
// and a slow sinusoidal drift (`drift` times its peak) per channel.
void AddNoiseAndDrift(const Options& o, const std::vector<bool>& on, Random* random,
                      Matrix* record_out) {
  Matrix& record = *record_out;
  const long samples = record.rows();
  for (Eigen::Index ch = 0; ch < record.cols(); ++ch) {
    double sum2 = 0.0, peak = 0.0;
    long count = 0;
    for (long i = 0; i < samples; ++i) {
      peak = std::max(peak, std::abs(record(i, ch)));
      if (on[i]) sum2 += record(i, ch) * record(i, ch), ++count;
    }
    const double sigma = o.noise * std::sqrt(sum2 / std::max(1L, count));
    const double period = 60.0 * (20.0 + 40.0 * random->uniform(random->rng)),
                 phase = 2 * M_PI * random->uniform(random->rng);
    for (long i = 0; i < samples; ++i)
      record(i, ch) += sigma * random->normal(random->rng) +
                       o.drift * peak * std::sin(2 * M_PI * i / o.rate / period + phase);
  }
}

// record.csv at --digits significant digits (a measurement's, not the
// doubles'), time to the microsecond.
std::string RecordText(const Options& o, const std::vector<std::string>& channels,
                       const Matrix& record) {
  std::string text = "time";
  for (const auto& c : channels) text += "," + c.substr(c.find(':') + 1);
  text += "\n";
  char cell[64];
  for (Eigen::Index i = 0; i < record.rows(); ++i) {
    std::snprintf(cell, sizeof cell, "%.6f", i / o.rate);
    text += cell;
    for (Eigen::Index ch = 0; ch < record.cols(); ++ch) {
      std::snprintf(cell, sizeof cell, ",%.*g", o.digits, record(i, ch));
      text += cell;
    }
    text += "\n";
  }
  return text;
}

// reference.csv: every vehicle in order of its time at x = 0.
std::string ReferenceText(const std::vector<Traffic>& traffic) {
  size_t most = 0;
  for (const Traffic& v : traffic) most = std::max(most, v.weights.size());
  std::string ref = "time,speed,axles";
  for (size_t k = 1; k < most; ++k) ref += ",spacing_" + std::to_string(k);
  for (size_t k = 1; k <= most; ++k) ref += ",axle_weight_" + std::to_string(k);
  ref += ",gross_weight,presence,direction\n";
  std::vector<const Traffic*> listed;
  for (const Traffic& v : traffic) listed.push_back(&v);
  std::stable_sort(listed.begin(), listed.end(),
                   [](const Traffic* p, const Traffic* q) { return p->time < q->time; });
  for (const Traffic* vp : listed) {
    const Traffic& v = *vp;
    std::string row;
    brvean::AppendDouble(&row, v.time);
    row += ",";
    brvean::AppendDouble(&row, v.speed);
    row += "," + std::to_string(v.weights.size());
    for (size_t k = 1; k < most; ++k) {
      row += ",";
      if (k < v.offsets.size()) brvean::AppendDouble(&row, v.offsets[k] - v.offsets[k - 1]);
    }
    double gross = 0.0;
    for (size_t k = 0; k < most; ++k) {
      row += ",";
      if (k < v.weights.size()) brvean::AppendDouble(&row, v.weights[k]), gross += v.weights[k];
    }
    row += ",";
    brvean::AppendDouble(&row, gross);
    ref += row + "," + std::to_string(v.presence) + "," + std::to_string(v.direction) + "\n";
  }
  return ref;
}

void Make(Options o) {
  if (!(o.duration >= 10 && o.duration <= 86400) || !(o.rate >= 16 && o.rate <= 20000) ||
      !(o.flow > 0 && o.flow <= 3600) || !(o.opposite_flow >= 0 && o.opposite_flow <= 3600) ||
      !(o.noise >= 0 && o.noise < 1) || !(o.drift >= 0 && o.drift < 1))
    throw brvean::InputError(
        "make_wim_record: --duration 10..86400, --rate 16..20000, --flow 0..3600, --opposite-flow "
        "0..3600, "
        "--noise and --drift 0..1");
  brvean::ConfigDocument base = brvean::LoadConfigDocument(o.config);
  for (const auto& s : o.sets) brvean::ApplyOverride(&base, s);
  if (o.library.empty()) o.library = (std::filesystem::path(base.directory) / "vehicles").string();
  base.root.remove("vehicles");
  const brvean::Config bridge_only = brvean::ParseConfig(base);
  const double span = bridge_only.bridge.extent().length();
  const double step = bridge_only.analysis.time_step;
  const int stride = std::max(1, static_cast<int>(std::lround(1.0 / (o.rate * step))));
  if (std::abs(stride * step * o.rate - 1.0) > 1e-6)
    throw brvean::InputError(o.config + ": analysis.time_step must divide 1/rate (" +
                             std::to_string(1.0 / o.rate) + " s)");
  Random random(o.seed);
  std::vector<Traffic> traffic = DrawTraffic(o, span, &random);
  AddAxles(base, o, &traffic);
  const std::vector<std::pair<size_t, size_t>> groups = Groups(span, &traffic);
  const long samples = static_cast<long>(std::floor(o.duration * o.rate)) + 1;
  const std::vector<std::string> channels = RecordChannels(bridge_only.outputs);
  Clean record = SimulateGroups(base, o, traffic, groups, channels, span, bridge_only.road.approach,
                                stride, samples);
  AddNoiseAndDrift(o, record.on, &random, &record.values);
  brvean::OutputSet files(o.output);
  files.write_text("record.csv", RecordText(o, channels, record.values));
  files.write_text("reference.csv", ReferenceText(traffic));
  files.commit();
  size_t multiple = 0, backward = 0;
  for (const Traffic& v : traffic) multiple += v.presence > 1, backward += v.direction < 0;
  std::printf(
      "make_wim_record: %zu vehicles (%zu in the opposite direction, %zu with others on the span) "
      "in %.0f s, %ld samples x %zu channels "
      "at %g Hz, noise %g, drift %g, seed %llu -> %s/record.csv, reference.csv\n",
      traffic.size(), backward, multiple, o.duration, samples, channels.size(), o.rate, o.noise,
      o.drift, o.seed, o.output.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "make_wim_record: a synthetic continuous B-WIM record from the brvean forward model"};
  Options o;
  app.add_option("CONFIG", o.config, "bridge, outputs, road, analysis (vehicles are generated)")
      ->required();
  app.add_option("-o,--output", o.output, "directory for record.csv and reference.csv")->required();
  app.add_option("--set", o.sets, "config override PATH=VALUE (repeatable)");
  app.add_option("--duration", o.duration, "s of record")->capture_default_str();
  app.add_option("--rate", o.rate, "sampling rate, Hz")->capture_default_str();
  app.add_option("--flow", o.flow, "heavy vehicles per hour")->capture_default_str();
  app.add_option("--opposite-flow", o.opposite_flow,
                 "heavy vehicles per hour in the opposite direction (meeting traffic)")
      ->capture_default_str();
  app.add_option("--lane-y", o.lane_y,
                 "decks: the forward lane's centre line, m (default: the library's)");
  app.add_option("--opposite-lane-y", o.opposite_lane_y,
                 "decks: the opposite lane's centre line, m");
  app.add_option("--noise", o.noise, "white noise std dev / channel RMS with vehicles on")
      ->capture_default_str();
  app.add_option("--drift", o.drift, "zero drift amplitude / channel peak")->capture_default_str();
  app.add_option("--seed", o.seed, "traffic, noise and drift seed")->capture_default_str();
  app.add_option("--library", o.library, "vehicle library (default: vehicles/ beside CONFIG)");
  app.add_option("-j,--jobs", o.jobs, "parallel simulations");
  app.add_option("--digits", o.digits, "significant digits of the record's values")
      ->check(CLI::Range(3, 17))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    Make(o);
  } catch (const brvean::InputError& e) {
    std::cerr << "make_wim_record: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make_wim_record: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
