// brvean batch MANIFEST.csv CONFIG: identify (or calibrate) every record of
// a manifest (docs/user_guide.md), one folder per row, resumable, and a
// batch.csv summary in manifest order.
//
//  - Everything is checked before anything runs: the manifest (batch_manifest.h)
//    and every row's config with its record read and checked, so bad input is
//    exit 2 with one line and nothing written.
//  - Rows run in parallel threads (-j, default all cores) and, under mpirun,
//    over the ranks (row i on rank i mod N; distributed.h); each row's files
//    are committed into DIR/<id>/ as one set (OutputSet) with batch_row.yaml,
//    the row's summary and fingerprint.
//  - A rerun skips the rows whose folder holds a batch_row.yaml with the same
//    fingerprint (brvean's version, the command, the config after --set, the
//    row's manifest cells): a stopped batch resumes where it was.
//  - The output directory is claimed for the batch's life by `.brvean-batch`
//    (flock: a second batch into it is refused, exit 2) holding the
//    fingerprint of the whole batch (the rows' fingerprints and ids): a
//    different batch into a directory that holds another's results first
//    removes them (batch.csv, batch.yaml and every row folder with a
//    batch_row.yaml not of this batch), with a message, so the directory
//    never holds one batch's summary beside another's rows. Temporaries of
//    killed runs in the row folders are removed (OutputSet's rule).
//  - A row that fails (no convergence, a fit that cannot be made) is a row
//    with status `failed` and its message; the others go on; the exit status
//    is then 1. Calibrations that do not converge keep their files (status
//    `not_converged`), as `brvean calibrate` does.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "cli/batch_manifest.h"
#include "brvean/calibration.h"
#include "brvean/errors.h"
#include "brvean/interrupt.h"
#include "brvean/thread_pool.h"
#include "cli/command_files.h"
#include "cli/commands.h"
#include "config/config_loader.h"
#include "parallel/distributed.h"
#include "io/output_set.h"
#include "cli/sweep_journal.h"

namespace brvean {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One row of batch.csv beyond id and record.
struct RowSummary {
  std::string status = "failed";  // ok | not_converged | failed
  std::string message;
  double speed = kNaN;
  std::vector<double> values;  // identify: axle weights; calibrate: estimates then std devs
  double gross = kNaN, cost = kNaN, fit_rms = kNaN, fit_percent = kNaN;
  int iterations = 0;
};

std::string Serialise(const RowSummary& s, uint64_t fingerprint) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  char fp[24];
  std::snprintf(fp, sizeof fp, "%016llx", static_cast<unsigned long long>(fingerprint));
  y << YAML::BeginMap << YAML::Key << "fingerprint" << YAML::Value << fp << YAML::Key << "status" << YAML::Value
    << s.status << YAML::Key << "message" << YAML::Value << s.message << YAML::Key << "speed" << YAML::Value
    << s.speed << YAML::Key << "values" << YAML::Value << YAML::Flow << s.values << YAML::Key << "gross"
    << YAML::Value << s.gross << YAML::Key << "cost" << YAML::Value << s.cost << YAML::Key << "fit_rms"
    << YAML::Value << s.fit_rms << YAML::Key << "fit_percent" << YAML::Value << s.fit_percent << YAML::Key
    << "iterations" << YAML::Value << s.iterations << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

// The summary in `text` if it is a complete row of this batch.
bool Deserialise(const std::string& text, uint64_t fingerprint, RowSummary* s) {
  try {
    const YAML::Node n = YAML::Load(text);
    char fp[24];
    std::snprintf(fp, sizeof fp, "%016llx", static_cast<unsigned long long>(fingerprint));
    if (!n.IsMap() || n["fingerprint"].as<std::string>() != fp) return false;
    s->status = n["status"].as<std::string>();
    s->message = n["message"].as<std::string>();
    s->speed = n["speed"].as<double>();
    s->values = n["values"].as<std::vector<double>>();
    s->gross = n["gross"].as<double>();
    s->cost = n["cost"].as<double>();
    s->fit_rms = n["fit_rms"].as<double>();
    s->fit_percent = n["fit_percent"].as<double>();
    s->iterations = n["iterations"].as<int>();
    return s->status == "ok" || s->status == "not_converged";
  } catch (const YAML::Exception&) {
    return false;
  }
}

// RMS of measured - simulated over every sample and channel (SI), and that
// as a percentage of the measured RMS.
void FitRms(const Matrix& measured, const Matrix& simulated, RowSummary* s) {
  const double n = static_cast<double>(measured.size());
  const double r2 = (measured - simulated).squaredNorm(), m2 = measured.squaredNorm();
  s->fit_rms = n > 0 ? std::sqrt(r2 / n) : kNaN;
  s->fit_percent = m2 > 0 ? 100.0 * std::sqrt(r2 / m2) : kNaN;
}

class Batch {
 public:
  Batch(const CommonOptions& common, const BatchOptions& options)
      : common_(common), options_(options), manifest_(ReadManifest(options.manifest)) {
    if (options.command != "identify" && options.command != "calibrate")
      throw InputError("batch: --command: identify or calibrate, not '" + options.command + "'");
    section_ = options.command == "identify" ? "identification" : "calibration";
    doc_ = LoadConfigDocument(common.config);
    for (const auto& o : common.overrides) ApplyOverride(&doc_, o);
    if (!doc_.root[section_] || !doc_.root[section_].IsMap() || !doc_.root[section_]["measured"])
      throw InputError(common.config + ": batch --command " + options.command + " needs the '" + section_ +
                       "' section with 'measured' (its channels and units apply to every record)");
    base_text_ = std::string("brvean ") + BRVEAN_VERSION + "\n" + options.command + "\n" + YAML::Dump(doc_.root);
  }

  // Every row's config and record, read and checked (InputError names the
  // row). First every row's config without its section (the values the
  // cells set: a bad speed in the last of 1e5 rows is found in seconds),
  // then each row's section with its record read.
  void check_all() {
    for (size_t r = 0; r < manifest_.rows.size(); ++r) {
      if (manifest_.rows[r].overrides.empty()) continue;  // the base config, checked with row 0 below
      try {
        ParseConfig(row_document(r));
      } catch (const InputError& e) {
        throw InputError(manifest_.where(manifest_.rows[r]) + " (" + manifest_.rows[r].id + "): " + e.what());
      }
    }
    for (size_t r = 0; r < manifest_.rows.size(); ++r) {
      const ConfigDocument d = row_document(r);
      try {
        if (options_.command == "identify") LoadIdentification(d);
        else LoadCalibration(d);
      } catch (const InputError& e) {
        throw InputError(manifest_.where(manifest_.rows[r]) + " (" + manifest_.rows[r].id + "): " + e.what());
      }
      if (options_.command == "calibrate" && r == 0) {
        for (const auto& p : LoadCalibration(d).spec.parameters) parameters_.push_back(p.path);
      }
    }
  }

  uint64_t fingerprint(size_t r) const {
    std::string text = base_text_;
    for (const auto& [path, value] : manifest_.rows[r].overrides) text += path + "=" + value + "\n";
    return Fingerprint(text + "record=" + manifest_.rows[r].record + "\n");
  }

  std::string folder(size_t r) const { return (std::filesystem::path(common_.output_dir) / manifest_.rows[r].id).string(); }

  // The row's summary from its folder, if complete and of this batch.
  bool done(size_t r, RowSummary* s) const {
    std::FILE* f = std::fopen((folder(r) + "/batch_row.yaml").c_str(), "rb");
    if (!f) return false;
    std::string text;
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
    return Deserialise(text, fingerprint(r), s);
  }

  RowSummary run(size_t r) {
    RowSummary s;
    const ManifestRow& row = manifest_.rows[r];
    try {
      const ConfigDocument d = row_document(r);
      OutputSet files(folder(r));
      if (options_.command == "identify") identify(d, &files, &s);
      else calibrate(d, &files, &s);
      files.write_text("batch_row.yaml", Serialise(s, fingerprint(r)));
      files.commit();
    } catch (const Interrupted&) {
      throw;  // a stop (Python's Ctrl-C) ends the batch, not this row
    } catch (const std::exception& e) {
      s = RowSummary();
      s.message = e.what();
    }
    if (!common_.quiet) {
      std::lock_guard<std::mutex> lock(print_mutex_);
      std::fprintf(stderr, "batch: %s (%s): %s%s%s\n", row.id.c_str(), row.record.c_str(), s.status.c_str(),
                   s.message.empty() ? "" : ": ", s.message.c_str());
    }
    return s;
  }

  std::string table(const std::vector<RowSummary>& rows) const {
    const bool identify = options_.command == "identify";
    size_t width = identify ? 0 : 2 * parameters_.size();
    for (const auto& s : rows) width = std::max(width, s.values.size());
    std::string out = "id,record,status";
    if (identify) {
      out += ",speed,axles";
      for (size_t a = 0; a < width; ++a) out += ",axle_weight_" + std::to_string(a + 1);
      out += ",gross_weight";
    } else {
      for (const auto& p : parameters_) out += "," + Quoted(p);
      for (const auto& p : parameters_) out += "," + Quoted("std_dev:" + p);
      out += ",cost_final,iterations";
    }
    out += ",fit_rms,fit_rms_percent,message\n";
    for (size_t r = 0; r < rows.size(); ++r) {
      const RowSummary& s = rows[r];
      out += Quoted(manifest_.rows[r].id) + "," + Quoted(manifest_.rows[r].record) + "," + s.status;
      const bool has = s.status != "failed";
      if (identify) {
        out += "," + Number(s.speed) + "," + (has ? std::to_string(s.values.size()) : "");
      }
      for (size_t a = 0; a < width; ++a) out += "," + (a < s.values.size() ? Number(s.values[a]) : "");
      out += "," + Number(identify ? s.gross : s.cost);
      if (!identify) out += "," + (has ? std::to_string(s.iterations) : "");
      out += "," + Number(s.fit_rms) + "," + Number(s.fit_percent) + "," + Quoted(OneLine(s.message)) + "\n";
    }
    return out;
  }

  const Manifest& manifest() const { return manifest_; }

  // The whole batch's fingerprint: every row's, with its id.
  uint64_t batch_fingerprint() const {
    std::string text;
    for (size_t r = 0; r < manifest_.rows.size(); ++r)
      text += manifest_.rows[r].id + " " + std::to_string(fingerprint(r)) + "\n";
    return Fingerprint(text);
  }

  // Whether `folder` of the output directory is a row folder (it holds a
  // batch_row.yaml) that is not of this batch: no row of that id, or
  // another fingerprint.
  bool foreign_row(const std::filesystem::path& folder) const {
    if (!std::filesystem::exists(folder / "batch_row.yaml")) return false;
    const auto it = row_of_id_.find(folder.filename().string());
    if (it == row_of_id_.end()) return true;
    RowSummary s;
    std::FILE* f = std::fopen((folder / "batch_row.yaml").c_str(), "rb");
    if (!f) return true;
    std::string text;
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
    return !Deserialise(text, fingerprint(it->second), &s);
  }

  void index_ids() {
    for (size_t r = 0; r < manifest_.rows.size(); ++r) row_of_id_[manifest_.rows[r].id] = r;
  }

 private:
  static std::string Number(double v) { return std::isnan(v) ? "" : FormatDouble(v); }
  static std::string Quoted(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }

  // The config of row r: the record and the row's cells as overrides
  // (serialised: yaml-cpp nodes are not safe to read from two threads).
  ConfigDocument row_document(size_t r) {
    std::lock_guard<std::mutex> lock(doc_mutex_);
    const ManifestRow& row = manifest_.rows[r];
    ConfigDocument d = doc_;
    d.root.reset(YAML::Clone(doc_.root));
    const std::string where = manifest_.where(row);
    d.root[section_]["measured"]["file"] = std::filesystem::absolute(row.record_path).string();
    for (const auto& [path, value] : row.overrides) ApplyOverride(&d, path + "=" + value, where);
    return d;
  }

  void identify(const ConfigDocument& d, OutputSet* files, RowSummary* s) {
    IdentificationSetup setup = LoadIdentification(d);
    const IdentifyRun run = RunIdentification(&setup);
    WriteIdentifyFiles(setup, run, files);
    const IdentificationResult& r = run.result;
    s->status = "ok";
    s->speed = setup.config.vehicles.empty() ? kNaN : setup.config.vehicles[0].speed;
    s->values = r.static_weights;
    s->gross = r.gross_weight;
    s->message = r.warning;
    FitRms(r.measured, r.fit, s);
  }

  void calibrate(const ConfigDocument& d, OutputSet* files, RowSummary* s) {
    CalibrationSetup setup = LoadCalibrationForRun(d);
    const CalibrationResult r = Calibrate(setup.factory, setup.record, setup.spec);
    WriteCalibrateFiles(setup, r, files->directory(), files);
    s->status = r.converged ? "ok" : "not_converged";
    if (!r.converged) s->message = "did not converge (" + r.termination + ")";
    s->values = r.estimate;
    s->values.insert(s->values.end(), r.std_dev.begin(), r.std_dev.end());
    s->cost = r.cost_final;
    s->iterations = r.iterations;
    FitRms(setup.record.values, r.fit_simulated, s);
  }

  const CommonOptions& common_;
  const BatchOptions& options_;
  Manifest manifest_;
  std::string section_, base_text_;
  ConfigDocument doc_;
  std::vector<std::string> parameters_;
  std::map<std::string, size_t> row_of_id_;
  std::mutex doc_mutex_, print_mutex_;
};

// The claim on the output directory (see the top of this file): an flock'ed
// `.brvean-batch` holding the batch's fingerprint for as long as it runs.
class BatchClaim {
 public:
  BatchClaim(const std::string& dir, const Batch& batch, bool quiet) {
    namespace fs = std::filesystem;
    const fs::path path = fs::path(dir) / ".brvean-batch";
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(path.string() + ": cannot open the batch's claim: " + std::strerror(errno));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw InputError(dir + ": another batch is running into this directory (" + path.string() +
                       " is locked); wait for it or give another -o");
    }
    char buf[64] = {0};
    const ssize_t got = pread(fd_, buf, sizeof buf - 1, 0);
    const std::string held = got > 0 ? std::string(buf, static_cast<size_t>(got)) : "";
    char mine[32];
    std::snprintf(mine, sizeof mine, "%016llx\n", static_cast<unsigned long long>(batch.batch_fingerprint()));
    std::error_code ec;
    const bool had_results = fs::exists(fs::path(dir) / "batch.csv", ec) || !held.empty();
    if (held != mine && had_results) {
      // Another batch's results (or a stopped one's rows): removed first.
      size_t removed = 0;
      for (const char* name : {"batch.csv", "batch.yaml"}) fs::remove(fs::path(dir) / name, ec);
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_directory(ec) && batch.foreign_row(e.path())) {
          fs::remove_all(e.path(), ec);
          ++removed;
        }
      if (!quiet)
        std::fprintf(stderr, "batch: %s held another batch's results: removed them (batch.csv, %zu row folders)\n",
                     dir.c_str(), removed);
    }
    if (held != mine && (ftruncate(fd_, 0) != 0 || pwrite(fd_, mine, std::strlen(mine), 0) < 0 || fsync(fd_) != 0))
      throw RunError(path.string() + ": cannot write the batch's claim: " + std::strerror(errno));
    // Temporaries that killed runs left in this batch's row folders.
    for (const auto& row : batch.manifest().rows)
      if (fs::is_directory(fs::path(dir) / row.id, ec)) RemoveStaleTemporaries((fs::path(dir) / row.id).string());
  }
  ~BatchClaim() { close(fd_); }
  BatchClaim(const BatchClaim&) = delete;
  BatchClaim& operator=(const BatchClaim&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

int RunBatch(const CommonOptions& common, const BatchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<Batch> made;
  const Ranks ranks = CurrentRanks();
  ranks.together([&] {  // every rank checks; one that fails stops them all
    made = std::make_unique<Batch>(common, options);
    made->check_all();
  });
  Batch& batch = *made;
  const size_t n = batch.manifest().rows.size();
  // Only the first rank holds the output directory's set (batch.csv,
  // batch.yaml); every rank writes the folders of its rows.
  std::unique_ptr<OutputSet> files;
  std::unique_ptr<BatchClaim> claim;
  batch.index_ids();
  ranks.together([&] {
    if (ranks.rank == 0) {
      files = std::make_unique<OutputSet>(common.output_dir);
      claim = std::make_unique<BatchClaim>(common.output_dir, batch, common.quiet);
    }
  });  // the directory exists before any rank writes a folder into it

  std::vector<RowSummary> rows(n);
  std::vector<size_t> mine;
  size_t resumed = 0;
  for (size_t r = 0; r < n; ++r) {
    if (batch.done(r, &rows[r])) ++resumed;
    else if (r % ranks.size == static_cast<size_t>(ranks.rank)) mine.push_back(r);
  }
  ranks.barrier();  // every rank has seen the folders as they were before any is written
  const int threads = PoolThreads(mine.size(), options.jobs > 0 ? options.jobs : ranks.default_threads());
  std::mutex progress_mutex;
  size_t finished = resumed;
  ParallelFor(mine.size(), threads, [&](size_t k) {
    rows[mine[k]] = batch.run(mine[k]);
    if (!common.progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    common.progress(++finished, resumed + mine.size());
  });

  // The first rank gathers the rows the others ran.
  std::map<size_t, std::string> ran;
  for (size_t r : mine) ran[r] = Serialise(rows[r], 0);
  const std::map<size_t, std::string> all = ranks.gather(ran);
  int status = 0;
  if (ranks.rank == 0) {
    size_t failed = 0;
    for (const auto& [r, text] : all) {
      RowSummary s;
      Deserialise(text, 0, &s);  // false for a failed row, whose status and message are read all the same
      rows[r] = s;
    }
    for (const auto& s : rows) failed += s.status != "ok";
    files->write_text("batch.csv", batch.table(rows));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    YAML::Emitter y;
    y.SetDoublePrecision(10);
    y << YAML::BeginMap << YAML::Key << "manifest" << YAML::Value << options.manifest << YAML::Key << "config"
      << YAML::Value << common.config << YAML::Key << "command" << YAML::Value << options.command << YAML::Key
      << "rows" << YAML::Value << n << YAML::Key << "ok" << YAML::Value << n - failed << YAML::Key
      << "not_ok" << YAML::Value << failed << YAML::Key << "resumed" << YAML::Value << resumed << YAML::Key
      << "processes" << YAML::Value << ranks.size << YAML::Key << "wall_time_s" << YAML::Value << wall
      << YAML::EndMap;
    files->write_text("batch.yaml", std::string(y.c_str()) + "\n");
    files->commit();
    if (!common.quiet)
      std::printf("batch: %zu rows (%zu resumed), %zu ok, %zu not ok, %d process(es) x %d threads, %.2f s -> %s/batch.csv\n",
                  n, resumed, n - failed, failed, ranks.size, threads, wall, common.output_dir.c_str());
    status = failed ? 1 : 0;
  }
  return ranks.broadcast_status(status);
}

}  // namespace brvean
