// Resumable sweeps. See sweep_journal.h.
#include "cli/sweep_journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "brvean/errors.h"

namespace brvean {
namespace {
const char kMagic[] = "brvean-sweep-journal";

std::string Header(uint64_t fingerprint, size_t runs, size_t width) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s 1 %016llx %zu %zu\n", kMagic, static_cast<unsigned long long>(fingerprint),
                runs, width);
  return buf;
}

// One journal row: "index,v1,...,vW" -> index and values; false if the line
// is not exactly that.
bool ParseRow(const std::string& line, size_t runs, size_t width, size_t* index, std::vector<double>* row) {
  const char* s = line.c_str();
  char* end = nullptr;
  errno = 0;
  const unsigned long long i = std::strtoull(s, &end, 10);
  if (end == s || *end != ',' || errno != 0 || i >= runs) return false;
  row->clear();
  while (*end == ',') {
    s = end + 1;
    const double v = std::strtod(s, &end);
    if (end == s) return false;
    row->push_back(v);
  }
  if (*end != '\0' || row->size() != width) return false;
  *index = static_cast<size_t>(i);
  return true;
}
}  // namespace

uint64_t Fingerprint(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

SweepJournal::SweepJournal(const std::string& directory, uint64_t fingerprint, size_t runs, size_t width,
                           const std::string& name)
    : path_(directory + "/" + name) {
  fd_ = open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_ + ": cannot open the sweep journal: " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    close(fd_);
    fd_ = -1;
    throw InputError(directory + ": another sweep is running into this directory (its journal " + path_ +
                     " is locked); wait for it or give another -o");
  }
  std::string text;
  char buf[1 << 16];
  for (ssize_t n; (n = read(fd_, buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw RunError(path_ + ": cannot read the sweep journal: " + std::strerror(errno));
    text.append(buf, static_cast<size_t>(n));
  }
  // Keep the valid part (a torn last line goes), or start anew.
  const size_t keep = load(text, fingerprint, runs, width);
  if (ftruncate(fd_, static_cast<off_t>(keep)) != 0 || lseek(fd_, 0, SEEK_END) < 0)
    throw RunError(path_ + ": cannot write the sweep journal: " + std::strerror(errno));
  if (keep == 0) write_all(Header(fingerprint, runs, width));
}

SweepJournal::~SweepJournal() {
  if (fd_ >= 0) close(fd_);  // releases the lock
}

size_t SweepJournal::load(const std::string& text, uint64_t fingerprint, size_t runs, size_t width) {
  if (text.empty()) return 0;
  const std::string header = Header(fingerprint, runs, width);
  if (text.compare(0, header.size(), header) != 0) {
    discarded_ = text.compare(0, sizeof kMagic - 1, kMagic) == 0
                     ? "from another sweep (different config, overrides, --vary or brvean version)"
                     : "not a sweep journal";
    return 0;
  }
  size_t at = header.size(), index = 0;
  std::vector<double> row;
  for (size_t nl; (nl = text.find('\n', at)) != std::string::npos; at = nl + 1) {
    if (!ParseRow(text.substr(at, nl - at), runs, width, &index, &row)) break;
    done_[index] = row;
  }
  return at;  // a line without its newline was cut short by a kill
}

void SweepJournal::write_all(const std::string& text) {
  for (size_t at = 0; at < text.size();) {
    const ssize_t n = write(fd_, text.data() + at, text.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw RunError(path_ + ": cannot append to the sweep journal: " + std::strerror(errno));
    at += static_cast<size_t>(n);
  }
}

void SweepJournal::append(size_t index, const std::vector<double>& row) {
  std::string line = std::to_string(index);
  char buf[32];
  for (double v : row) {
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    line += buf;
  }
  write_all(line + '\n');
}

void SweepJournal::remove() {
  std::remove(path_.c_str());
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

}  // namespace brvean
