// CSV reader. See csv_table.h.
#include "csv_table.h"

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
#include "output_set.h"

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

bool ParseFiniteNumber(const char* begin, const char* end, double* v) {
  while (begin < end && *begin == ' ') ++begin;
  while (end > begin && end[-1] == ' ') --end;
  if (begin == end) return false;
  const auto r = std::from_chars(begin, end, *v);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(*v);
}

namespace {

// A cell as a number: the whole cell (a NUL byte or trailing text is not a
// number), finite, underflow to a subnormal or zero accepted.
bool ParseCell(const std::string& cell, double* v, bool* out_of_range) {
  *out_of_range = false;
  if (cell.empty() || cell.find('\0') != std::string::npos) return false;
  const char* s = cell.c_str();
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s, &end);
  if (end != s + cell.size()) return false;
  if (errno == ERANGE && std::abs(*v) > 1.0) *out_of_range = true;  // overflow (underflow is fine)
  return true;
}

// What is wrong with a file's line structure, or "".
std::string LineEndProblem(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))
      return "lines end with CR alone (classic Mac line ends); save the file with LF or CRLF line ends";
  return "";
}
}  // namespace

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
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  // A UTF-8 byte order mark (Excel's "CSV UTF-8") is not part of the header.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  const std::string line_ends = LineEndProblem(text);
  if (!line_ends.empty()) throw InputError(file + ": " + line_ends);
  std::istringstream lines(text);
  CsvTable t;
  t.file = file;
  std::string line;
  int line_no = 0;
  auto where = [&] { return file + ":" + std::to_string(line_no); };
  // CRLF line ends (validated above): the CR belongs to the line end, not to
  // the last cell (a quoted last cell would otherwise keep it).
  auto next_line = [&] {
    if (!std::getline(lines, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  auto comment = [&] {
    if (Trim(line).rfind('#', 0) == 0)
      throw InputError(where() + ": a line starting with '#': CSV has no comments; remove the line (or the '#')");
  };
  while (next_line()) {
    ++line_no;
    if (!Trim(line).empty()) break;
  }
  if (Trim(line).empty()) throw InputError(file + ": CSV file is empty");
  comment();
  t.header = SplitCsvLine(line, where());
  for (size_t c = 0; c < t.header.size(); ++c)
    if (t.header[c].empty()) throw InputError(where() + ": empty column name in header");
  std::vector<double> data;
  int rows = 0;
  while (next_line()) {
    ++line_no;
    if (Trim(line).empty()) continue;
    comment();
    const auto cells = SplitCsvLine(line, where());
    if (cells.size() != t.header.size())
      throw InputError(where() + ": row has " + std::to_string(cells.size()) + " values, header has " +
                       std::to_string(t.header.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      double v = 0;
      bool out_of_range = false;
      if (!ParseCell(cells[c], &v, &out_of_range))
        throw InputError(where() + ": column '" + t.header[c] + "': not a number: '" + cells[c] + "'");
      if (out_of_range || !std::isfinite(v))
        throw InputError(where() + ": column '" + t.header[c] + "': value is not finite" +
                         (out_of_range ? " (out of the range of a double)" : ""));
      data.push_back(v);
    }
    t.lines.push_back(line_no);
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
