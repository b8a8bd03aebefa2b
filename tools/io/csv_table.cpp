// CSV reader. See csv_table.h.
#include "io/csv_table.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <unistd.h>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "brvean/errors.h"
#include "io/output_set.h"

namespace brvean {
namespace {
std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace

std::vector<std::string> SplitCsvLine(const std::string& line, const std::string& where) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false, was_quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cell += ch;
      }
    } else if (ch == '"' && Trim(cell).empty()) {
      quoted = was_quoted = true;
      cell.clear();
    } else if (ch == ',') {
      out.push_back(was_quoted ? cell : Trim(cell));
      cell.clear();
      was_quoted = false;
    } else {
      cell += ch;
    }
  }
  if (quoted) throw InputError(where + ": a quoted field is not closed (fields spanning lines are not supported)");
  out.push_back(was_quoted ? cell : Trim(cell));
  return out;
}

bool ParseFiniteNumber(const char* begin, const char* end, double* v, bool* out_of_range) {
  if (out_of_range) *out_of_range = false;
  while (begin < end && (*begin == ' ' || *begin == '\t')) ++begin;
  while (end > begin && (end[-1] == ' ' || end[-1] == '\t')) --end;
  // from_chars takes '-' but not '+': a '+' before a digit or point is the
  // same number (a spreadsheet's "+0.0").
  if (end - begin >= 2 && *begin == '+' && (std::isdigit(static_cast<unsigned char>(begin[1])) || begin[1] == '.'))
    ++begin;
  if (begin == end) return false;
  const auto r = std::from_chars(begin, end, *v, std::chars_format::general);
  if (r.ptr != end) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod on a copy says which (and gives the
    // subnormal or zero of an underflow).
    const std::string copy(begin, end);
    *v = std::strtod(copy.c_str(), nullptr);
    if (std::abs(*v) > 1.0) {
      if (out_of_range) *out_of_range = true;
      return false;
    }
    return true;
  }
  return r.ec == std::errc() && std::isfinite(*v);
}

std::string NumberProblem(const std::string& cell) {
  double v = 0;
  bool out_of_range = false;
  if (ParseFiniteNumber(cell.data(), cell.data() + cell.size(), &v, &out_of_range)) return "";
  if (out_of_range) return "value is not finite (out of the range of a double)";
  std::string word;
  for (char ch : cell)
    if (ch != ' ' && ch != '\t' && ch != '+' && ch != '-') word += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (word == "nan" || word == "inf" || word == "infinity") return "value is not finite";
  return "not a number: '" + Excerpt(cell) + "'";
}

std::string Excerpt(const std::string& text, size_t max) {
  if (text.size() <= max) return text;
  size_t n = max;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;  // not inside a UTF-8 character
  return text.substr(0, n) + "\xE2\x80\xA6 (" + std::to_string(text.size()) + " bytes)";
}

LineReader::LineReader(std::istream& in, std::string name, size_t max_line)
    : in_(in), name_(std::move(name)), max_line_(max_line), buffer_(size_t{1} << 16) {}

std::string LineReader::finish_line() {
  ++line_;
  std::string line = std::move(pending_);
  pending_.clear();
  if (line_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // Excel's "CSV UTF-8"
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.find('\r') != std::string::npos)
    throw InputError(where() +
                     ": lines end with CR alone (classic Mac line ends); save the file with LF or CRLF line ends");
  if (line.find('\0') != std::string::npos) throw InputError(where() + ": a NUL byte (not a text file?)");
  return line;
}

LineReader::Status LineReader::read(std::string* line) {
  std::streambuf* sb = in_.rdbuf();
  if (!sb) return Status::kEnd;
  if (byte_wise_ && pos_ == length_) {
    for (int c = sb->sbumpc(); c != std::char_traits<char>::eof(); c = sb->sbumpc()) {
      if (c == '\n') {
        *line = finish_line();
        return Status::kLine;
      }
      if (pending_.size() >= max_line_)
        throw InputError(name_ + ":" + std::to_string(line_ + 1) + ": a line longer than " +
                         std::to_string(max_line_ >> 10) + " KiB (not a CSV file, or its line ends are lost?)");
      pending_ += static_cast<char>(c);
    }
    return pending_.empty() ? Status::kEnd : Status::kPartial;
  }
  for (;;) {
    if (pos_ == length_) {
      const std::streamsize got = sb->sgetn(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
      pos_ = 0;
      length_ = got > 0 ? static_cast<size_t>(got) : 0;
      if (length_ == 0) return pending_.empty() ? Status::kEnd : Status::kPartial;
    }
    const char* start = buffer_.data() + pos_;
    const char* nl = static_cast<const char*>(std::memchr(start, '\n', length_ - pos_));
    const size_t n = nl ? static_cast<size_t>(nl - start) : length_ - pos_;
    if (pending_.size() + n > max_line_)
      throw InputError(name_ + ":" + std::to_string(line_ + 1) + ": a line longer than " +
                       std::to_string(max_line_ >> 10) + " KiB (not a CSV file, or its line ends are lost?)");
    pending_.append(start, n);
    pos_ += n + (nl ? 1 : 0);
    if (nl) {
      *line = finish_line();
      return Status::kLine;
    }
  }
}

bool LineReader::next(std::string* line) {
  const Status s = read(line);
  if (s == Status::kLine) return true;
  if (s == Status::kEnd) return false;
  *line = finish_line();
  return true;
}

int CsvTable::column(const std::string& name) const {
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return static_cast<int>(c);
  return -1;
}

int CsvTable::require_column(const std::string& name) const {
  const int c = column(name);
  if (c >= 0) return c;
  std::string have;
  for (const auto& h : header) have += (have.empty() ? "" : ", ") + h;
  throw InputError(file + ":1: no column '" + name + "' (columns: " + have + ")");
}

std::string InputFileProblem(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) return "cannot read it: " + ec.message();
  if (!std::filesystem::exists(st)) return "not found";
  if (std::filesystem::is_directory(st)) return "is a directory";
  if (!std::filesystem::is_regular_file(st)) return "is not a regular file (a FIFO, device or socket)";
  if (access(path.c_str(), R_OK) != 0) return std::string("cannot read it: ") + std::strerror(errno);
  return "";
}

CsvTable ReadCsv(const std::string& file) {
  const std::string problem = InputFileProblem(file);
  if (!problem.empty()) throw InputError(file + ": " + problem);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open CSV file: " + std::strerror(errno));
  return ParseCsv(in, file);
}

CsvTable ParseCsv(std::istream& in, const std::string& file) {
  LineReader lines(in, file);
  CsvTable t;
  t.file = file;
  std::string line;
  auto where = [&] { return lines.where(); };
  auto comment = [&] {
    if (Trim(line).rfind('#', 0) == 0)
      throw InputError(where() + ": a line starting with '#': CSV has no comments; remove the line (or the '#')");
  };
  bool have = false;
  while ((have = lines.next(&line)))
    if (!Trim(line).empty()) break;
  if (!have) throw InputError(file + ": CSV file is empty");
  comment();
  t.header = SplitCsvLine(line, where());
  for (size_t c = 0; c < t.header.size(); ++c)
    if (t.header[c].empty()) throw InputError(where() + ": empty column name in header");
  std::vector<double> data;
  int rows = 0;
  while (lines.next(&line)) {
    if (Trim(line).empty()) continue;
    comment();
    const auto cells = SplitCsvLine(line, where());
    if (cells.size() != t.header.size())
      throw InputError(where() + ": row has " + std::to_string(cells.size()) + " values, header has " +
                       std::to_string(t.header.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      double v = 0;
      const std::string& cell = cells[c];
      if (!ParseFiniteNumber(cell.data(), cell.data() + cell.size(), &v))
        throw InputError(where() + ": column '" + Excerpt(t.header[c]) + "': " + NumberProblem(cell));
      data.push_back(v);
    }
    t.lines.push_back(lines.line_number());
    ++rows;
  }
  if (rows == 0) throw InputError(file + ": CSV file has a header but no data rows");
  t.values.resize(rows, static_cast<int>(t.header.size()));
  for (int r = 0; r < rows; ++r)
    for (size_t c = 0; c < t.header.size(); ++c) t.values(r, c) = data[r * t.header.size() + c];
  return t;
}

void RequireIncreasing(const CsvTable& t, int c) {
  for (Eigen::Index r = 1; r < t.values.rows(); ++r)
    if (!(t.values(r, c) > t.values(r - 1, c)))
      throw InputError(t.file + ":" + std::to_string(t.lines[r]) + ": column '" + t.header[c] +
                       "' must increase strictly (got " + FormatDouble(t.values(r, c)) + " after " +
                       FormatDouble(t.values(r - 1, c)) + ")");
}

}  // namespace brvean
