// distributed.h: MPI through the module libbrvean_mpi.so (mpi_module.h),
// loaded when an MPI launcher started the process; one process otherwise.
#include "parallel/distributed.h"

#include <dlfcn.h>
#include <unistd.h>
#include <yaml-cpp/exceptions.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "brvean/errors.h"
#include "brvean/thread_pool.h"
#include "parallel/mpi_module.h"

namespace brvean {
namespace {

const BrveanMpiApi* g_api = nullptr;  // set while MPI runs (RanksSession)
int g_local_size = 1;

int StatusOf(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError&) {
    return 2;
  } catch (const YAML::Exception&) {
    return 2;
  } catch (const PeerFailed& p) {
    return p.status;
  } catch (...) {
    return 1;
  }
}

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// The directory of the running executable ("" if unknown).
std::string ExecutableDirectory() {
  std::vector<char> path(4096);
  const ssize_t n = readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (n <= 0) return "";
  const std::string exe(path.data(), static_cast<size_t>(n));
  const size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "" : exe.substr(0, slash);
}

// The MPI module: $BRVEAN_MPI_MODULE, else beside the executable (the build
// tree), else <prefix>/lib/brvean/ for <prefix>/bin/brvean (installed).
// Loaded once; nullptr if there is none (brvean built without MPI).
const BrveanMpiApi* LoadMpiModule() {
  static const BrveanMpiApi* api = [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("BRVEAN_MPI_MODULE")) candidates.push_back(env);
    const std::string dir = ExecutableDirectory();
    if (!dir.empty()) {
      candidates.push_back(dir + "/libbrvean_mpi.so");
      candidates.push_back(dir + "/../lib/brvean/libbrvean_mpi.so");
    }
    for (const std::string& c : candidates) {
      // RTLD_GLOBAL: Open MPI's own components (dlopen'ed by MPI_Init) look
      // for libmpi's symbols in the global scope; a locally loaded libmpi
      // broke them before Open MPI 3 (open-mpi/ompi#3705), and mpi4py loads
      // it globally for the same reason.
      void* handle = dlopen(c.c_str(), RTLD_NOW | RTLD_GLOBAL);
      if (!handle) continue;
      using Entry = const BrveanMpiApi* (*)();
      const auto entry = reinterpret_cast<Entry>(dlsym(handle, "brvean_mpi_api"));
      const BrveanMpiApi* a = entry ? entry() : nullptr;
      if (a && a->version == kBrveanMpiApiVersion) return a;
      dlclose(handle);
    }
    return static_cast<const BrveanMpiApi*>(nullptr);
  }();
  return api;
}

}  // namespace

RanksSession::RanksSession(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return;
  const BrveanMpiApi* api = LoadMpiModule();
  if (!api) {
    std::fprintf(stderr,
                 "brvean: warning: started by an MPI launcher, but brvean was built without MPI "
                 "(no libbrvean_mpi.so): this process runs the whole job on its own\n");
    return;
  }
  if (api->init(argc, argv, &g_local_size) != 0) {
    std::fprintf(stderr, "brvean: warning: MPI did not start: this process runs the whole job on its own\n");
    return;
  }
  g_api = api;
}

RanksSession::~RanksSession() {
  if (g_api) g_api->finalize();
  g_api = nullptr;
}

Ranks CurrentRanks() {
  Ranks r;
  if (g_api) {
    g_api->rank_size(&r.rank, &r.size);
    r.local_size = g_local_size;
  }
  return r;
}

int Ranks::default_threads() const {
  return std::max(1, HardwareThreads() / std::max(1, local_size));
}

void Ranks::barrier() const {
  if (size > 1 && g_api) g_api->barrier();
}

void Ranks::together(const std::function<void()>& f) const {
  std::exception_ptr error;
  try {
    f();
  } catch (...) {
    error = std::current_exception();
  }
  if (size == 1 || !g_api) {
    if (error) std::rethrow_exception(error);
    return;
  }
  // MINLOC over (rank if failed else size, status): the lowest failing rank
  // and, as its "location", that rank's status.
  int mine[2] = {error ? rank : size, error ? StatusOf(error) : 0}, lowest[2] = {0, 0};
  g_api->allreduce_minloc(mine, lowest);
  if (lowest[0] == size) return;
  if (lowest[0] == rank) std::rethrow_exception(error);
  throw PeerFailed(lowest[1]);
}

std::map<size_t, std::string> Ranks::gather(const std::map<size_t, std::string>& mine) const {
  if (size == 1 || !g_api) return mine;
  // Packed as "<index> <length>\n<text>" per entry.
  std::string packed;
  for (const auto& [index, text] : mine) packed += std::to_string(index) + " " + std::to_string(text.size()) + "\n" + text;
  const int length = static_cast<int>(packed.size());
  std::vector<int> lengths(rank == 0 ? size : 0), offsets(rank == 0 ? size : 0);
  g_api->gather_int(length, lengths.data());
  std::string all;
  if (rank == 0) {
    size_t total = 0;
    for (int k = 0; k < size; ++k) offsets[k] = static_cast<int>(total), total += lengths[k];
    all.resize(total);
  }
  g_api->gatherv_chars(packed.data(), length, rank == 0 ? all.data() : nullptr, lengths.data(), offsets.data());
  if (rank != 0) return mine;
  std::map<size_t, std::string> merged;
  for (size_t pos = 0; pos < all.size();) {
    const size_t eol = all.find('\n', pos);
    const std::string head = all.substr(pos, eol - pos);
    const size_t space = head.find(' ');
    const size_t index = std::stoull(head.substr(0, space)), n = std::stoull(head.substr(space + 1));
    merged[index] = all.substr(eol + 1, n);
    pos = eol + 1 + n;
  }
  return merged;
}

int Ranks::broadcast_status(int status) const {
  if (size > 1 && g_api) g_api->bcast_int(&status);
  return status;
}

std::string Ranks::broadcast(const std::string& text) const {
  if (size == 1 || !g_api) return text;
  int length = static_cast<int>(text.size());
  g_api->bcast_int(&length);
  std::string out = rank == 0 ? text : std::string(length, '\0');
  g_api->bcast_chars(out.data(), length);
  return out;
}

}  // namespace brvean
