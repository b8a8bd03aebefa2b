// A command's output files as one set: a reader of the output directory sees
// either the set of one run or the set of another, never a mix, and a run
// that fails or is stopped leaves the directory as it was.
//
//  - Before any work: the directory is created if missing and its
//    writability is proven by making a private staging directory in it
//    (`.brvean-staging-<pid>-<n>`): a read-only or missing directory is bad
//    input (exit 2) before the computation, with the system's reason.
//  - Files are written into the staging directory.
//  - commit() takes an exclusive lock on the output directory (flock on the
//    directory itself: concurrent runs into one directory commit one after
//    the other), checks that no final name is a directory, writes a journal
//    (`.brvean-commit`: the staging directory and the names), renames the
//    files into place with SIGINT/SIGTERM/SIGHUP held back, and removes the
//    journal. A run killed mid-commit (SIGKILL, power) leaves the journal: the
//    next OutputSet in that directory finishes the interrupted commit first,
//    so the set becomes the complete new one.
//  - A run that fails, throws or is stopped by SIGINT/SIGTERM/SIGHUP removes
//    its staging directory (and the output directory if it made it and it
//    stayed empty); staging directories of processes that no longer exist are
//    removed by the next run. SIGXFSZ is ignored so that a file-size limit is
//    a write error (exit 1), not a kill.
#pragma once

#include <string>
#include <vector>

#include "brvean/linear_algebra.h"

namespace brvean {

class OutputSet {
 public:
  explicit OutputSet(std::string directory);
  ~OutputSet();  // discards uncommitted files
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  void write_text(const std::string& name, const std::string& content);
  // CSV with one header line and full-precision numbers (%.17g).
  void write_csv(const std::string& name, const std::vector<std::string>& header, const Matrix& rows);
  // A file of the set that the caller writes itself (streamed output, e.g.
  // vehicles.csv as the vehicles are found): its path in the staging
  // directory, committed with the others.
  std::string add_file(const std::string& name);
  // Moves every staged file into place (see above). Throws RunError on IO failure.
  void commit();
  const std::string& directory() const { return directory_; }
  // The staging directory (files written there are committed with the set).
  const std::string& staging() const { return staging_; }

 private:
  std::string directory_, staging_;
  bool created_directory_ = false;
  std::vector<std::string> names_;  // staged files, in the order written
  bool committed_ = false;
};

// Removes, under the directory's lock, the staging directories and
// temporary files that processes which no longer exist left in `directory`
// (what every OutputSet does on its own directory; batch calls it on row
// folders it skips).
void RemoveStaleTemporaries(const std::string& directory);

// Installs the handlers that clean up staging directories on SIGINT, SIGTERM
// and SIGHUP and ignores SIGXFSZ (the command line calls it once).
void InstallOutputSignalHandlers();

// The number in a file name made of `head`, 1 to `max_digits` decimal
// digits and `tail` (the output set's staging names, the sweep's rank
// journals), or -1 if the name is not of that form.
long NumberBetween(const std::string& name, const std::string& head, const std::string& tail, size_t max_digits = 18);

// The text of a double that round-trips: "%.Pg" with the least P in 15..17
// that does. FormatDoubleTo writes it into out (40 chars) and returns its
// length; AppendDouble appends it.
std::string FormatDouble(double v);
size_t FormatDoubleTo(double v, char* out);
void AppendDouble(std::string* text, double v);

}  // namespace brvean
