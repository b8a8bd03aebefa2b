// brvean wim as a user runs it: records made by brvean's forward
// model on a 4x finer mesh (make_wim_record: the vehicle library, noise,
// drift) weighed on the coarse model; the accuracy recomputed here from
// vehicles.csv and the reference (an independent path to accuracy.yaml's
// numbers), a record with a gap, the shipped dataset.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <chrono>
#include <fstream>
#include <thread>
#include <map>
#include <sstream>

#include "test_files.h"

namespace fs = std::filesystem;

namespace {

using brvean_test::Slurp;

const std::string kSource = BRVEAN_SOURCE_DIR;

std::string ErrFile() { return (fs::temp_directory_path() / ("brvean_wim_cli_" + std::to_string(::getpid()) + ".err")).string(); }

int Shell(const std::string& cmd, std::string* err = nullptr) {
  const int raw = std::system((cmd + " 2>" + ErrFile() + " </dev/null").c_str());
  if (err) *err = Slurp(ErrFile());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// Rows of a CSV as name -> cell.
std::vector<std::map<std::string, std::string>> Rows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    size_t start = 0;
    for (size_t c = 0; c < header.size(); ++c) {
      const size_t comma = line.find(',', start);
      row[header[c]] = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      start = comma == std::string::npos ? line.size() : comma + 1;
    }
    rows.push_back(row);
  }
  return rows;
}

struct Score {
  int reference = 0, matched = 0, axles_right = 0, backward = 0, backward_matched = 0, meeting = 0;
  double max_gross_error = 0, max_speed_error = 0, max_spacing_error = 0, mean_time_error = 0;
  std::vector<double> gross;
};

// Each reference vehicle against the result of its direction nearest in
// time (within 0.3 s).
Score Compare(const fs::path& vehicles, const fs::path& reference) {
  Score s;
  const auto found = Rows(vehicles), truth = Rows(reference);
  for (const auto& r : truth) {
    ++s.reference;
    s.backward += r.at("direction") == "-1";
    const double t = std::stod(r.at("time"));
    const std::map<std::string, std::string>* best = nullptr;
    for (const auto& v : found)
      if (v.at("direction") == r.at("direction") && std::abs(std::stod(v.at("time")) - t) < 0.3 && (!best || std::abs(std::stod(v.at("time")) - t) <
                                                                       std::abs(std::stod(best->at("time")) - t)))
        best = &v;
    if (!best) continue;
    ++s.matched;
    s.mean_time_error += std::abs(std::stod(best->at("time")) - t);
    s.backward_matched += r.at("direction") == "-1";
    s.meeting += std::stoi(best->at("presence")) > 1 && r.at("direction") == "-1";
    const double e = 100 * (std::stod(best->at("gross_weight")) / std::stod(r.at("gross_weight")) - 1);
    s.gross.push_back(e);
    s.max_gross_error = std::max(s.max_gross_error, std::abs(e));
    s.max_speed_error = std::max(s.max_speed_error, std::abs(std::stod(best->at("speed")) / std::stod(r.at("speed")) - 1));
    if (best->at("axles") != r.at("axles")) continue;
    ++s.axles_right;
    for (int k = 1; k < std::stoi(r.at("axles")); ++k) {
      const std::string c = "spacing_" + std::to_string(k);
      s.max_spacing_error = std::max(s.max_spacing_error, std::abs(std::stod(best->at(c)) - std::stod(r.at(c))));
    }
  }
  if (s.matched) s.mean_time_error /= s.matched;
  return s;
}

class WimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brvean_wim_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The shipped config pointed at a record in dir_.
  std::string Config(const std::string& record, const std::string& reference) {
    std::string c = Slurp(kSource + "/configs/wim_20m_beam.yaml");
    c = c.substr(0, c.find("\nwim:"));
    c += "\nwim:\n  measured: {file: " + record + ", units: si, channels: [r0, q1, mid, q3, r1]}\n"
         "  detectors: {entry: r0, exit: r1}\n  directions: both\n  reference: " + reference + "\n";
    const fs::path p = dir_ / "wim.yaml";
    std::ofstream(p) << c;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(WimCli, RecordOfAFinerModelIsWeighedWithinTheClass) {
  // Three minutes of traffic (seed 2, 400 trucks/h, 300/h the other way:
  // meeting traffic) on the 80-element full-FE model, 2% noise and drift;
  // weighed on 20 elements.
  ASSERT_EQ(Shell(std::string(BRVEAN_BIN_DIR) + "/make_wim_record " + kSource + "/configs/wim_20m_beam.yaml -o " +
                dir_.string() + " --duration 180 --flow 400 --opposite-flow 300 --seed 2 "
                "--set bridge.mesh.longitudinal=80 -j 2 >/dev/null"),
            0);
  std::string err;
  ASSERT_EQ(Shell(std::string(BRVEAN_EXE) + " wim " + Config("record.csv", "reference.csv") + " -q -o " +
                (dir_ / "out").string(), &err), 0) << err;
  const Score s = Compare(dir_ / "out" / "vehicles.csv", dir_ / "reference.csv");
  std::printf("wim: %d of %d found, %d with the right axle count; gross error max %.2f%%, speed %.3f%%, spacing %.3f m\n",
              s.matched, s.reference, s.axles_right, s.max_gross_error, 100 * s.max_speed_error, s.max_spacing_error);
  // The targets: detection >= 99%, axle count >= 98%, speed within
  // 2%, spacings within 0.1 m; every gross weight within 10% (class B(10)'s
  // tolerance; measured: all found, max 3.5%).
  EXPECT_GE(s.matched, 0.99 * s.reference);
  EXPECT_GE(s.axles_right, 0.98 * s.matched);
  // The opposite lane's vehicles are found as well, some weighed together
  // with a vehicle they met on the span.
  std::printf("wim: %d of %d backward found, %d of them weighed with another\n", s.backward_matched, s.backward,
              s.meeting);
  EXPECT_GE(s.backward, 10);
  EXPECT_GE(s.backward_matched, 0.99 * s.backward);
  EXPECT_GE(s.meeting, 1);
  EXPECT_LT(s.max_speed_error, 0.02);
  EXPECT_LT(s.max_spacing_error, 0.1);
  EXPECT_LT(s.max_gross_error, 10.0);
  // The stream's clock keeps the record's: its step is estimated over many
  // rows, not from the first difference of times rounded to 1 us (0.001953
  // for 1/512 s put the clock 6 ms behind by the middle of these 3 minutes,
  // 0.23 s after an hour). Measured: 0.6 ms mean.
  EXPECT_LT(s.mean_time_error, 0.002);
  // accuracy.yaml says the same as this independent count.
  const YAML::Node a = YAML::LoadFile((dir_ / "out" / "accuracy.yaml").string());
  EXPECT_EQ(a["vehicles"]["matched"].as<int>(), s.matched);
  EXPECT_EQ(a["vehicles"]["reference"].as<int>(), s.reference);
  double mean = 0;
  for (double e : s.gross) mean += e / s.gross.size();
  EXPECT_NEAR(a["criteria"]["gross_weight"]["mean_percent"].as<double>(), mean, 1e-4);
  EXPECT_EQ(a["criteria"]["gross_weight"]["class"].as<std::string>(), "A(5)");

  // The same record with 2 s cut out of it (a gap in the logging): the
  // stream ends before the gap and starts again after it; the vehicles away
  // from the gap are found as before (within 10 ms: the blocks after the gap
  // are cut at other times, so their noise estimates differ slightly).
  std::ifstream in(dir_ / "record.csv");
  std::ofstream cut(dir_ / "gap.csv");
  std::string line;
  std::getline(in, line);
  cut << line << "\n";
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t < 90.0 || t >= 92.0) cut << line << "\n";
  }
  cut.close();
  ASSERT_EQ(Shell(std::string(BRVEAN_EXE) + " wim " + Config("gap.csv", "reference.csv") + " -q -o " +
                (dir_ / "gap").string(), &err), 0) << err;
  EXPECT_EQ(YAML::LoadFile((dir_ / "gap" / "wim.yaml").string())["gaps"].as<int>(), 1);
  const auto before = Rows(dir_ / "out" / "vehicles.csv"), after = Rows(dir_ / "gap" / "vehicles.csv");
  int kept = 0, away = 0;
  for (const auto& v : before) {
    const double t = std::stod(v.at("time"));
    if (t > 85.0 && t < 93.0) continue;  // on the span around the gap
    ++away;
    for (const auto& w : after) kept += std::abs(std::stod(w.at("time")) - t) < 0.01;
  }
  EXPECT_EQ(kept, away);
}

TEST_F(WimCli, ShippedDatasetAsDocumented) {
  // datasets/wim/beam20_2min (30 trucks, 9 of them in the opposite lane, 13
  // on the span with another): docs/wim.md quotes 29 found (the one missed an
  // empty two-axle truck of 54 kN whose front axle the far detector does not
  // see), none false, axle counts all right, every gross weight within 10%
  // (the worst -9.4%: the vehicle just before the missed one, which the
  // weighing window's drift terms absorb part of).
  std::string err;
  ASSERT_EQ(Shell(std::string(BRVEAN_EXE) + " wim " + kSource + "/configs/wim_20m_beam.yaml -q -o " +
                (dir_ / "out").string(), &err), 0) << err;
  const Score s = Compare(dir_ / "out" / "vehicles.csv", kSource + "/datasets/wim/beam20_2min/reference.csv");
  EXPECT_EQ(s.reference, 30);
  EXPECT_EQ(s.backward, 9);
  EXPECT_GE(s.matched, 29);
  EXPECT_EQ(s.backward_matched, s.backward);
  EXPECT_EQ(s.axles_right, s.matched);
  EXPECT_LT(s.max_gross_error, 10.0);
  EXPECT_LT(s.max_speed_error, 0.02);
  EXPECT_LT(s.max_spacing_error, 0.1);
  EXPECT_EQ(Rows(dir_ / "out" / "vehicles.csv").size(), static_cast<size_t>(s.matched));  // no false events
  // Columns for 13 axles, the class and the quality flag: on this record the
  // one fit above 30% of the signal (37%: the -9.4% vehicle) is flagged.
  std::ifstream in(dir_ / "out" / "vehicles.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find(",spacing_12,axle_weight_1,"), std::string::npos) << header;
  EXPECT_NE(header.find(",axle_weight_13,gross_weight,"), std::string::npos) << header;
  EXPECT_EQ(header.substr(header.size() - 11), ",class,flag") << header;
  const std::string wim_yaml = Slurp((dir_ / "out" / "wim.yaml").string());
  EXPECT_NE(wim_yaml.find("flagged: 1"), std::string::npos) << wim_yaml;
}

// --follow: the shipped record written into a file in 8 pieces, 0.25 s
// apart, the first cut in the middle of a line, while brvean follows it
// (stopping 1.5 s after the last piece); and the same record on standard
// input (measured.file: "-"). vehicles.csv is the same, byte for byte, as
// the whole file's (the stream does not depend on how the record arrives).
TEST_F(WimCli, FollowsAGrowingRecordAndStandardInput) {
  const std::string record = Slurp(kSource + "/datasets/wim/beam20_2min/record.csv");
  const std::string reference = kSource + "/datasets/wim/beam20_2min/reference.csv";
  std::string err;
  ASSERT_EQ(Shell(std::string(BRVEAN_EXE) + " wim " + Config(kSource + "/datasets/wim/beam20_2min/record.csv", reference) +
                      " -q -o " + (dir_ / "whole").string(), &err), 0) << err;
  const std::string whole = Slurp((dir_ / "whole" / "vehicles.csv").string());
  const fs::path growing = dir_ / "growing.csv";
  const size_t first = record.size() / 3 + 7;  // not at a line end
  ASSERT_NE(record[first - 1], '\n');
  std::ofstream(growing, std::ios::binary) << record.substr(0, first);
  std::thread writer([&] {
    const size_t piece = (record.size() - first) / 7 + 1;
    for (size_t at = first; at < record.size(); at += piece) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      std::ofstream(growing, std::ios::binary | std::ios::app) << record.substr(at, piece);
    }
  });
  const int status = Shell(std::string(BRVEAN_EXE) + " wim " + Config(growing.string(), reference) +
                           " --follow --idle 1.5 -q -o " + (dir_ / "follow").string(), &err);
  writer.join();
  ASSERT_EQ(status, 0) << err;
  EXPECT_EQ(Slurp((dir_ / "follow" / "vehicles.csv").string()), whole);

  std::string config = Slurp(Config(growing.string(), reference));
  config.replace(config.find("file: " + growing.string()), 6 + growing.string().size(), "file: \"-\"");
  std::ofstream(dir_ / "stdin.yaml") << config;
  // (Shell's own stdin is /dev/null: the redirection inside a shell of its own.)
  ASSERT_EQ(Shell("sh -c '" + std::string(BRVEAN_EXE) + " wim " + (dir_ / "stdin.yaml").string() + " --follow -q -o " +
                      (dir_ / "stdin").string() + " < " + growing.string() + "'", &err), 0) << err;
  EXPECT_EQ(Slurp((dir_ / "stdin" / "vehicles.csv").string()), whole);
  // Standard input without --follow is refused.
  EXPECT_EQ(Shell("sh -c '" + std::string(BRVEAN_EXE) + " wim " + (dir_ / "stdin.yaml").string() + " -q -o " +
                      (dir_ / "x").string() + " < " + growing.string() + "'", &err), 2);
  EXPECT_NE(err.find("needs --follow"), std::string::npos) << err;
}

// Every reader speaks one CSV dialect (csv_table.h) and a record in the
// wrong unit is refused with the reason:
//  - the shipped record saved by a spreadsheet (a BOM, CRLF, every cell of
//    the first 2000 rows quoted, '+' before the positive numbers) gives
//    vehicles.csv byte for byte as the plain file;
//  - its time column in milliseconds (the step reads 1.95 "s"), or a record
//    sampled every 100 s: exit 2 naming the step and the rule (two samples
//    between the closest axles at the top speed: 0.8 m / 40 m/s / 2 = 10 ms);
//  - a line of 3 MB (a logger that lost its line ends): exit 2 at once,
//    naming the line, in a message of a few hundred bytes;
//  - a reference list with a header only, or `presence: 1e300`: exit 2.
TEST_F(WimCli, RecordDialectsAndUnitsAsTheOtherReaders) {
  const std::string record = Slurp(kSource + "/datasets/wim/beam20_2min/record.csv");
  const std::string reference = kSource + "/datasets/wim/beam20_2min/reference.csv";
  std::vector<std::string> lines;
  for (size_t a = 0, b; a < record.size(); a = b + 1) {
    b = record.find('\n', a);
    if (b == std::string::npos) b = record.size();
    lines.push_back(record.substr(a, b - a));
  }
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  };
  auto run = [&](const std::string& rec, const std::string& ref, const std::string& out, std::string* err) {
    return Shell(std::string(BRVEAN_EXE) + " wim " + Config(rec, ref) + " -q -o " + (dir_ / out).string(), err);
  };
  std::string err;
  ASSERT_EQ(run(kSource + "/datasets/wim/beam20_2min/record.csv", reference, "plain", &err), 0) << err;
  std::string sheet = "\xEF\xBB\xBF";
  for (size_t k = 0; k < lines.size(); ++k) {
    std::string row;
    std::stringstream cells(lines[k]);
    for (std::string c; std::getline(cells, c, ',');) {
      if (!row.empty()) row += ",";
      const bool number = k > 0 && c[0] != '-';
      row += k <= 2000 ? "\"" + std::string(number ? "+" : "") + c + "\"" : (number ? "+" : "") + c;
    }
    sheet += row + "\r\n";
  }
  ASSERT_EQ(run(write("sheet.csv", sheet), reference, "sheet", &err), 0) << err;
  EXPECT_EQ(Slurp((dir_ / "sheet" / "vehicles.csv").string()), Slurp((dir_ / "plain" / "vehicles.csv").string()));

  // Time in milliseconds; sampled every 100 s.
  for (double scale : {1000.0, 51200.0}) {
    std::string text = lines[0] + "\n";
    for (size_t k = 1; k < 3000 && k < lines.size(); ++k) {
      const size_t comma = lines[k].find(',');
      char t[40];
      std::snprintf(t, sizeof t, "%.6f", std::stod(lines[k].substr(0, comma)) * scale);
      text += t + lines[k].substr(comma) + "\n";
    }
    EXPECT_EQ(run(write("scaled.csv", text), reference, "scaled", &err), 2) << scale;
    EXPECT_NE(err.find("needs a step of at most 0.01 s"), std::string::npos) << err;
    EXPECT_EQ(err.find("milliseconds") != std::string::npos, scale == 1000.0) << err;
    EXPECT_FALSE(fs::exists(dir_ / "scaled" / "vehicles.csv"));
  }
  // A 3 MB line.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(run(write("long.csv", lines[0] + "\n" + lines[1] + "\n" + std::string(3u << 20, '1') + "\n"), reference,
                "long", &err), 2);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
  EXPECT_NE(err.find("long.csv:3: a line longer than 1024 KiB"), std::string::npos) << err;
  EXPECT_LT(err.size(), 400u) << err.size();
  // Reference lists.
  const std::string ref_text = Slurp(reference);
  const std::string ref_header = ref_text.substr(0, ref_text.find('\n') + 1);
  EXPECT_EQ(run(kSource + "/datasets/wim/beam20_2min/record.csv", write("ref0.csv", ref_header), "ref0", &err), 2);
  EXPECT_NE(err.find("no vehicles (only a header)"), std::string::npos) << err;
  std::string second = ref_text.substr(ref_header.size());
  second = second.substr(0, second.find('\n'));
  const size_t presence_at = second.rfind(",1,1");
  ASSERT_NE(presence_at, std::string::npos);
  second.replace(presence_at, 4, ",1e300,1");
  EXPECT_EQ(run(kSource + "/datasets/wim/beam20_2min/record.csv", write("refp.csv", ref_header + second + "\n"), "refp",
                &err), 2);
  EXPECT_NE(err.find("presence must be a whole number 0..1000"), std::string::npos) << err;
  // `brvean influence --unit`'s file as the weighing's lines: its position
  // column and kind:name columns, on the grid the model lines use (0.05 m
  // for 20 m), so vehicles.csv is the model lines' byte for byte.
  const std::string shipped = kSource + "/configs/wim_20m_beam.yaml";
  ASSERT_EQ(Shell(std::string(BRVEAN_EXE) + " influence " + shipped + " --unit -q -o " + (dir_ / "il").string(), &err), 0)
      << err;
  ASSERT_EQ(Shell(std::string(BRVEAN_EXE) + " wim " + shipped + " -q -o " + (dir_ / "model_lines").string(), &err), 0)
      << err;
  ASSERT_EQ(Shell(std::string(BRVEAN_EXE) + " wim " + shipped + " -q -o " + (dir_ / "file_lines").string() +
                      " --set wim.influence_lines=" + (dir_ / "il" / "influence.csv").string(), &err), 0)
      << err;
  EXPECT_EQ(Slurp((dir_ / "file_lines" / "vehicles.csv").string()), Slurp((dir_ / "model_lines" / "vehicles.csv").string()));
}

}  // namespace
