// CSV reader. See csv_table.h.
#include "csv_table.h"

#include <cerrno>
#include <cmath>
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
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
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

CsvTable ReadCsv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open CSV file");
  return ParseCsv(in, file);
}

CsvTable ParseCsv(std::istream& in, const std::string& file) {
  CsvTable t;
  t.file = file;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!Trim(line).empty()) break;
  }
  if (Trim(line).empty()) throw InputError(file + ": CSV file is empty");
  t.header = Split(line);
  for (size_t c = 0; c < t.header.size(); ++c)
    if (t.header[c].empty())
      throw InputError(file + ":" + std::to_string(line_no) + ": empty column name in header");
  std::vector<double> data;
  int rows = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const auto cells = Split(line);
    if (cells.size() != t.header.size())
      throw InputError(file + ":" + std::to_string(line_no) + ": row has " + std::to_string(cells.size()) +
                       " values, header has " + std::to_string(t.header.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      const char* s = cells[c].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (cells[c].empty() || *end != '\0' || errno == ERANGE)
        throw InputError(file + ":" + std::to_string(line_no) + ": column '" + t.header[c] +
                         "': not a number: '" + cells[c] + "'");
      if (!std::isfinite(v))
        throw InputError(file + ":" + std::to_string(line_no) + ": column '" + t.header[c] +
                         "': value is not finite");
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
