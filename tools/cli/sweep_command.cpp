// brvean sweep: cartesian parameter studies in parallel threads (docs/impact_study.md),
// streamed and resumable: each run's configuration is built as the run
// starts, its row goes to a journal as it finishes (sweep_journal.h), and a
// stopped sweep started again runs only what is missing.
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "brvean/interrupt.h"
#include "brvean/thread_pool.h"
#include "cli/commands.h"
#include "cli/sweep_journal.h"
#include "config/config_loader.h"
#include "io/output_set.h"
#include "parallel/distributed.h"

namespace brvean {
namespace {

// The journal of rank k: sweep.partial.csv for the first, sweep.partial.<k>.csv the others.
std::string JournalName(int k) {
  return k == 0 ? "sweep.partial.csv" : "sweep.partial." + std::to_string(k) + ".csv";
}

// The ranks k >= size whose journals (JournalName) lie in `dir`.
std::vector<int> OrphanJournalRanks(const std::string& dir, int size) {
  std::vector<int> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const long k = NumberBetween(e.path().filename().string(), "sweep.partial.", ".csv", 6);
    if (k >= size) found.push_back(static_cast<int>(k));
  }
  std::sort(found.begin(), found.end());
  return found;
}

struct Axis {
  std::string path;
  std::vector<double> values;
};

Axis ParseVary(const std::string& spec) {
  const size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--vary '" + spec + "': expected PATH=LO:HI:N");
  Axis a;
  a.path = spec.substr(0, eq);
  const std::string range = spec.substr(eq + 1);
  double lo = 0, hi = 0;
  long n = 0;
  char tail = 0;
  if (std::sscanf(range.c_str(), "%lf:%lf:%ld%c", &lo, &hi, &n, &tail) != 3 || n < 1 ||
      !std::isfinite(lo) || !std::isfinite(hi))
    throw InputError("--vary " + a.path + ": expected LO:HI:N with N >= 1, got '" + range + "'");
  if (n > 100000) throw InputError("--vary " + a.path + ": N is too large");
  for (long k = 0; k < n; ++k) a.values.push_back(n == 1 ? lo : lo + (hi - lo) * k / (n - 1));
  return a;
}

std::string Number17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v.back();
}

// The runs of a sweep: the cartesian product of the axes, last axis fastest.
struct SweepPlan {
  std::vector<Axis> axes;
  size_t total = 1;
  std::vector<double> values(size_t r) const {
    std::vector<double> v(axes.size());
    for (size_t i = axes.size(); i-- > 0;) {
      v[i] = axes[i].values[r % axes[i].values.size()];
      r /= axes[i].values.size();
    }
    return v;
  }
  size_t index(const std::vector<size_t>& k) const {
    size_t r = 0;
    for (size_t i = 0; i < axes.size(); ++i) r = r * axes[i].values.size() + k[i];
    return r;
  }
  std::string describe(size_t r) const {
    const std::vector<double> v = values(r);
    std::string what;
    for (size_t a = 0; a < axes.size(); ++a)
      what += (a ? ", " : "") + axes[a].path + "=" + Number17(v[a]);
    return what;
  }
};

// Builds run r's config from the document (serialised: yaml-cpp nodes are
// not safe to read from two threads).
class RunConfigs {
 public:
  RunConfigs(const ConfigDocument& doc, const SweepPlan& plan) : doc_(doc), plan_(plan) {}
  Config build(size_t r) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::vector<double> v = plan_.values(r);
    ConfigDocument d = doc_;
    d.root.reset(YAML::Clone(doc_.root));  // reset: operator= would make doc_.root alias the clone
    for (size_t i = 0; i < plan_.axes.size(); ++i)
      ApplyOverride(&d, plan_.axes[i].path + "=" + Number17(v[i]), "--vary");
    return ParseConfig(d);
  }

 private:
  const ConfigDocument& doc_;
  const SweepPlan& plan_;
  std::mutex mutex_;
};

// Runs whose configs are checked before anything runs (bad input -> exit 2
// at once), besides run 0: every value of each axis (up to 256 spread over it, ends
// included) with the other axes at their first value, and the corners of the
// grid (all of them up to ten axes). The other configs are built as their
// runs start; one that is refused there stops the sweep with exit 2 naming
// its values, the finished runs kept in the journal.
std::vector<size_t> RunsCheckedFirst(const SweepPlan& plan) {
  std::set<size_t> runs;  // run 0 is built by the caller, before these
  const size_t n_axes = plan.axes.size();
  for (size_t a = 0; a < n_axes; ++a) {
    const size_t n = plan.axes[a].values.size(), samples = std::min<size_t>(n, 256);
    for (size_t s = 0; s < samples; ++s) {
      std::vector<size_t> k(n_axes, 0);
      k[a] = samples == 1 ? 0 : s * (n - 1) / (samples - 1);
      runs.insert(plan.index(k));
    }
  }
  const size_t corners = n_axes <= 10 ? size_t{1} << n_axes : 0;
  for (size_t c = 0; c < corners; ++c) {
    std::vector<size_t> k(n_axes);
    for (size_t a = 0; a < n_axes; ++a) k[a] = (c >> a & 1) ? plan.axes[a].values.size() - 1 : 0;
    runs.insert(plan.index(k));
  }
  runs.insert(plan.total - 1);
  return {runs.begin(), runs.end()};
}

// Progress on stderr: on a terminal one line redrawn (at most 5 times a
// second), elsewhere a line every 10 s or each 10% of the runs.
class SweepProgress {
 public:
  SweepProgress(size_t total, size_t already, bool quiet,
                std::function<void(size_t, size_t)> report)
      : total_(total),
        already_(already),
        done_(already),
        quiet_(quiet),
        tty_(isatty(fileno(stderr))),
        report_(std::move(report)) {}
  void finished_one() {
    const size_t d = ++done_;
    if (report_) report_(d, total_);
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const size_t tenth = std::max<size_t>(1, total_ / 10);
    const bool due = d == total_ || (tty_ ? since >= 0.2 : (since >= 10.0 || d % tenth == 0));
    if (quiet_ || !due) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = (d - already_) / std::max(elapsed, 1e-9);
    const int width = 30, filled = static_cast<int>(width * d / total_);
    std::fprintf(stderr, "%ssweep: [%s%s] %zu/%zu  %.2f runs/s  %.0f s left%s", tty_ ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), d,
                 total_, rate, rate > 0 ? (total_ - d) / rate : 0.0,
                 (tty_ && d != total_) ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  size_t total_, already_, done_;
  bool quiet_, tty_;
  std::function<void(size_t, size_t)> report_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

// What makes two sweeps the same sweep (the journal's fingerprint): the
// brvean version, the config after overrides, its directory, the axes.
uint64_t SweepFingerprint(const ConfigDocument& doc, const std::vector<std::string>& vary) {
  std::string text = std::string("brvean ") + BRVEAN_VERSION + "\n" + doc.directory + "\n" +
                     YAML::Dump(doc.root) + "\n";
  for (const auto& v : vary) text += "--vary " + v + "\n";
  return Fingerprint(text);
}

// A journal row as text (%.17g: the doubles round-trip) and back.
std::string RowText(const std::vector<double>& row) {
  std::string t;
  for (double v : row) t += Number17(v) + " ";
  return t;
}
std::vector<double> RowValues(const std::string& text) {
  std::vector<double> row;
  const char* p = text.c_str();
  for (char* end; *p; p = end) {
    const double v = std::strtod(p, &end);
    if (end == p) break;
    row.push_back(v);
  }
  return row;
}

// The runs no journal holds, in order (the same list on every rank), after
// the first rank has merged what every rank's journal and the orphans hold
// into `results`.
std::vector<size_t> AllPending(const Ranks& ranks, const SweepJournal& journal,
                               const std::vector<std::unique_ptr<SweepJournal>>& orphans,
                               std::vector<std::vector<double>>* results) {
  const size_t total = results->size();
  std::map<size_t, std::string> held;
  for (const auto& [r, row] : journal.done()) held[r] = RowText(row);
  for (const auto& o : orphans)
    for (const auto& [r, row] : o->done()) held.emplace(r, RowText(row));
  std::string pending_text;
  const std::map<size_t, std::string> merged = ranks.gather(held);
  if (ranks.rank == 0) {
    for (const auto& [r, text] : merged) (*results)[r] = RowValues(text);
    for (size_t r = 0; r < total; ++r)
      if ((*results)[r].empty()) pending_text += std::to_string(r) + " ";
  }
  pending_text = ranks.broadcast(pending_text);
  std::vector<size_t> all_pending;
  for (const char* p = pending_text.c_str(); *p;) {
    char* end;
    const unsigned long long r = std::strtoull(p, &end, 10);
    if (end == p) break;
    all_pending.push_back(r);
    p = end;
  }
  return all_pending;
}

// sweep.csv: one row a run, cartesian order. Returns each run's dynamic
// amplification per output.
std::vector<std::vector<double>> WriteSweepTable(const SweepPlan& plan,
                                                 const std::vector<std::string>& cols,
                                                 const std::vector<std::vector<double>>& results,
                                                 OutputSet* files) {
  const size_t total = results.size();
  std::vector<std::string> header;
  for (const auto& a : plan.axes) header.push_back(a.path);
  for (const auto& c : cols) {
    header.push_back("peak:" + c);
    header.push_back("static_peak:" + c);
    header.push_back("dynamic_amplification:" + c);
  }
  Matrix table(static_cast<int>(total), static_cast<int>(header.size()));
  std::vector<std::vector<double>> daf(total, std::vector<double>(cols.size()));
  for (size_t r = 0; r < total; ++r) {
    int k = 0;
    for (double v : plan.values(r)) table(r, k++) = v;
    for (size_t o = 0; o < cols.size(); ++o) {
      const OutputPeaks p{results[r][2 * o], results[r][2 * o + 1]};
      table(r, k++) = p.peak;
      table(r, k++) = p.static_peak;
      table(r, k++) = daf[r][o] = p.amplification();
    }
  }
  files->write_csv("sweep.csv", header, table);
  return daf;
}

struct SweepRunFacts {
  std::string config;
  int threads = 1, processes = 1;
  size_t resumed = 0;
  double wall = 0;
};

// sweep.yaml: statistics of the dynamic amplification across the seed axis
// (a varied path ending in "seed"), per combination of the other axes.
std::string SweepYaml(const SweepPlan& plan, const std::vector<std::string>& cols,
                      const std::vector<std::vector<double>>& daf, const SweepRunFacts& facts) {
  const std::vector<Axis>& axes = plan.axes;
  const size_t total = daf.size();
  int seed_axis = -1;
  for (size_t a = 0; a < axes.size(); ++a)
    if (axes[a].path.size() >= 4 && axes[a].path.compare(axes[a].path.size() - 4, 4, "seed") == 0)
      seed_axis = static_cast<int>(a);
  std::map<std::vector<double>, std::vector<size_t>> groups;
  for (size_t r = 0; r < total; ++r) {
    const std::vector<double> v = plan.values(r);
    std::vector<double> key;
    for (size_t a = 0; a < axes.size(); ++a)
      if (static_cast<int>(a) != seed_axis) key.push_back(v[a]);
    groups[key].push_back(r);
  }
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::BeginMap;
  y << YAML::Key << "config" << YAML::Value << facts.config;
  y << YAML::Key << "runs" << YAML::Value << static_cast<long long>(total);
  y << YAML::Key << "threads" << YAML::Value << facts.threads;
  if (facts.processes > 1) y << YAML::Key << "processes" << YAML::Value << facts.processes;
  y << YAML::Key << "runs_resumed" << YAML::Value << static_cast<long long>(facts.resumed);
  y << YAML::Key << "varied" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : axes)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "path" << YAML::Value << a.path << YAML::Key
      << "values" << YAML::Value << YAML::Flow << a.values << YAML::EndMap;
  y << YAML::EndSeq;
  y << YAML::Key << "statistics_over" << YAML::Value
    << (seed_axis >= 0 ? axes[seed_axis].path : std::string("(no seed axis: one run per group)"));
  y << YAML::Key << "dynamic_amplification" << YAML::Value << YAML::BeginSeq;
  for (const auto& [key, members] : groups) {
    y << YAML::BeginMap;
    size_t ki = 0;
    for (size_t a = 0; a < axes.size(); ++a)
      if (static_cast<int>(a) != seed_axis)
        y << YAML::Key << axes[a].path << YAML::Value << key[ki++];
    for (size_t o = 0; o < cols.size(); ++o) {
      std::vector<double> v;
      for (size_t r : members) v.push_back(daf[r][o]);
      double mean = 0, var = 0;
      for (double x : v) mean += x / v.size();
      for (double x : v) var += (x - mean) * (x - mean) / std::max<size_t>(1, v.size() - 1);
      y << YAML::Key << cols[o] << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "mean" << YAML::Value << mean << YAML::Key << "std" << YAML::Value << std::sqrt(var)
        << YAML::Key << "p95" << YAML::Value << Percentile(v, 0.95) << YAML::Key << "max"
        << YAML::Value << *std::max_element(v.begin(), v.end()) << YAML::EndMap;
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "wall_time_s" << YAML::Value << facts.wall;
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

// Run i's row: peak and static peak per output. Errors name the run.
std::vector<double> SweepRow(RunConfigs& configs, const SweepPlan& plan, size_t i, const PreparedBridge& prepared,
                             const std::vector<std::string>& cols) {
  std::vector<double> row;
  try {
    const Config config = configs.build(i);
    const bool shared = PreparationKey(config) == prepared.key;
    const SimulationResult run = Simulate(config, shared ? &prepared : nullptr);
    if (run.output_columns != cols) throw RunError("its outputs differ from the first run's");
    for (Eigen::Index o = 0; o < run.outputs.cols(); ++o) {
      const OutputPeaks peaks = PeaksOf(run, static_cast<int>(o));
      row.push_back(peaks.peak);
      row.push_back(peaks.static_peak);
    }
  } catch (const InputError& e) {
    throw InputError("sweep run " + std::to_string(i) + " (" + plan.describe(i) + "): " + e.what());
  } catch (const Interrupted&) {
    throw;  // a stop (Python's Ctrl-C, a progress callback's exception), not a failed run
  } catch (const std::exception& e) {
    throw RunError("sweep run " + std::to_string(i) + " (" + plan.describe(i) + ") failed: " + e.what());
  }
  return row;
}

}  // namespace

int RunSweep(const CommonOptions& common, const std::vector<std::string>& vary, int jobs) {
  const auto start = std::chrono::steady_clock::now();
  const Ranks ranks = CurrentRanks();
  if (vary.empty()) throw InputError("sweep: give at least one --vary PATH=LO:HI:N");
  ConfigDocument doc;
  SweepPlan plan;
  std::unique_ptr<RunConfigs> made_configs;
  Config first;
  std::unique_ptr<OutputSet> made_files;
  ranks.together([&] {  // every rank checks; only the first holds the output set
    doc = LoadConfigDocument(common.config);
    for (const auto& o : common.overrides) ApplyOverride(&doc, o);
    for (const auto& v : vary) plan.axes.push_back(ParseVary(v));
    for (const auto& a : plan.axes) {
      if (plan.total > 1000000 / a.values.size())
        throw InputError("sweep: more than a million runs");
      plan.total *= a.values.size();
    }
    made_configs = std::make_unique<RunConfigs>(doc, plan);
    first = made_configs->build(0);
    for (size_t r : RunsCheckedFirst(plan)) made_configs->build(r);
    // The output directory is proven writable before any preparation or run.
    if (ranks.rank == 0) made_files = std::make_unique<OutputSet>(common.output_dir);
  });
  RunConfigs& configs = *made_configs;
  const size_t total = plan.total;
  // Runs with run 0's bridge preparation (PreparationKey: nothing varied of
  // the bridge, its outputs or the modes) share it; the others prepare their own.
  const std::shared_ptr<const PreparedBridge> prepared = PrepareBridge(first);
  std::vector<std::string> cols;
  for (const auto& c : prepared->outputs) cols.push_back(c.column);

  // Per run only what the tables need (peak and static peak per output), so
  // that memory stays flat however many runs there are; each row goes to the
  // journal as its run finishes. Under MPI each rank keeps its own journal;
  // the first rank merges what they hold and deals the missing runs out
  // (run pending[p] on rank p mod N).
  std::unique_ptr<SweepJournal> made_journal;
  ranks.together([&] {
    made_journal = std::make_unique<SweepJournal>(common.output_dir, SweepFingerprint(doc, vary),
                                                  total, 2 * cols.size(), JournalName(ranks.rank));
  });
  SweepJournal& journal = *made_journal;
  if (!journal.discarded().empty() && !common.quiet)
    std::fprintf(stderr, "sweep: %s: replaced a journal %s\n", journal.path().c_str(),
                 journal.discarded().c_str());
  // Journals of ranks this run does not have (a sweep stopped with more
  // ranks than it resumes with): the first rank takes their rows and removes
  // them with its own once the set is committed.
  std::vector<std::unique_ptr<SweepJournal>> orphans;
  ranks.together([&] {
    if (ranks.rank != 0) return;
    for (int k : OrphanJournalRanks(common.output_dir, ranks.size))
      orphans.push_back(std::make_unique<SweepJournal>(
          common.output_dir, SweepFingerprint(doc, vary), total, 2 * cols.size(), JournalName(k)));
  });
  std::vector<std::vector<double>> results(total);
  const std::vector<size_t> all_pending = AllPending(ranks, journal, orphans, &results);
  std::vector<size_t> pending;
  for (size_t p = 0; p < all_pending.size(); ++p)
    if (p % ranks.size == static_cast<size_t>(ranks.rank)) pending.push_back(all_pending[p]);
  if (all_pending.size() < total && !common.quiet && ranks.rank == 0)
    std::fprintf(stderr, "sweep: resuming: %zu of %zu runs done (%s)\n", total - all_pending.size(),
                 total, journal.path().c_str());
  if (ranks.size > static_cast<int>(all_pending.size()) && !common.quiet && ranks.rank == 0)
    std::fprintf(stderr,
                 "brvean: warning: %d processes for %zu runs: %zu of them have nothing to do\n",
                 ranks.size, all_pending.size(), ranks.size - all_pending.size());
  const int threads = PoolThreads(pending.size(), jobs > 0 ? jobs : ranks.default_threads());
  SweepProgress progress(pending.size() + (total - all_pending.size()), total - all_pending.size(),
                         common.quiet || ranks.rank != 0, common.progress);
  std::mutex mutex;
  ranks.together([&] {  // a failed run stops every rank (after its current runs), the journals kept
    ParallelFor(pending.size(), threads, [&](size_t p) {
      const size_t i = pending[p];
      std::vector<double> row = SweepRow(configs, plan, i, *prepared, cols);
      std::lock_guard<std::mutex> lock(mutex);
      journal.append(i, row);
      results[i] = std::move(row);
      progress.finished_one();
    });
  });
  std::map<size_t, std::string> ran;
  for (size_t i : pending) ran[i] = RowText(results[i]);
  const std::map<size_t, std::string> gathered = ranks.gather(ran);
  if (ranks.rank != 0) {
    ranks.barrier();  // the first rank has committed the set: the journals go
    journal.remove();
    return ranks.broadcast_status(0);
  }
  for (const auto& [i, text] : gathered) results[i] = RowValues(text);
  OutputSet& files = *made_files;

  const std::vector<std::vector<double>> daf = WriteSweepTable(plan, cols, results, &files);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  files.write_text("sweep.yaml", SweepYaml(plan, cols, daf,
                                           {common.config, threads, ranks.size,
                                            total - all_pending.size(), wall}));
  files.commit();
  journal.remove();  // the set is in place: nothing left to resume
  for (const auto& o : orphans) o->remove();
  ranks.barrier();
  if (!common.quiet)
    std::printf(
        "sweep: %zu runs on %d process(es) x %d threads in %.2f s -> %s/sweep.csv, sweep.yaml\n",
        total, ranks.size, threads, wall, common.output_dir.c_str());
  return ranks.broadcast_status(0);
}

}  // namespace brvean
