// The output directory as a reader sees it (output_set.h), with the real
// executable: a run stopped by SIGINT or SIGTERM leaves the directory as it
// was; one killed outright leaves a staging directory that the next run
// removes; one killed during its commit leaves a journal that the next run
// finishes; two runs into one directory at once leave one run's complete set;
// a directory in the way of a file is refused before any file is replaced;
// and a read-only directory is refused before the computation.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "small_deck.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

using brvean_test::Slurp;

const std::string kSource = BRVEAN_SOURCE_DIR;

// Starts `brvean ARGS...` with stdout/stderr to files in `dir`; returns its pid.
pid_t Start(const fs::path& dir, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    freopen((dir / "stdout").c_str(), "w", stdout);
    freopen((dir / "stderr").c_str(), "w", stderr);
    std::vector<char*> argv;
    std::string exe = BRVEAN_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// Entries of a directory (names), sorted.
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class OutputSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brvean_outputs_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "c.yaml") << brvean_test::kSmallDeck
                                   << "analysis: {time_step: 0.002, free_vibration: 0.2, method: modal}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  // A calibration long enough to be stopped in the middle (the shipped one, ~15 s).
  std::vector<std::string> Long(const fs::path& out) const {
    return {"calibrate", kSource + "/configs/ma_tau_wai_calibrate.yaml", "-q", "-o", out.string()};
  }
  fs::path dir_;
};

// SIGINT and SIGTERM during the computation: the process ends by the signal,
// a directory it made is gone, an existing one holds what it held.
TEST_F(OutputSetTest, StoppedRunLeavesTheDirectoryAsItWas) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path fresh = dir_ / ("fresh" + std::to_string(sig)), kept = dir_ / ("kept" + std::to_string(sig));
    fs::create_directories(kept);
    std::ofstream(kept / "keep.txt") << "an earlier result\n";
    const pid_t a = Start(dir_, Long(fresh)), b = Start(dir_, Long(kept));
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    ASSERT_TRUE(fs::exists(fresh)) << "the run has not started";
    kill(a, sig);
    kill(b, sig);
    const int sa = Wait(a), sb = Wait(b);
    EXPECT_TRUE(WIFSIGNALED(sa) && WTERMSIG(sa) == sig) << sa;
    EXPECT_TRUE(WIFSIGNALED(sb) && WTERMSIG(sb) == sig) << sb;
    EXPECT_FALSE(fs::exists(fresh)) << "a directory the stopped run made is left";
    EXPECT_EQ(Entries(kept), std::vector<std::string>{"keep.txt"});
  }
}

// SIGKILL cannot be handled: the staging directory stays, and the next run
// into the directory removes it (its process is gone).
TEST_F(OutputSetTest, StagingOfAKilledRunIsRemovedByTheNext) {
  const fs::path out = dir_ / "out";
  const pid_t a = Start(dir_, Long(out));
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  kill(a, SIGKILL);
  Wait(a);
  bool staging = false;
  for (const auto& name : Entries(out)) staging = staging || name.rfind(".brvean-staging-", 0) == 0;
  ASSERT_TRUE(staging) << "expected the killed run's staging directory";
  const pid_t b = Start(dir_, {"modes", (dir_ / "c.yaml").string(), "-q", "-o", out.string()});
  EXPECT_EQ(WEXITSTATUS(Wait(b)), 0) << Slurp(dir_ / "stderr");
  EXPECT_EQ(Entries(out), (std::vector<std::string>{"mode_shapes.csv", "modes.yaml"}));
}

// Leftovers named by a process that does not exist (pid 999999: above the
// default pid_max of 32768, as the other tests here assume) are removed by
// the next run; names that only look like them are left alone.
TEST_F(OutputSetTest, LeftoversOfDeadProcessesAreRemovedAndLookAlikesKept) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out / ".brvean-staging-999999-3");
  std::ofstream(out / ".modes.yaml.tmp999999") << "partial\n";       // a dead process's temporary file
  std::ofstream(out / ".modes.yaml.tmpx999999") << "not ours\n";     // no number after .tmp
  fs::create_directories(out / ".brvean-staging-999999-");            // no counter
  fs::create_directories(out / ".brvean-staging-12a-0");              // not a pid
  const pid_t b = Start(dir_, {"modes", (dir_ / "c.yaml").string(), "-q", "-o", out.string()});
  EXPECT_EQ(WEXITSTATUS(Wait(b)), 0) << Slurp(dir_ / "stderr");
  EXPECT_EQ(Entries(out), (std::vector<std::string>{".brvean-staging-12a-0", ".brvean-staging-999999-",
                                                    ".modes.yaml.tmpx999999", "mode_shapes.csv", "modes.yaml"}));
}

// A commit interrupted after its journal and some renames (as a kill during
// the renames leaves it): the next run finishes it first, so the directory
// holds the interrupted run's complete set, then its own files.
TEST_F(OutputSetTest, InterruptedCommitIsFinishedByTheNextRun) {
  const fs::path out = dir_ / "out", staging = out / ".brvean-staging-999999-0";
  fs::create_directories(staging);
  std::ofstream(out / "a.csv") << "new a\n";  // already renamed before the kill
  std::ofstream(out / "b.csv") << "old b\n";
  std::ofstream(staging / "b.csv") << "new b\n";  // still staged
  std::ofstream(out / ".brvean-commit") << ".brvean-staging-999999-0\na.csv\nb.csv\n";
  const pid_t b = Start(dir_, {"modes", (dir_ / "c.yaml").string(), "-q", "-o", out.string()});
  EXPECT_EQ(WEXITSTATUS(Wait(b)), 0) << Slurp(dir_ / "stderr");
  EXPECT_EQ(Slurp(out / "a.csv"), "new a\n");
  EXPECT_EQ(Slurp(out / "b.csv"), "new b\n");
  EXPECT_EQ(Entries(out), (std::vector<std::string>{"a.csv", "b.csv", "mode_shapes.csv", "modes.yaml"}));
}

// Two runs at once into one directory, at two speeds: both succeed and the
// files are one run's set (summary.yaml's peak is the peak of response.csv's
// column). Repeated, as the interleaving varies.
TEST_F(OutputSetTest, ConcurrentRunsLeaveOneRunsCompleteSet) {
  const fs::path out = dir_ / "out";
  for (int round = 0; round < 4; ++round) {
    const pid_t a = Start(dir_, {"simulate", (dir_ / "c.yaml").string(), "-q", "-o", out.string(), "--set",
                                 "vehicles[0].speed=8"});
    const pid_t b = Start(dir_, {"simulate", (dir_ / "c.yaml").string(), "-q", "-o", out.string(), "--set",
                                 "vehicles[0].speed=15"});
    EXPECT_EQ(WEXITSTATUS(Wait(a)), 0);
    EXPECT_EQ(WEXITSTATUS(Wait(b)), 0);
    // The peak of moment:mid in response.csv (column 2: time, front_x:0, moment:mid).
    std::istringstream rows(Slurp(out / "response.csv"));
    std::string line;
    std::getline(rows, line);
    double peak = -1e300;
    while (std::getline(rows, line)) {
      std::istringstream cells(line);
      std::string cell;
      for (int c = 0; c < 3; ++c) std::getline(cells, cell, ',');
      peak = std::max(peak, std::stod(cell));
    }
    const std::string summary = Slurp(out / "summary.yaml");
    const size_t at = summary.find("moment:mid:");
    ASSERT_NE(at, std::string::npos);
    const double max = std::stod(summary.substr(summary.find("max:", at) + 4));
    EXPECT_NEAR(max / peak, 1.0, 1e-9) << "response.csv and summary.yaml come from different runs";
    for (const auto& name : Entries(out)) EXPECT_NE(name.rfind(".brvean", 0), 0u) << name;
  }
}

// A directory where a file of the set goes: refused (exit 1) before any file
// of the set is replaced.
TEST_F(OutputSetTest, DirectoryInTheWayReplacesNothing) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out / "summary.yaml");
  std::ofstream(out / "response.csv") << "an earlier result\n";
  const pid_t a = Start(dir_, {"simulate", (dir_ / "c.yaml").string(), "-q", "-o", out.string()});
  const int status = Wait(a);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(Slurp(dir_ / "stderr").find("a directory of that name is in the way"), std::string::npos)
      << Slurp(dir_ / "stderr");
  EXPECT_EQ(Slurp(out / "response.csv"), "an earlier result\n");
  EXPECT_EQ(Entries(out), (std::vector<std::string>{"response.csv", "summary.yaml"}));
}

// An output directory that cannot be written is bad input before the work:
// the long calibration ends at once.
TEST_F(OutputSetTest, UnwritableDirectoryIsRefusedBeforeTheWork) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t a = Start(dir_, Long("/proc/self"));
  const int status = Wait(a);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(Slurp(dir_ / "stderr").find("cannot write into the output directory"), std::string::npos);
  EXPECT_LT(seconds, 5.0) << "refused only after the calibration";
}

// Sweeps stream their rows into a journal and resume (sweep_journal.h).
// A sweep of `runs` crossings, slow enough (-j 1, about 0.2 s a run here) to
// be stopped in the middle.
std::vector<std::string> SlowSweep(const fs::path& config, const fs::path& out, int runs) {
  return {"sweep", config.string(), "-q", "-j", "1", "-o", out.string(),
          "--vary", "vehicles[0].speed=8:20:" + std::to_string(runs), "--set", "analysis.time_step=0.0001"};
}

// Lines of the journal after its header (rows of finished runs).
int JournalRows(const fs::path& out) {
  const std::string j = fs::exists(out / "sweep.partial.csv") ? Slurp(out / "sweep.partial.csv") : "";
  const long lines = std::count(j.begin(), j.end(), '\n');
  return lines > 0 ? static_cast<int>(lines - 1) : 0;
}

// Waits until the journal of `out` holds at least `rows` rows (false after 120 s).
bool WaitForRows(const fs::path& out, int rows) {
  for (int k = 0; k < 6000 && JournalRows(out) < rows; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return JournalRows(out) >= rows;
}

// Killed outright (SIGKILL) after some runs, with a row cut short at the end
// of its journal (as a kill during a write leaves it): the sweep started again
// says how many runs it resumes, runs only the others, and writes the table
// an uninterrupted sweep writes, byte for byte (the journal holds %.17g
// numbers, which round-trip); the journal goes with the commit (and one of a
// rank the resume does not have, whose rows count as done). Stopped by
// SIGINT, a sweep keeps its journal too (the directory it made is not empty).
TEST_F(OutputSetTest, StoppedSweepResumesToTheSameTable) {
  const int runs = 24;
  const fs::path whole = dir_ / "whole", out = dir_ / "out";
  ASSERT_EQ(WEXITSTATUS(Wait(Start(dir_, SlowSweep(dir_ / "c.yaml", whole, runs)))), 0) << Slurp(dir_ / "stderr");
  EXPECT_FALSE(fs::exists(whole / "sweep.partial.csv"));
  const pid_t a = Start(dir_, SlowSweep(dir_ / "c.yaml", out, runs));
  ASSERT_TRUE(WaitForRows(out, 3));
  kill(a, SIGKILL);
  Wait(a);
  const int done = JournalRows(out);
  ASSERT_GE(done, 3);
  ASSERT_LT(done, runs) << "the sweep finished before it was killed: make it slower";
  // The last row moved into the journal of a rank 1 that this resume does
  // not have (a sweep stopped under mpirun -n 2 and resumed on one process):
  // its rows count as done and it goes with the commit.
  {
    std::istringstream lines(Slurp(out / "sweep.partial.csv"));
    std::vector<std::string> l;
    for (std::string line; std::getline(lines, line);) l.push_back(line);
    ASSERT_EQ(static_cast<int>(l.size()), done + 1);
    std::ofstream own(out / "sweep.partial.csv", std::ios::trunc), rank1(out / "sweep.partial.1.csv");
    for (int k = 0; k < done; ++k) own << l[k] << "\n";
    rank1 << l[0] << "\n" << l[done] << "\n";
  }
  std::ofstream(out / "sweep.partial.csv", std::ios::app) << "7,1.25e-0";  // torn: no newline
  std::vector<std::string> resume = SlowSweep(dir_ / "c.yaml", out, runs);
  resume.erase(resume.begin() + 2);  // without -q: the resume message
  ASSERT_EQ(WEXITSTATUS(Wait(Start(dir_, resume))), 0) << Slurp(dir_ / "stderr");
  const std::string err = Slurp(dir_ / "stderr");
  EXPECT_NE(err.find("resuming: " + std::to_string(done) + " of " + std::to_string(runs) + " runs done"),
            std::string::npos) << err;
  EXPECT_EQ(Slurp(out / "sweep.csv"), Slurp(whole / "sweep.csv"));
  EXPECT_NE(Slurp(out / "sweep.yaml").find("runs_resumed: " + std::to_string(done)), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "sweep.partial.csv"));
  EXPECT_FALSE(fs::exists(out / "sweep.partial.1.csv"));

  const fs::path stopped = dir_ / "stopped";
  const pid_t b = Start(dir_, SlowSweep(dir_ / "c.yaml", stopped, runs));
  ASSERT_TRUE(WaitForRows(stopped, 1));
  kill(b, SIGINT);
  const int sb = Wait(b);
  EXPECT_TRUE(WIFSIGNALED(sb) && WTERMSIG(sb) == SIGINT) << sb;
  EXPECT_EQ(Entries(stopped), std::vector<std::string>{"sweep.partial.csv"});
}

// One sweep at a time into a directory: a second one while the first runs is
// refused (exit 2, naming the lock) and leaves the first's journal alone; a
// journal of another sweep (other --vary) is replaced, with a message.
TEST_F(OutputSetTest, SweepJournalBelongsToOneSweep) {
  const fs::path out = dir_ / "out";
  const pid_t a = Start(dir_, SlowSweep(dir_ / "c.yaml", out, 24));
  ASSERT_TRUE(WaitForRows(out, 1));
  const fs::path second = dir_ / "second";
  fs::create_directories(second);
  const pid_t b = Start(second, SlowSweep(dir_ / "c.yaml", out, 24));
  const int sb = Wait(b);
  kill(a, SIGKILL);
  Wait(a);
  EXPECT_EQ(WEXITSTATUS(sb), 2);
  EXPECT_NE(Slurp(second / "stderr").find("another sweep is running into this directory"), std::string::npos)
      << Slurp(second / "stderr");
  const int done = JournalRows(out);
  EXPECT_GE(done, 1);

  std::vector<std::string> other = SlowSweep(dir_ / "c.yaml", out, 3);
  other.erase(other.begin() + 2);  // without -q
  ASSERT_EQ(WEXITSTATUS(Wait(Start(dir_, other))), 0) << Slurp(dir_ / "stderr");
  const std::string err = Slurp(dir_ / "stderr");
  EXPECT_NE(err.find("replaced a journal from another sweep"), std::string::npos) << err;
  EXPECT_EQ(err.find("resuming"), std::string::npos) << err;
  const std::string table = Slurp(out / "sweep.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4);  // header + 3 runs
}

}  // namespace
