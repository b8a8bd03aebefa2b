// brvean batch as a user runs it: a manifest of records made by a
// finer model at three speeds, identified row by row; each row's folder
// equals what `brvean identify` writes for that record (an independent path:
// one identify per record with --set), the weights are the truck's, a
// stopped batch resumes, a calibration that does not converge is a row with
// that status and exit 1.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "small_deck.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

using brvean_test::Slurp;

class BatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("brvean_batch_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int Run(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
    const std::string cmd = "cd " + dir_.string() + " && " + BRVEAN_EXE + " " + args +
                            " >stdout 2>stderr </dev/null";
    const int raw = std::system(cmd.c_str());
    if (err) *err = Slurp(dir_ / "stderr");
    if (out) *out = Slurp(dir_ / "stdout");
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  // The small deck at `speed` on a finer mesh (18 x 9 against 12 x 6), its
  // response.csv as a record with the channels' names.
  void Record(const std::string& name, double speed) {
    std::ofstream(dir_ / "truth.yaml") << brvean_test::kSmallDeck << kAnalysis;
    ASSERT_EQ(Run("simulate truth.yaml -q -o truth --set bridge.mesh.longitudinal=18 --set bridge.mesh.transverse=9"
                  " --set vehicles[0].speed=" + std::to_string(speed)), 0);
    std::string rec = Slurp(dir_ / "truth" / "response.csv");
    rec.replace(0, rec.find('\n'), "time,front_x,moment:mid,mid_d,g1");
    std::ofstream(dir_ / name) << rec;
  }
  static std::vector<std::vector<std::string>> Table(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {  // RFC 4180: quoted cells may hold commas
      std::vector<std::string> cells(1);
      bool quoted = false;
      for (size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
        else if (c == '"') quoted = !quoted;
        else if (c == ',' && !quoted) cells.emplace_back();
        else cells.back() += c;
      }
      rows.push_back(cells);
    }
    return rows;
  }
  static constexpr const char* kAnalysis =
      "road:\n  approach: 5.0\n  roughness: {model: psd, seed: 2}\n"
      "analysis: {time_step: 0.002, free_vibration: 0.2, method: modal}\n";
  fs::path dir_;
};

const std::string kIdentification = R"(identification:
  measured: {file: unused.csv, units: si, channels: [moment:mid, g1]}
  method: moses
)";

TEST_F(BatchTest, RowsEqualIdentifyPerRecordAndResume) {
  const double speeds[3] = {8.0, 10.0, 12.0};
  for (int k = 0; k < 3; ++k) Record("rec" + std::to_string(k) + ".csv", speeds[k]);
  std::ofstream(dir_ / "id.yaml") << brvean_test::kSmallDeck << kAnalysis << kIdentification;
  // Row b weighs with the smooth-prior identification instead (a config path as a column).
  std::ofstream(dir_ / "m.csv") << "id,record,speed,identification.method\n"
                                   "a,rec0.csv,8.0,\n"
                                   "b,rec1.csv,10.0,tikhonov\n"
                                   "# a comment line\n"
                                   "c,\"rec2.csv\",12.0,\n";
  std::string err, out;
  ASSERT_EQ(Run("batch m.csv id.yaml -o out -j 2", &err, &out), 0) << err;
  const std::string first = Slurp(dir_ / "out" / "batch.csv");
  const auto table = Table(first);
  ASSERT_EQ(table.size(), 4u) << first;
  EXPECT_EQ(first.substr(0, first.find('\n')),
            "id,record,status,speed,axles,axle_weight_1,axle_weight_2,gross_weight,fit_rms,fit_rms_percent,message");
  const char* ids[3] = {"a", "b", "c"};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(ids[k]);
    const auto& row = table[k + 1];
    ASSERT_EQ(row.size(), 11u);
    EXPECT_EQ(row[0], ids[k]);
    EXPECT_EQ(row[2], "ok");
    EXPECT_EQ(std::stod(row[3]), speeds[k]);
    EXPECT_EQ(row[4], "2");
    // The independent path: identify with the row's record and cells as --set.
    const std::string mine = dir_.string() + "/single_" + ids[k];
    std::string set = " --set identification.measured.file=rec" + std::to_string(k) + ".csv --set vehicles[0].speed=" +
                      row[3] + (k == 1 ? " --set identification.method=tikhonov" : "");
    ASSERT_EQ(Run("identify id.yaml -q -o " + mine + set), 0);
    EXPECT_EQ(Slurp(dir_ / "out" / ids[k] / "forces.csv"), Slurp(fs::path(mine) / "forces.csv"));
    EXPECT_EQ(Slurp(dir_ / "out" / ids[k] / "fit.csv"), Slurp(fs::path(mine) / "fit.csv"));
    // Moses' weights (rows a, c) are the truck's static axle loads (5000 and
    // 8000 kg) from a finer mesh's record with the truck's dynamics: within
    // 4% per axle and 2% gross (measured 1.0-2.5% and 0.5-0.6%). (Row b's GCV on a noise-free record from
    // another mesh under-smooths, as CliTest.IdentifyFilesAndIllPosedness-
    // Warning documents: it is checked against identify only.)
    const double g = 9.81, w1 = std::stod(row[5]), w2 = std::stod(row[6]), gross = std::stod(row[7]);
    std::printf("row %s: axle weights %.4f %.4f gross %.4f of the static loads\n", ids[k], w1 / (5000 * g),
                w2 / (8000 * g), gross / (13000 * g));
    if (k != 1) {
      EXPECT_NEAR(w1 / (5000 * g), 1.0, 0.04);
      EXPECT_NEAR(w2 / (8000 * g), 1.0, 0.04);
      EXPECT_NEAR(gross / (13000 * g), 1.0, 0.02);
    }
    EXPECT_NEAR(gross, w1 + w2, 1e-9 * gross);
    // fit_rms against fit.csv recomputed here (all samples, both channels).
    std::istringstream fit(Slurp(dir_ / "out" / ids[k] / "fit.csv"));
    std::string line;
    std::getline(fit, line);
    double r2 = 0, m2 = 0;
    long n = 0;
    while (std::getline(fit, line)) {
      std::stringstream ls(line);
      std::string c;
      std::vector<double> v;
      while (std::getline(ls, c, ',')) v.push_back(std::stod(c));
      for (size_t ch = 1; ch + 1 < v.size(); ch += 2) r2 += (v[ch] - v[ch + 1]) * (v[ch] - v[ch + 1]), m2 += v[ch] * v[ch], ++n;
    }
    EXPECT_NEAR(std::stod(row[8]), std::sqrt(r2 / n), 1e-9 * std::sqrt(m2 / n));
    EXPECT_NEAR(std::stod(row[9]), 100 * std::sqrt(r2 / m2), 1e-9);
  }
  // Stopped batch: row a's folder gone, row c's summary torn. The rerun runs
  // those two, keeps b, and writes the same table.
  fs::remove_all(dir_ / "out" / "a");
  std::ofstream(dir_ / "out" / "c" / "batch_row.yaml") << "fingerprint: 12";
  ASSERT_EQ(Run("batch m.csv id.yaml -o out", &err, &out), 0) << err;
  EXPECT_NE(out.find("3 rows (1 resumed)"), std::string::npos) << out;
  EXPECT_EQ(Slurp(dir_ / "out" / "batch.csv"), first);
  // Another --set is another batch: nothing is resumed.
  ASSERT_EQ(Run("batch m.csv id.yaml -o out --set analysis.modes=12", &err, &out), 0) << err;
  EXPECT_NE(out.find("3 rows (0 resumed)"), std::string::npos) << out;
}

TEST_F(BatchTest, CalibrationRowThatDoesNotConvergeIsReported) {
  Record("rec.csv", 10.0);
  std::ofstream(dir_ / "cal.yaml") << brvean_test::kSmallDeck << kAnalysis << R"(calibration:
  measured: {file: unused.csv, units: strain, channels: [g1]}
  parameters:
    - {path: "vehicles[0].tire_stiffness", initial: 1.5e6, bounds: [1.0e6, 4.0e6]}
)";
  std::ofstream(dir_ / "m.csv") << "record,calibration.max_iterations\nrec.csv,30\nrec.csv,1\n";
  std::string err;
  EXPECT_EQ(Run("batch m.csv cal.yaml --command calibrate -o out -q", &err), 1) << err;
  const auto table = Table(Slurp(dir_ / "out" / "batch.csv"));
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table[0][3], "vehicles[0].tire_stiffness");
  EXPECT_EQ(table[0][4], "std_dev:vehicles[0].tire_stiffness");
  EXPECT_EQ(table[1][2], "ok");
  // The truth is the config's 2.0e6 (the record's own vehicle), recorded on
  // a finer mesh (18 x 9 against 12 x 6) from one gauge: within 8%
  // (measured 4.8% low: the coarse mesh's discretisation error, which the
  // tyre stiffness absorbs).
  EXPECT_NEAR(std::stod(table[1][3]) / 2.0e6, 1.0, 0.08);
  EXPECT_EQ(table[2][2], "not_converged");
  EXPECT_NE(table[2].back().find("did not converge"), std::string::npos);
  for (const char* row : {"row_0001", "row_0002"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / row / "calibrated.yaml")) << row;
}

// The output directory holds one batch's results: a second batch into it
// while one runs is refused (the claim's flock, held here by the test); a
// different batch first removes the other's summary and row folders (with a
// message) and never leaves them beside its own; the same batch resumes and
// removes the staging directories that a killed run left in a row folder;
// a manifest column that would set the record besides `record` is refused.
TEST_F(BatchTest, OneBatchPerDirectoryAndNoLitter) {
  Record("rec0.csv", 8.0);
  Record("rec1.csv", 10.0);
  std::ofstream(dir_ / "id.yaml") << brvean_test::kSmallDeck << kAnalysis << kIdentification;
  std::ofstream(dir_ / "a.csv") << "id,record,speed\na,rec0.csv,8.0\nb,rec1.csv,10.0\n";
  std::ofstream(dir_ / "b.csv") << "id,record,speed\nx,rec1.csv,10.0\n";
  std::string err, out;
  ASSERT_EQ(Run("batch a.csv id.yaml -o out -q", &err), 0) << err;
  // A process that has ended: its pid names the litter of a killed run.
  ASSERT_EQ(std::system(("sh -c 'echo $$ > " + (dir_ / "dead.pid").string() + "'").c_str()), 0);
  const std::string dead = Slurp(dir_ / "dead.pid").substr(0, Slurp(dir_ / "dead.pid").find('\n'));
  const fs::path litter = dir_ / "out" / "a" / (".brvean-staging-" + dead + "-0");
  fs::create_directories(litter);
  std::ofstream(litter / "forces.csv") << "half";
  ASSERT_EQ(Run("batch a.csv id.yaml -o out", &err, &out), 0) << err;
  EXPECT_NE(out.find("2 rows (2 resumed)"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(litter));
  // Another batch: A's rows and summary go before B writes.
  ASSERT_EQ(Run("batch b.csv id.yaml -o out", &err, &out), 0) << err;
  EXPECT_NE(err.find("held another batch's results: removed them (batch.csv, 2 row folders)"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "a"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "b"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "x" / "batch_row.yaml"));
  EXPECT_EQ(Table(Slurp(dir_ / "out" / "batch.csv")).size(), 2u);
  // A batch running into the directory (its claim locked): refused, nothing changed.
  const std::string before = Slurp(dir_ / "out" / "batch.csv");
  {
    const int fd = open((dir_ / "out" / ".brvean-batch").c_str(), O_RDWR);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
    EXPECT_EQ(Run("batch a.csv id.yaml -o out", &err), 2);
    EXPECT_NE(err.find("another batch is running into this directory"), std::string::npos) << err;
    close(fd);
  }
  EXPECT_EQ(Slurp(dir_ / "out" / "batch.csv"), before);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "x" / "batch_row.yaml"));
  // The record named twice.
  std::ofstream(dir_ / "c.csv") << "record,identification.measured.file\nrec0.csv,rec1.csv\n";
  EXPECT_EQ(Run("batch c.csv id.yaml -o out2", &err), 2);
  EXPECT_NE(err.find("c.csv:1: column 'identification.measured.file' would override the record column"),
            std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out2"));
  // -j -1 is not a number of threads.
  EXPECT_EQ(Run("batch a.csv id.yaml -o out3 -j -1", &err), 2);
  EXPECT_FALSE(fs::exists(dir_ / "out3"));
}

}  // namespace
