// Atomic output sets. See output_set.h.
#include "io/output_set.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <system_error>

#include "brvean/errors.h"

namespace brvean {

namespace fs = std::filesystem;

// The text of "%.Pg" with the least P in 15..17 that round-trips (the
// format every output has used), without trying: the shortest round-trip
// significand (std::to_chars, scientific) has k digits; P = max(15, k) (a
// double whose shortest form has k <= 15 digits prints them, zero-padded
// and trimmed, at 15; with k = 16 the closest 16-digit decimal round-trips),
// then to_chars(general, P), which is printf's %.Pg without the locale.
// Checked against the trial loop (tests/csv_table_test.cpp).
size_t FormatDoubleTo(double v, char* out) {
  if (!std::isfinite(v)) return static_cast<size_t>(std::snprintf(out, 40, "%.15g", v));
  char buf[40];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  int first = -1, last = -1, pos = 0;
  for (const char* p = buf; p < r.ptr && *p != 'e'; ++p) {
    if (*p < '0' || *p > '9') continue;
    if (*p != '0') {
      if (first < 0) first = pos;
      last = pos;
    }
    ++pos;
  }
  const int digits = first < 0 ? 1 : last - first + 1;
  const std::to_chars_result g = std::to_chars(out, out + 40, v, std::chars_format::general, std::max(15, digits));
  return static_cast<size_t>(g.ptr - out);
}

std::string FormatDouble(double v) {
  char buf[40];
  return std::string(buf, FormatDoubleTo(v, buf));
}

void AppendDouble(std::string* text, double v) {
  char buf[40];
  text->append(buf, FormatDoubleTo(v, buf));
}

namespace {

constexpr const char* kJournal = ".brvean-commit";
constexpr const char* kStagingPrefix = ".brvean-staging-";

// What a signal handler removes: the staging directories of the live sets,
// their files, and output directories this process made. Changed only with
// the handled signals blocked; read (never allocated) by the handler.
struct Cleanup {
  std::string staging, created;
  std::vector<std::string> files;
};
constexpr int kMaxSets = 16;
Cleanup* g_cleanup[kMaxSets] = {};
std::mutex g_cleanup_mutex;

// Blocks SIGINT, SIGTERM and SIGHUP in this thread for its lifetime.
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsHeld() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};

void OnSignal(int sig) {
  for (Cleanup* c : g_cleanup) {
    if (!c) continue;
    for (const std::string& f : c->files) unlink(f.c_str());
    rmdir(c->staging.c_str());
    if (!c->created.empty()) rmdir(c->created.c_str());
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

Cleanup* Register(const std::string& staging, const std::string& created) {
  SignalsHeld held;
  std::lock_guard<std::mutex> lock(g_cleanup_mutex);
  for (Cleanup*& slot : g_cleanup)
    if (!slot) return slot = new Cleanup{staging, created, {}};
  return nullptr;  // more live sets than tracked: cleaned up by the destructor only
}

Cleanup* Find(const std::string& staging) {
  for (Cleanup* c : g_cleanup)
    if (c && c->staging == staging) return c;
  return nullptr;
}

void Unregister(const std::string& staging) {
  SignalsHeld held;
  std::lock_guard<std::mutex> lock(g_cleanup_mutex);
  for (Cleanup*& slot : g_cleanup)
    if (slot && slot->staging == staging) {
      delete slot;
      slot = nullptr;
    }
}

// An exclusive flock on a directory, released when it goes.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) : fd_(open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) throw RunError(dir + ": cannot open the output directory: " + std::strerror(errno));
    while (flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) throw RunError(dir + ": cannot lock the output directory: " + std::strerror(errno));
  }
  ~DirectoryLock() { close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

bool ProcessAlive(long pid) { return pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

// Finishes a commit that a killed run left (its journal), under the lock.
void FinishInterruptedCommit(const fs::path& dir) {
  const fs::path journal = dir / kJournal;
  std::ifstream in(journal);
  if (!in) return;
  std::string staging, name;
  std::getline(in, staging);
  while (std::getline(in, name)) {
    std::error_code ec;
    const fs::path from = dir / staging / name;
    if (fs::exists(from, ec)) fs::rename(from, dir / name, ec);
  }
  std::error_code ec;
  fs::remove_all(dir / staging, ec);
  fs::remove(journal, ec);
}

// The process id in a name this code gives its staging directories
// (".brvean-staging-PID-N") and temporary files (".NAME.tmpPID"), or -1.
// Parsed by hand: two std::regex cost ~1 ms of every command's start.
long OwnerOf(const std::string& name) {
  // Staging directories: <prefix><pid>-<counter>.
  const std::string prefix = kStagingPrefix;
  if (name.compare(0, prefix.size(), prefix) == 0) {
    const size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos || NumberBetween(name.substr(dash), "-", "") < 0) return -1;
    return NumberBetween(name.substr(0, dash), prefix, "");
  }
  // Temporary files: .<name>.tmp<pid>.
  const size_t tmp = name.rfind(".tmp");
  if (name.size() < 2 || name[0] != '.' || tmp == std::string::npos || tmp < 2) return -1;
  return NumberBetween(name.substr(tmp), ".tmp", "");
}

// Removes staging directories and temporary files of processes that no
// longer exist (a run that was killed), under the lock.
void RemoveStale(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const long owner = OwnerOf(e.path().filename().string());
    if (owner >= 0 && !ProcessAlive(owner)) fs::remove_all(e.path(), ec);
  }
}

}  // namespace

long NumberBetween(const std::string& name, const std::string& head, const std::string& tail, size_t max_digits) {
  if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
      name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
    return -1;
  const std::string digits = name.substr(head.size(), name.size() - head.size() - tail.size());
  if (digits.size() > std::min<size_t>(max_digits, 18) || digits.find_first_not_of("0123456789") != std::string::npos)
    return -1;
  return std::stol(digits);
}

void RemoveStaleTemporaries(const std::string& directory) {
  DirectoryLock lock(directory);
  RemoveStale(directory);
}

void InstallOutputSignalHandlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
  signal(SIGXFSZ, SIG_IGN);  // a file-size limit is then a write error
}

OutputSet::OutputSet(std::string directory) : directory_(std::move(directory)) {
  std::error_code ec;
  if (!fs::exists(directory_, ec)) {
    fs::create_directories(directory_, ec);
    if (ec) throw InputError(directory_ + ": cannot create output directory: " + ec.message());
    created_directory_ = true;
  } else if (!fs::is_directory(directory_, ec)) {
    throw InputError(directory_ + ": output path exists and is not a directory");
  }
  {
    DirectoryLock lock(directory_);
    FinishInterruptedCommit(directory_);
    RemoveStale(directory_);
  }
  static std::atomic<int> counter{0};
  staging_ = (fs::path(directory_) / (kStagingPrefix + std::to_string(getpid()) + "-" + std::to_string(counter++))).string();
  if (mkdir(staging_.c_str(), 0755) != 0) {
    const std::string why = std::strerror(errno);
    if (created_directory_) fs::remove(directory_, ec);
    throw InputError(directory_ + ": cannot write into the output directory: " + why);
  }
  Register(staging_, created_directory_ ? directory_ : "");
}

OutputSet::~OutputSet() {
  std::error_code ec;
  if (!committed_) {
    fs::remove_all(staging_, ec);
    if (created_directory_ && fs::is_empty(directory_, ec)) fs::remove(directory_, ec);
  }
  Unregister(staging_);
}

void OutputSet::write_text(const std::string& name, const std::string& content) {
  const std::string path = (fs::path(staging_) / name).string();
  {
    SignalsHeld held;
    std::lock_guard<std::mutex> lock(g_cleanup_mutex);
    if (Cleanup* c = Find(staging_)) c->files.push_back(path);
  }
  names_.push_back(name);
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw RunError((fs::path(directory_) / name).string() + ": cannot write output file: " + std::strerror(errno));
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed)
    throw RunError((fs::path(directory_) / name).string() + ": cannot write output file: " +
                   std::strerror(ok ? errno : write_errno));
}

std::string OutputSet::add_file(const std::string& name) {
  const std::string path = (fs::path(staging_) / name).string();
  {
    SignalsHeld held;
    std::lock_guard<std::mutex> lock(g_cleanup_mutex);
    if (Cleanup* c = Find(staging_)) c->files.push_back(path);
  }
  names_.push_back(name);
  return path;
}

void OutputSet::write_csv(const std::string& name, const std::vector<std::string>& header, const Matrix& rows) {
  std::string text;
  text.reserve(static_cast<size_t>(rows.size()) * 24 + 256);
  for (size_t c = 0; c < header.size(); ++c) text += (c ? "," : "") + header[c];
  text += "\n";
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      if (c) text += ',';
      AppendDouble(&text, rows(r, c));
    }
    text += '\n';
  }
  write_text(name, text);
}

void OutputSet::commit() {
  const fs::path dir(directory_);
  DirectoryLock lock(directory_);
  std::error_code ec;
  for (const std::string& name : names_)
    if (fs::is_directory(dir / name, ec))
      throw RunError((dir / name).string() + ": cannot move output into place: a directory of that name is in the way");
  {
    // The journal: what to finish should this process die during the renames.
    // Signals are held while its temporary exists: a SIGTERM between its
    // creation and its rename once left `.brvean-commit.tmpPID` behind (the
    // handler knows the staging directory, not this file).
    SignalsHeld held;
    const fs::path journal_temp = dir / (std::string(kJournal) + ".tmp" + std::to_string(getpid()));
    FILE* j = std::fopen(journal_temp.c_str(), "wb");
    if (!j) throw RunError(directory_ + ": cannot write the commit journal: " + std::strerror(errno));
    std::string text = fs::path(staging_).filename().string() + "\n";
    for (const std::string& name : names_) text += name + "\n";
    const bool ok = std::fwrite(text.data(), 1, text.size(), j) == text.size() && std::fflush(j) == 0 &&
                    fsync(fileno(j)) == 0;
    const int write_errno = errno;
    std::fclose(j);
    std::error_code ignored;
    if (!ok) {
      fs::remove(journal_temp, ignored);
      throw RunError(directory_ + ": cannot write the commit journal: " + std::strerror(write_errno));
    }
    fs::rename(journal_temp, dir / kJournal, ec);
    if (ec) {
      fs::remove(journal_temp, ignored);
      throw RunError(directory_ + ": cannot write the commit journal: " + ec.message());
    }
  }
  {
    SignalsHeld held;  // the renames run to the end
    for (const std::string& name : names_) {
      fs::rename(fs::path(staging_) / name, dir / name, ec);
      if (ec) throw RunError((dir / name).string() + ": cannot move output into place: " + ec.message());
    }
    fs::remove(dir / kJournal, ec);
    committed_ = true;
    fs::remove_all(staging_, ec);
  }
}

}  // namespace brvean
