// brvean wim CONFIG: weigh-in-motion on a continuous record (docs/wim.md,
// "Additions"). The record is streamed (never more than a block
// and its margins in memory), vehicles.csv written as the vehicles are
// found (into the output set's staging directory, committed at the end), a
// gap in the record ends one stream and starts the next; with a reference
// list, accuracy.yaml (COST 323).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <thread>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include "brvean/errors.h"
#include "brvean/wim.h"
#include "cli/commands.h"
#include "config/wim_config.h"
#include "config/yaml_reader.h"
#include "io/csv_table.h"
#include "parallel/distributed.h"
#include "io/output_set.h"

namespace brvean {
namespace {

// vehicles.csv: spacing_1..12, axle_weight_1..13 (kWimMaxAxles), the class
// and the quality flag (empty: a valid weighing). A vehicle with more axles
// is flagged, its first 13 written.
constexpr int kMaxAxles = kWimMaxAxles;

std::string VehicleHeader() {
  std::string h = "time,speed,axles";
  for (int k = 1; k < kMaxAxles; ++k) h += ",spacing_" + std::to_string(k);
  for (int k = 1; k <= kMaxAxles; ++k) h += ",axle_weight_" + std::to_string(k);
  return h + ",gross_weight,presence,fit_rms_percent,direction,class,flag\n";
}

// A CSV field: quoted when it holds a comma or a quote (RFC 4180).
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string VehicleRow(const WimVehicle& v, const WimSettings& settings) {
  std::string r;
  AppendDouble(&r, v.time);
  r += ",";
  AppendDouble(&r, v.speed);
  r += "," + std::to_string(v.weights.size());
  for (int k = 0; k < kMaxAxles - 1; ++k) {
    r += ",";
    if (k < static_cast<int>(v.spacing.size())) AppendDouble(&r, v.spacing[k]);
  }
  for (int k = 0; k < kMaxAxles; ++k) {
    r += ",";
    if (k < static_cast<int>(v.weights.size())) AppendDouble(&r, v.weights[k]);
  }
  r += ",";
  AppendDouble(&r, v.gross);
  r += "," + std::to_string(v.presence) + ",";
  AppendDouble(&r, v.fit_rms_percent);
  return r + "," + std::to_string(v.direction) + "," + WimVehicleClass(v) + "," +
         CsvField(WimQualityFlag(v, settings)) + "\n";
}

// The record, line by line: the header's time and channel columns, each
// row's numbers checked; rows handed out in chunks.
class RecordReader {
 public:
  // `file` "-": standard input. `follow`: at the end of the file wait for
  // more (a record still being written), polling, until nothing came for
  // `idle` s (0: until stopped); a line without its end yet is kept until
  // the rest arrives.
  RecordReader(const std::string& file, const std::vector<std::string>& channels, double factor, bool follow = false,
               double idle = 0.0)
      : file_(file == "-" ? "standard input" : file), factor_(factor), follow_(follow && file != "-"), idle_(idle) {
    if (file == "-") {
      in_ = &std::cin;
    } else {
      own_.open(file, std::ios::binary | std::ios::ate);
      if (own_) {
        size_ = static_cast<size_t>(std::max<std::streamoff>(0, own_.tellg()));
        own_.seekg(0);
      }
      in_ = &own_;
    }
    if (!*in_) throw InputError(file_ + ": cannot be read");
    lines_in_ = std::make_unique<LineReader>(*in_, file_);
    if (file == "-") lines_in_->set_byte_wise();
    std::string header;
    if (!next_line(&header)) throw InputError(file_ + ": empty (expected a header with time and the channels)");
    const std::vector<std::string> cells = SplitCsvLine(header, where());
    width_ = cells.size();
    auto find = [&](const std::string& name) {
      for (size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == name || (cells[k].find(':') != std::string::npos && cells[k].substr(cells[k].find(':') + 1) == name))
          return static_cast<int>(k);
      throw InputError(where() + ": no column '" + Excerpt(name) + "' (the header has " + std::to_string(cells.size()) + ")");
    };
    time_col_ = find("time");
    for (const auto& c : channels) cols_.push_back(find(c));
  }
  // The record's size in bytes, and how far it has been read (to within the
  // reader's block): 0, 0 for standard input or a record that still grows.
  size_t bytes() const { return in_ == &own_ && !follow_ ? size_ : 0; }
  size_t bytes_read() {
    if (bytes() == 0) return 0;
    const std::streamoff at = own_.tellg();
    return at < 0 ? size_ : std::min(size_, static_cast<size_t>(at));
  }
  // Up to `max_rows` rows into t, y; false at the end of the file.
  bool read(size_t max_rows, std::vector<double>* t, Matrix* y) {
    t->clear();
    std::vector<double> values;
    std::string line;
    std::vector<double> row(width_);
    while (t->size() < max_rows && next_line(&line, !t->empty())) {
      if (line.empty()) continue;
      if (line.find('"') != std::string::npos) {
        quoted_row(line, &row);  // RFC 4180 quoting: the general splitter
      } else {
        size_t k = 0;
        const char* p = line.data();
        const char* end = line.data() + line.size();
        bool extra = false;
        for (;;) {
          if (k == width_) {
            extra = true;
            break;
          }
          const char* comma = static_cast<const char*>(std::memchr(p, ',', end - p));
          const char* stop = comma ? comma : end;
          double v = 0;
          if (!ParseFiniteNumber(p, stop, &v))
            throw InputError(where() + ": column " + std::to_string(k + 1) + ": " + NumberProblem(std::string(p, stop)));
          row[k++] = v;
          if (!comma) break;
          p = comma + 1;
        }
        if (k != width_ || extra) width_problem(extra ? width_ + 1 : k);
      }
      t->push_back(row[time_col_]);
      for (int c : cols_) values.push_back(factor_ * row[c]);
      lines_.push_back(line_);
    }
    y->resize(static_cast<Eigen::Index>(t->size()), static_cast<Eigen::Index>(cols_.size()));
    for (size_t r = 0; r < t->size(); ++r)
      for (size_t c = 0; c < cols_.size(); ++c) (*y)(r, c) = values[r * cols_.size() + c];
    return !t->empty();
  }
  void start_chunk() { lines_.clear(); }
  std::string where() const { return file_ + ":" + std::to_string(line_); }
  std::string where(int line) const { return file_ + ":" + std::to_string(line); }
  const std::vector<int>& lines() const { return lines_; }

 private:
  [[noreturn]] void width_problem(size_t got) const {
    throw InputError(where() + ": row has " + (got > width_ ? "more than " + std::to_string(width_) : std::to_string(got)) +
                     " values, header has " + std::to_string(width_));
  }
  void quoted_row(const std::string& line, std::vector<double>* row) const {
    const std::vector<std::string> cells = SplitCsvLine(line, where());
    if (cells.size() != width_) width_problem(cells.size());
    for (size_t k = 0; k < width_; ++k) {
      const std::string& cell = cells[k];
      if (!ParseFiniteNumber(cell.data(), cell.data() + cell.size(), &(*row)[k]))
        throw InputError(where() + ": column " + std::to_string(k + 1) + ": " + NumberProblem(cell));
    }
  }
  // The next complete line. Following a file, at its end: with rows in hand
  // (`have_rows`) the chunk ends there (they are analysed now: the latency
  // stays within a block), else it waits for more; a line without its end
  // yet is kept (by the line reader) until the rest arrives.
  bool next_line(std::string* line, bool have_rows = false) {
    auto last_data = std::chrono::steady_clock::now();
    size_t pending = lines_in_->pending();
    for (;;) {
      const LineReader::Status s = lines_in_->read(line);
      if (s == LineReader::Status::kLine) {
        line_ = lines_in_->line_number();
        return true;
      }
      if (!follow_ || have_rows ||
          (idle_ > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - last_data).count() >= idle_)) {
        if (follow_ && have_rows) return false;
        if (!lines_in_->next(line)) return false;  // the last line, without its end
        line_ = lines_in_->line_number();
        return true;
      }
      if (lines_in_->pending() != pending) {  // part of a line came: the file grows
        pending = lines_in_->pending();
        last_data = std::chrono::steady_clock::now();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  std::string file_;
  std::ifstream own_;
  size_t size_ = 0;
  std::istream* in_ = nullptr;
  std::unique_ptr<LineReader> lines_in_;
  double factor_;
  bool follow_ = false;
  double idle_ = 0.0;
  size_t width_ = 0;
  int time_col_ = 0;
  std::vector<int> cols_;
  int line_ = 0;
  std::vector<int> lines_;  // file line of each row of the last chunk
};

// The reference list: vehicles.csv's columns (time, speed, axles,
// spacing_k, axle_weight_k; cells past a vehicle's axles empty), presence
// and direction (1 or -1) optional; other columns ignored.
std::vector<WimVehicle> ReadReference(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot be read");
  LineReader lines(in, file);
  std::string line;
  std::vector<std::string> header;
  while (header.empty() && lines.next(&line))
    if (!line.empty()) header = SplitCsvLine(line, lines.where());
  if (header.empty()) throw InputError(file + ": empty (expected a header: time,speed,axles,spacing_1,...)");
  const int header_line = lines.line_number();
  auto column = [&](const std::string& name, bool required) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end() && required)
      throw InputError(file + ":" + std::to_string(header_line) + ": no column '" + name + "'");
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int ct = column("time", true), cs = column("speed", true), ca = column("axles", true);
  const int cp = column("presence", false), cd = column("direction", false);
  std::vector<WimVehicle> out;
  while (lines.next(&line)) {
    if (line.empty()) continue;
    const std::string where = lines.where();
    const std::vector<std::string> cells = SplitCsvLine(line, where);
    if (cells.size() != header.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " fields, the header has " + std::to_string(header.size()));
    auto number_at = [&](int c, const std::string& name) {
      double v = 0;
      const std::string& cell = cells[c];
      if (!ParseFiniteNumber(cell.data(), cell.data() + cell.size(), &v))
        throw InputError(where + ": " + name + ": " + NumberProblem(cell));
      return v;
    };
    auto whole_at = [&](int c, const std::string& name, double lo, double hi) {
      const double a = number_at(c, name);
      if (!(a >= lo && a <= hi && a == std::floor(a)))
        throw InputError(where + ": " + name + " must be a whole number " + FormatDouble(lo) + ".." + FormatDouble(hi) +
                         " (got " + Excerpt(cells[c]) + ")");
      return static_cast<int>(a);
    };
    WimVehicle v;
    v.time = number_at(ct, "time");
    v.speed = number_at(cs, "speed");
    const int axles = whole_at(ca, "axles", 1, 20);
    for (int k = 1; k <= axles; ++k) {
      const std::string w = "axle_weight_" + std::to_string(k), sp = "spacing_" + std::to_string(k);
      v.weights.push_back(number_at(column(w, true), w));
      if (k < axles) v.spacing.push_back(number_at(column(sp, true), sp));
    }
    for (double w : v.weights) v.gross += w;
    // presence: how many vehicles were on the bridge with it (1: alone).
    if (cp >= 0) v.presence = whole_at(cp, "presence", 0, 1000);
    if (cd >= 0) {
      const double d = number_at(cd, "direction");
      if (d != 1 && d != -1) throw InputError(where + ": direction must be 1 (forward) or -1 (backward)");
      v.direction = static_cast<int>(d);
    }
    if (!(v.speed > 0) || !(v.gross > 0)) throw InputError(where + ": speed and weights must be positive");
    if (!out.empty() && !(v.time > out.back().time)) throw InputError(where + ": times must increase");
    out.push_back(v);
  }
  if (out.empty())
    throw InputError(file + ": no vehicles (only a header): a reference list needs at least one weighed vehicle");
  return out;
}

void EmitCriterion(YAML::Emitter& y, const AccuracyCriterion& c) {
  y << YAML::BeginMap << YAML::Key << "count" << YAML::Value << c.count << YAML::Key << "mean_percent" << YAML::Value
    << c.mean << YAML::Key << "std_dev_percent" << YAML::Value << c.std_dev << YAML::Key << "class" << YAML::Value
    << c.accuracy_class;
  y << YAML::Key << "share_within" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (size_t k = 0; k < Cost323Classes().size(); ++k)
    y << YAML::Key << Cost323Classes()[k] << YAML::Value << c.share_within[k];
  y << YAML::EndMap << YAML::EndMap;
}

std::string AccuracyYaml(const WimAccuracy& a, double pi0, const std::string& reference) {
  YAML::Emitter y;
  y.SetDoublePrecision(6);
  y << YAML::BeginMap;
  y << YAML::Key << "reference" << YAML::Value << reference;
  y << YAML::Key << "vehicles" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "reference" << YAML::Value
    << a.reference << YAML::Key << "detected" << YAML::Value << a.detected << YAML::Key << "matched" << YAML::Value
    << a.matched << YAML::Key << "flagged" << YAML::Value << a.flagged << YAML::EndMap;
  y << YAML::Key << "detection_rate" << YAML::Value << a.detection_rate;
  y << YAML::Key << "false_event_rate" << YAML::Value << a.false_rate;
  y << YAML::Key << "axle_count_rate" << YAML::Value << a.axle_count_rate;
  y << YAML::Key << "axle_spacing_max_error_m" << YAML::Value << a.spacing_max_error;
  y << YAML::Key << "axle_spacing_within_0.1m" << YAML::Value << a.spacing_within_10cm;
  y << YAML::Key << "confidence_pi0" << YAML::Value << pi0;
  y << YAML::Key << "confidence_note" << YAML::Value
    << "share of results within +-delta estimated from n, mean and std dev of the relative errors (Student t "
       "prediction); a class is met when the share reaches pi0 (0.95 by default: COST 323's pi0 depends on the "
       "test conditions and n, set wim.accuracy.confidence)";
  y << YAML::Key << "criteria" << YAML::Value << YAML::BeginMap;
  for (const auto& c : a.criteria) {
    y << YAML::Key << c.name << YAML::Value;
    EmitCriterion(y, c);
  }
  y << YAML::EndMap;
  y << YAML::Key << "weight_class" << YAML::Value << a.weight_class;
  y << YAML::Key << "weight_class_note" << YAML::Value
    << "COST 323 tolerances (gross weight 5/7/10/15/20/25%, group of axles 7/10/13/18/23/28%, single axle "
       "8/11/15/20/25/30%, axle of a group 10/14/20/25/30/35%); the worst of the four weight criteria";
  y << YAML::Key << "by_group" << YAML::Value << YAML::BeginMap;
  for (const auto& g : a.groups) {
    y << YAML::Key << g.name << YAML::Value << YAML::BeginMap << YAML::Key << "reference" << YAML::Value
      << g.reference << YAML::Key << "matched" << YAML::Value << g.matched << YAML::Key << "gross_weight"
      << YAML::Value;
    EmitCriterion(y, g.gross);
    y << YAML::EndMap;
  }
  y << YAML::EndMap << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

// What streaming the record gave besides the vehicles.
struct StreamSummary {
  long samples = 0, gaps = 0;
  double dt = 0;
  std::vector<WimStream::BlockNoise> noise;  // the detectors' noise per analysed block (WimStream)
};

// Streams the record through WimStream (a new stream after each gap),
// handing out the vehicles this rank's blocks find as they are found.
StreamSummary StreamRecord(const WimSetup& setup, const Ranks& ranks, bool quiet, const WimOptions& options,
                           const std::function<void(const WimVehicle&)>& emit,
                           const std::function<void(size_t, size_t)>& progress) {
  StreamSummary sum;
  const double factor = setup.units == "microstrain" ? 1e-6 : 1.0;
  if (setup.record == "-" && !options.follow)
    throw InputError("wim.measured.file: '-' (standard input) needs --follow");
  RecordReader reader(setup.record, setup.columns, factor, options.follow, options.idle);
  std::unique_ptr<WimStream> stream;
  long block_base = 0;
  double last_t = NAN;
  int last_line = 0;
  auto start_stream = [&] {
    stream = std::make_unique<WimStream>(setup.settings, setup.lines, sum.dt, setup.opposite_lines);
    stream->set_blocks(block_base, [ranks](long id) { return id % ranks.size == ranks.rank; });
  };
  auto flush = [&] {
    for (const WimVehicle& v : stream->take()) emit(v);
  };
  std::vector<double> t;
  Matrix y;
  auto last_report = std::chrono::steady_clock::now();
  while (true) {
    reader.start_chunk();
    if (!reader.read(8192, &t, &y)) break;
    size_t begin = 0;
    for (size_t r = 0; r < t.size(); ++r) {
      const int line = reader.lines()[r];
      if (std::isnan(last_t)) {
        last_t = t[r];
        last_line = line;
        continue;
      }
      const double step = t[r] - last_t;
      if (!(step > 0))
        throw InputError(reader.where(line) + ": time " + FormatNumber(t[r]) + " s does not increase (line " +
                         std::to_string(last_line) + ": " + FormatNumber(last_t) + " s)");
      if (sum.dt == 0) {
        // The sampling step from the longest uniform run at the start of this
        // chunk, not from one difference: the record's times are rounded
        // (to 1 us by make_wim_record: 0.001953 for 1/512 s), and one
        // rounded step, 6.4e-5 off, put the stream's clock 0.23 s behind
        // the record's after an hour.
        size_t m = r;
        while (m + 1 < t.size() && std::abs((t[m + 1] - t[m]) - step) <= 0.02 * step) ++m;
        sum.dt = (t[m] - last_t) / static_cast<double>(m - r + 1);
        // Two samples at least between the closest axles at the top speed
        // (0.8 m at 40 m/s by default: 20 ms): a coarser record cannot
        // separate axles; a time column in milliseconds reads as a step
        // of about a second.
        const WimSettings& s = setup.settings;
        const double limit = 0.5 * s.min_axle_spacing / s.max_speed;
        if (sum.dt > limit)
          throw InputError(reader.where(line) + ": time step " + FormatNumber(sum.dt) + " s: the closest axles (" +
                           FormatNumber(s.min_axle_spacing) + " m at " + FormatNumber(s.max_speed) +
                           " m/s) pass in " + FormatNumber(2 * limit) + " s, so the record needs a step of at most " +
                           FormatNumber(limit) + " s" +
                           (sum.dt >= 0.1 && sum.dt <= 20 ? " (is the time column in milliseconds? give it in seconds)" : ""));
      } else if (step > 1.5 * sum.dt) {
        // A gap: the stream so far ends; the next starts after it.
        stream->feed(t[begin], y.middleRows(begin, r - begin));
        stream->finish();
        flush();
        for (const auto& b : stream->detector_noise()) sum.noise.push_back(b);
        block_base += stream->blocks() + 1;
        stream.reset();
        begin = r;
        ++sum.gaps;
      } else if (std::abs(step - sum.dt) > 0.02 * sum.dt) {
        throw InputError(reader.where(line) + ": time step " + FormatNumber(step) + " s, " + FormatNumber(sum.dt) +
                         " s before: the record must be sampled uniformly (gaps of more than 1.5 steps are allowed)");
      }
      if (!stream && sum.dt > 0) start_stream();
      last_t = t[r];
      last_line = line;
    }
    sum.samples += static_cast<long>(t.size());
    if (!stream) continue;  // one sample so far: the step is not known yet
    // Row `begin` is where this chunk's part of the current stream starts.
    stream->feed(t[begin], y.middleRows(begin, t.size() - begin));
    flush();
    if (progress && ranks.rank == 0) progress(reader.bytes_read(), reader.bytes());
    const auto now = std::chrono::steady_clock::now();
    if (!quiet && ranks.rank == 0 && std::chrono::duration<double>(now - last_report).count() > 10.0) {
      last_report = now;
      std::fprintf(stderr, "wim: %.0f s of record\n", sum.samples * sum.dt);
    }
  }
  if (!stream) throw InputError(setup.record + ": fewer than two samples");
  stream->finish();
  flush();
  for (const auto& b : stream->detector_noise()) sum.noise.push_back(b);
  return sum;
}

// The detectors' limit of detection (WimSmallestAxle) at the speed range's
// ends and the weighed vehicles' median speed, from the record's own
// detector noise (the median over the analysed blocks, every process's).
void WriteDetectorLimits(const WimSetup& setup, const StreamSummary& sum, const std::vector<WimVehicle>& all,
                         YAML::Emitter& e) {
  auto median = [](std::vector<double> v) -> double {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
    if (v.empty()) return NAN;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const WimSettings& s = setup.settings;
  std::vector<double> speeds = {s.min_speed};
  std::vector<double> seen;
  for (const WimVehicle& v : all) seen.push_back(v.speed);
  if (!seen.empty()) speeds.push_back(median(seen));
  speeds.push_back(s.max_speed);
  e << YAML::Key << "detector_limits" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "note" << YAML::Value
    << "smallest_axle (N): the lightest axle whose detector event reaches `threshold` robust std devs of the "
       "detector's noise measured on this record, at each speed (the speed range's ends and the weighed "
       "vehicles' median); an axle must be found at both detectors";
  for (const bool entry : {true, false}) {
    std::vector<double> values;
    for (const auto& b : sum.noise) values.push_back(entry ? b.entry : b.exit);
    const double noise = median(values);
    e << YAML::Key << (entry ? "entry" : "exit") << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "noise" << YAML::Value << noise;
    e << YAML::Key << "smallest_axle" << YAML::Value << YAML::BeginSeq;
    for (double v : speeds)
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "speed" << YAML::Value << v << YAML::Key << "axle"
        << YAML::Value << (std::isfinite(noise) ? WimSmallestAxle(s, setup.lines, sum.dt, entry, noise, v) : NAN)
        << YAML::EndMap;
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndMap;
}

// A vehicle as text and back (%.17g: the doubles round-trip), for MPI.
std::string Pack(const WimVehicle& v) {
  std::string t;
  auto put = [&](double x) {
    AppendDouble(&t, x);
    t += " ";
  };
  put(v.time), put(v.speed), put(v.presence), put(v.fit_rms_percent), put(v.lag_spread), put(v.gross);
  put(v.direction);
  put(static_cast<double>(v.spacing.size()));
  for (double x : v.spacing) put(x);
  for (double x : v.weights) put(x);
  return t;
}
WimVehicle Unpack(const std::string& text) {
  std::istringstream in(text);
  WimVehicle v;
  double presence = 0, direction = 0, n = 0;
  in >> v.time >> v.speed >> presence >> v.fit_rms_percent >> v.lag_spread >> v.gross >> direction >> n;
  v.presence = static_cast<int>(presence);
  v.direction = static_cast<int>(direction);
  v.spacing.resize(static_cast<size_t>(n));
  v.weights.resize(static_cast<size_t>(n) + 1);
  for (double& x : v.spacing) in >> x;
  for (double& x : v.weights) in >> x;
  return v;
}

}  // namespace

// Under mpirun the record's blocks are dealt out over the ranks (block b on
// rank b mod N; every rank reads the record, analyses its blocks); the
// first rank gathers the vehicles and writes the files, the same bytes as
// one process. Without MPI, vehicles.csv is written as the vehicles are found.
int RunWim(const CommonOptions& common, const WimOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Ranks ranks = CurrentRanks();
  WimSetup setup;
  std::vector<WimVehicle> reference, all;
  std::unique_ptr<OutputSet> files;
  StreamSummary sum;
  const bool streaming = ranks.size == 1;
  ranks.together([&] {
    ConfigDocument doc = LoadConfigDocument(common.config);
    for (const auto& o : common.overrides) ApplyOverride(&doc, o);
    setup = LoadWim(doc);
    if (!setup.reference.empty()) reference = ReadReference(setup.reference);
    if (ranks.rank == 0) files = std::make_unique<OutputSet>(common.output_dir);
    if (options.follow && !streaming)
      throw InputError("--follow: one process only (a growing record is not split over MPI processes)");
    std::FILE* out = nullptr;
    if (streaming) {
      // Following: in place, so that it can be read while it grows (the
      // other files are committed at the end as usual).
      const std::string path =
          options.follow ? common.output_dir + "/vehicles.csv" : files->add_file("vehicles.csv");
      out = std::fopen(path.c_str(), "wb");
      if (!out) throw RunError(common.output_dir + "/vehicles.csv: cannot write: " + std::strerror(errno));
      std::fputs(VehicleHeader().c_str(), out);
    }
    struct Closer {
      std::FILE* f;
      ~Closer() {
        if (f) std::fclose(f);
      }
    } closer{out};
    sum = StreamRecord(setup, ranks, common.quiet, options, [&](const WimVehicle& v) {
      all.push_back(v);
      if (!out) return;
      const std::string row = VehicleRow(v, setup.settings);
      if (std::fwrite(row.data(), 1, row.size(), out) != row.size() || std::fflush(out) != 0)
        throw RunError(common.output_dir + "/vehicles.csv: cannot write: " + std::strerror(errno));
    }, common.progress);
    if (out) {
      closer.f = nullptr;
      if (std::fclose(out) != 0) throw RunError(common.output_dir + "/vehicles.csv: cannot write: " + std::strerror(errno));
    }
  });
  if (!streaming) {
    // Keyed by (block, order in it): time order after the merge.
    std::map<size_t, std::string> mine;
    std::map<long, size_t> count;
    for (const WimVehicle& v : all) mine[static_cast<size_t>(v.block) * 100000 + count[v.block]++] = Pack(v);
    const std::map<size_t, std::string> merged = ranks.gather(mine);
    // The detectors' noise of every rank's blocks, by block: the stated
    // limits are the same for any number of processes.
    std::map<size_t, std::string> my_noise;
    for (const auto& b : sum.noise) {
      std::string t;
      AppendDouble(&t, b.entry);
      t += " ";
      AppendDouble(&t, b.exit);
      my_noise[static_cast<size_t>(b.block)] = t;
    }
    const std::map<size_t, std::string> all_noise = ranks.gather(my_noise);
    if (ranks.rank != 0) return ranks.broadcast_status(0);
    sum.noise.clear();
    for (const auto& [block, text] : all_noise) {
      WimStream::BlockNoise b;
      b.block = static_cast<long>(block);
      std::sscanf(text.c_str(), "%lf %lf", &b.entry, &b.exit);
      sum.noise.push_back(b);
    }
    all.clear();
    std::string text = VehicleHeader();
    for (const auto& [key, packed] : merged) {
      all.push_back(Unpack(packed));
      text += VehicleRow(all.back(), setup.settings);
    }
    files->write_text("vehicles.csv", text);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  size_t multiple = 0, flagged = 0;
  for (const auto& v : all) multiple += v.presence > 1, flagged += !WimQualityFlag(v, setup.settings).empty();
  YAML::Emitter e;
  e.SetDoublePrecision(8);
  e << YAML::BeginMap << YAML::Key << "record" << YAML::Value << setup.record << YAML::Key << "samples" << YAML::Value
    << sum.samples << YAML::Key << "time_step" << YAML::Value << sum.dt << YAML::Key << "gaps" << YAML::Value << sum.gaps
    << YAML::Key << "vehicles" << YAML::Value << all.size() << YAML::Key << "multiple_presence" << YAML::Value
    << multiple << YAML::Key << "flagged" << YAML::Value << flagged << YAML::Key << "influence_lines" << YAML::Value << setup.influence_lines << YAML::Key << "detectors"
    << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "entry" << YAML::Value
    << setup.settings.channels[setup.settings.entry_channel] << YAML::Key << "exit" << YAML::Value
    << setup.settings.channels[setup.settings.exit_channel] << YAML::EndMap;
  if (ranks.size > 1) e << YAML::Key << "processes" << YAML::Value << ranks.size;
  WriteDetectorLimits(setup, sum, all, e);
  e << YAML::Key << "wall_time_s" << YAML::Value << wall << YAML::EndMap;
  files->write_text("wim.yaml", std::string(e.c_str()) + "\n");
  WimAccuracy accuracy;
  if (!reference.empty()) {
    accuracy = CompareWithReference(all, reference, setup.confidence);
    for (const auto& v : all) accuracy.flagged += !WimQualityFlag(v, setup.settings).empty();
    files->write_text("accuracy.yaml", AccuracyYaml(accuracy, setup.confidence, setup.reference));
  }
  files->commit();
  if (!common.quiet) {
    std::printf("wim: %ld samples (%.0f s, %ld gaps), %zu vehicles (%zu weighed with another on the span), %d process(es), "
                "%.2f s -> %s/vehicles.csv%s\n",
                sum.samples, sum.samples * sum.dt, sum.gaps, all.size(), multiple, ranks.size, wall,
                common.output_dir.c_str(), reference.empty() ? "" : ", accuracy.yaml");
    if (!reference.empty()) {
      std::printf("  detected %d of %d reference vehicles (%.2f%%), false events %.2f%%, axle count right %.2f%%\n",
                  accuracy.matched, accuracy.reference, 100 * accuracy.detection_rate, 100 * accuracy.false_rate,
                  100 * accuracy.axle_count_rate);
      for (const auto& c : accuracy.criteria)
        std::printf("  %-15s n %5d  mean %+6.2f%%  std %5.2f%%  class %s\n", c.name.c_str(), c.count, c.mean,
                    c.std_dev, c.accuracy_class.c_str());
      std::printf("  weight class (COST 323, pi0 %.2f): %s\n", setup.confidence, accuracy.weight_class.c_str());
    }
  }
  return ranks.broadcast_status(0);
}

}  // namespace brvean
