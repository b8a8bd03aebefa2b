// Reading numeric CSV files (measured records, road profiles, time
// histories): one header line, comma-separated numbers, every row as long as
// the header. Any defect is an InputError naming the file and line.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "brvean/linear_algebra.h"

namespace brvean {

struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  Matrix values;  // rows x columns
  std::vector<int> lines;  // file line number of each row (blank lines are skipped)
  int column(const std::string& name) const;  // -1 if absent
  // Column by name or InputError listing what there is.
  int require_column(const std::string& name) const;
};

CsvTable ReadCsv(const std::string& file);
// The same from a stream; `file` names it in messages.
CsvTable ParseCsv(std::istream& in, const std::string& file);

// What keeps `path` from being read as an input file ("" if nothing): not
// found, a directory, not a regular file (a FIFO or device, which would block
// or never end), or the system's reason (a symlink loop, a name too long,
// permissions).
std::string InputFileProblem(const std::string& path);

// One CSV line into cells: comma-separated, RFC 4180 quoting ("a,b" is one
// cell, "" inside quotes is a quote), unquoted cells trimmed. InputError
// (naming `where`) for an unterminated quote.
std::vector<std::string> SplitCsvLine(const std::string& line, const std::string& where);

// [begin, end) as a finite number, spaces around it allowed, nothing else
// (std::from_chars: no locale, no allocation; the streaming readers' parse).
bool ParseFiniteNumber(const char* begin, const char* end, double* v);

// Checks that column `c` increases strictly (time, x); InputError otherwise.
void RequireIncreasing(const CsvTable& t, int c);

}  // namespace brvean
