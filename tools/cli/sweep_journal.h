// The journal that makes a sweep resumable: every finished run's
// row is appended to `<output dir>/sweep.partial.csv` as it finishes, so a
// sweep that is stopped (Ctrl-C, SIGTERM, SIGKILL, power) and started again
// with the same config, overrides and --vary runs only what is missing.
//
// Format (text, one line each):
//   brvean-sweep-journal 1 <fingerprint> <runs> <values per row>
//   <index>,<value>,...          (%.17g: the doubles round-trip exactly)
// Rows appear in the order runs finished; a line cut short by a kill (no
// newline, wrong count, unparsable) and everything after it is ignored. The
// fingerprint (FNV-1a over the brvean version, the config after overrides,
// its directory and the --vary specs) decides whether a journal belongs to
// this sweep: another sweep's journal is replaced. Files the config names
// (road profile) are not part of the fingerprint: changing one between a
// stop and a resume is the user's responsibility (documented).
//
// One sweep at a time per directory: the journal is held with an exclusive
// flock; a second sweep into the same directory is refused (InputError).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace brvean {

class SweepJournal {
 public:
  // Opens (or starts) the journal of `directory` for a sweep of `runs` rows of
  // `width` values. Rows of an earlier, matching journal are in done().
  // `name`: the journal's file in `directory` (each MPI rank keeps its own:
  // sweep.partial.csv for the first, sweep.partial.<rank>.csv the others).
  SweepJournal(const std::string& directory, uint64_t fingerprint, size_t runs, size_t width,
               const std::string& name = "sweep.partial.csv");
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  const std::map<size_t, std::vector<double>>& done() const { return done_; }
  // Appends one finished run (flushed to the file before it returns; callers
  // serialise calls).
  void append(size_t index, const std::vector<double>& row);
  // The sweep's files are committed: the journal goes.
  void remove();
  // Why an earlier journal was not used ("" if there was none or it was).
  const std::string& discarded() const { return discarded_; }
  const std::string& path() const { return path_; }

 private:
  // The length of the journal's valid part (0: start a new one).
  size_t load(const std::string& text, uint64_t fingerprint, size_t runs, size_t width);
  void write_all(const std::string& text);
  std::string path_, discarded_;
  int fd_ = -1;  // the journal, open and flock'ed for the sweep's life
  std::map<size_t, std::vector<double>> done_;
};

// FNV-1a, 64 bit.
uint64_t Fingerprint(const std::string& text);

}  // namespace brvean
