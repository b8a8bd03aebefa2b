// Field records' defects. The channel screen (ScreenChannels): a dead
// channel and a clipped one are left out by name, a sound one kept (with its
// stated noise). The record's drift removed where the bridge is unloaded (RemoveBaseline):
// a record that is a known line plus a "loaded" bump while the truck is on
// the span gives the line back exactly (the bump is outside the fitted
// samples), a spike among the unloaded samples is left out, and the modes'
// preconditions are refused or reported.
#include <gtest/gtest.h>

#include <cmath>

#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "brvean/record.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

// A 20 m beam, one moving force at 10 m/s starting 10 m before it: on the span
// from 1 to 3 s (plus its axle spacing).
Config Beam() {
  const std::string text =
      "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.0e10, mass_per_length: 8000}\n"
      "outputs: {sections: [{name: mid, x: 10.0}]}\n"
      "vehicles: [{model: moving_force, speed: 10.0, axle_offsets: [0.0], axle_load: [1.0e5]}]\n"
      "road: {approach: 10.0}\n";
  return ParseConfig(ConfigDocumentFromString(text, "b.yaml"));
}

MeasuredRecord Record(double t_end, double offset, double slope) {
  MeasuredRecord r;
  r.file = "rec.csv";
  r.channels = {"mid"};
  const int n = static_cast<int>(std::lround(t_end / 0.01)) + 1;
  r.values.resize(n, 1);
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k;
    r.time.push_back(t);
    const double load = t > 1.0 && t < 3.0 ? 5e5 * std::sin(M_PI * (t - 1.0) / 2.0) : 0.0;
    r.values(k, 0) = load + offset + slope * t;
  }
  return r;
}

TEST(Baseline, LinearDriftRemovedExactlyWhereUnloaded) {
  MeasuredRecord r = Record(4.0, 300.0, -50.0);
  const BaselineReport rep = RemoveBaseline(Beam(), Baseline::kAuto, &r);
  EXPECT_EQ(rep.method, "linear");
  // Unloaded: 0 .. 1 s and 3 .. 4 s less two samples' margin each side: 97 + 97.
  EXPECT_NEAR(rep.unloaded_samples, 194, 4);
  ASSERT_EQ(rep.offset.size(), 1u);
  EXPECT_NEAR(rep.offset[0], 300.0, 1e-9 * 300);
  EXPECT_NEAR(rep.slope[0], -50.0, 1e-9 * 50);
  const MeasuredRecord clean = Record(4.0, 0.0, 0.0);
  EXPECT_LT((r.values - clean.values).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Baseline, SpikeAmongUnloadedSamplesIsLeftOut) {
  MeasuredRecord r = Record(4.0, 300.0, -50.0);
  r.values(20, 0) += 1e5;  // a spike at 0.2 s
  const BaselineReport rep = RemoveBaseline(Beam(), Baseline::kLinear, &r);
  EXPECT_NEAR(rep.offset[0], 300.0, 1e-9 * 300);
  EXPECT_NEAR(rep.slope[0], -50.0, 1e-9 * 50);
}

TEST(Baseline, OneSidedRecordsAndRefusals) {
  // The record ends while the truck is on the span: only the unloaded start.
  MeasuredRecord r = Record(2.5, 300.0, 0.0);
  const BaselineReport rep = RemoveBaseline(Beam(), Baseline::kAuto, &r);
  EXPECT_EQ(rep.method, "offset");
  EXPECT_NEAR(rep.offset[0], 300.0, 1e-9 * 300);
  EXPECT_EQ(rep.slope[0], 0.0);
  MeasuredRecord l = Record(2.5, 300.0, 0.0);
  EXPECT_THROW(RemoveBaseline(Beam(), Baseline::kLinear, &l), InputError);
  MeasuredRecord n = Record(2.5, 300.0, 0.0);
  const MeasuredRecord before = n;
  EXPECT_EQ(RemoveBaseline(Beam(), Baseline::kNone, &n).method, "none");
  EXPECT_EQ(n.values, before.values);
}

TEST(ChannelScreen, DeadAndClippedChannelsAreLeftOut) {
  MeasuredRecord r;
  r.file = "rec.csv";
  r.channels = {"good", "dead", "clipped", "low"};
  r.noise = {1.0, 2.0, 3.0, 4.0};
  const int n = 400;
  r.values.resize(n, 4);
  for (int k = 0; k < n; ++k) {
    const double s = std::sin(2 * M_PI * k / 97.0) + 0.01 * std::cos(1.7 * k);
    r.time.push_back(0.01 * k);
    r.values(k, 0) = s;
    r.values(k, 1) = 0.25;               // a dead gauge
    r.values(k, 2) = std::min(s, 0.8);   // the amplifier's limit at 0.8
    r.values(k, 3) = std::max(s, -0.9);  // clipped at the bottom
  }
  EXPECT_TRUE(HasUnusableChannels(r));
  const std::vector<std::string> w = ScreenChannels(&r);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NE(w[0].find("'dead' is dead"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("'clipped' is clipped"), std::string::npos) << w[1];
  EXPECT_NE(w[2].find("smallest value"), std::string::npos) << w[2];
  EXPECT_EQ(r.channels, std::vector<std::string>{"good"});
  EXPECT_EQ(r.noise, std::vector<double>{1.0});
  EXPECT_EQ(r.values.cols(), 1);
  EXPECT_FALSE(HasUnusableChannels(r));
  // Nothing left: refused.
  MeasuredRecord d = r;
  d.values.setConstant(1.0);
  EXPECT_THROW(ScreenChannels(&d), InputError);
}

// Channel corrections (CorrectChannels) undo what a calibration found: a
// record made as gain x response + offset comes back as the response (to
// round-off), its stated noise divided by the gain; a gain that is not
// positive, a non-finite offset or a wrong count is an input error from the
// library, the record untouched.
TEST(ChannelCorrections, UndoGainAndOffset) {
  MeasuredRecord r;
  r.channels = {"a", "b"};
  r.noise = {2.0, 3.0};
  r.values.resize(50, 2);
  Matrix truth(50, 2);
  for (int k = 0; k < 50; ++k) {
    r.time.push_back(0.01 * k);
    truth(k, 0) = std::sin(0.3 * k);
    truth(k, 1) = std::cos(0.2 * k);
  }
  r.values.col(0) = 0.97 * truth.col(0).array() + 0.5;
  r.values.col(1) = 1.03 * truth.col(1).array() - 0.25;
  MeasuredRecord bad = r;
  EXPECT_THROW(CorrectChannels(&bad, {0.97}, {}), InputError);
  EXPECT_THROW(CorrectChannels(&bad, {0.97, 0.0}, {}), InputError);
  EXPECT_THROW(CorrectChannels(&bad, {0.97, -1.0}, {}), InputError);
  EXPECT_THROW(CorrectChannels(&bad, {}, {0.0, NAN}), InputError);
  EXPECT_EQ(bad.values, r.values);
  CorrectChannels(&r, {0.97, 1.03}, {0.5, -0.25});
  EXPECT_LT((r.values - truth).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(r.noise[0], 2.0 / 0.97, 1e-14);
  EXPECT_NEAR(r.noise[1], 3.0 / 1.03, 1e-14);
}

}  // namespace
}  // namespace brvean
