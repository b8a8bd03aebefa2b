// Runs across processes: MPI when brvean is built with it
// (libopenmpi-dev found) and started by an MPI launcher (mpirun, srun);
// otherwise one process and these calls do nothing. The commands that split
// work over ranks (sweep, batch) are written against this, never against MPI
// itself, so that the MPI-free build is the same code path with size 1.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

namespace brvean {

// Another rank failed in a step every rank takes together: this rank stops
// quietly with that rank's exit status (the failing rank printed the error).
struct PeerFailed : std::runtime_error {
  explicit PeerFailed(int s) : std::runtime_error("another process failed"), status(s) {}
  int status;
};

struct Ranks {
  int rank = 0, size = 1;
  int local_size = 1;  // ranks on this machine (MPI_COMM_TYPE_SHARED)
  // Threads per rank when the user gives none: the machine's cores shared
  // by its ranks.
  int default_threads() const;
  void barrier() const;
  // Runs f on every rank. If it throws on any rank, every rank throws: the
  // lowest failing rank its own exception, the others PeerFailed with its
  // exit status (2 for bad input, 1 otherwise), so that the error is printed
  // once and no rank waits for one that left.
  void together(const std::function<void()>& f) const;
  // Each rank's (index -> text) entries, merged on rank 0 (the other ranks
  // get theirs back unmerged).
  std::map<size_t, std::string> gather(const std::map<size_t, std::string>& mine) const;
  // Rank 0's value on every rank.
  int broadcast_status(int status) const;
  std::string broadcast(const std::string& text) const;
};

// The processes of this run (size 1 without an MPI launcher).
Ranks CurrentRanks();

// Starts MPI if the process was started by an MPI launcher and brvean was
// built with MPI; finishes it when destroyed. One in main().
class RanksSession {
 public:
  RanksSession(int* argc, char*** argv);
  ~RanksSession();
  RanksSession(const RanksSession&) = delete;
  RanksSession& operator=(const RanksSession&) = delete;
};

}  // namespace brvean
