// Reading numeric CSV files (measured records, road profiles, time
// histories): one header line, comma-separated numbers, every row as long as
// the header. Any defect is an InputError naming the file and line.
#pragma once

#include <cstddef>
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

// The lines of a text input, streamed, the same for every reader of CSV
// (records, manifests, reference lists, influence lines, profiles): a line
// is at most `max_line` bytes (a longer one is an InputError at once, not an
// allocation of the whole line), a UTF-8 byte order mark before the first
// line is dropped, CRLF and LF end lines, a CR alone (classic Mac files) or a
// NUL byte (not a text file) is an InputError naming the line.
class LineReader {
 public:
  static constexpr size_t kMaxLine = size_t{1} << 20;  // 1 MiB: 40 000 cells of a record's row
  enum class Status { kLine, kPartial, kEnd };
  LineReader(std::istream& in, std::string name, size_t max_line = kMaxLine);
  // The next line into `line` (without its end). kPartial: the input ended
  // inside a line (kept; a later call, after the input grew, goes on with
  // it); kEnd: nothing more. A streambuf read that blocks (a pipe) blocks.
  Status read(std::string* line);
  // The next line, the last one also without its end; false at the end.
  bool next(std::string* line);
  int line_number() const { return line_; }  // of the line last returned
  std::string where() const { return name_ + ":" + std::to_string(line_); }
  const std::string& name() const { return name_; }
  size_t pending() const { return pending_.size(); }  // bytes of a line without its end yet
  // Reads byte by byte from here on: a pipe's lines are handed out as they
  // arrive (a block read would wait for a whole block).
  void set_byte_wise() { byte_wise_ = true; }

 private:
  std::string finish_line();
  std::istream& in_;
  std::string name_, pending_;
  size_t max_line_;
  int line_ = 0;
  std::vector<char> buffer_;
  size_t pos_ = 0, length_ = 0;
  bool byte_wise_ = false;
};

// A user's text in a message: at most `max` bytes of it (cut at a UTF-8
// character boundary), "…" marking a cut, so a 10 MB cell gives a short line.
std::string Excerpt(const std::string& text, size_t max = 80);

// One CSV line into cells: comma-separated, RFC 4180 quoting ("a,b" is one
// cell, "" inside quotes is a quote), unquoted cells trimmed. InputError
// (naming `where`) for an unterminated quote.
std::vector<std::string> SplitCsvLine(const std::string& line, const std::string& where);

// [begin, end) as a finite number, the grammar of every CSV reader: spaces
// and tabs around it allowed, a leading '+' or '-', decimal digits with an
// optional point and exponent (std::from_chars: no locale, no allocation),
// nothing else (no hex, no "inf"); an underflow reads as the nearest
// subnormal or zero. *out_of_range (if given) tells an overflow.
bool ParseFiniteNumber(const char* begin, const char* end, double* v, bool* out_of_range = nullptr);
// Why a cell is not a finite number, for every reader's message: "value is
// not finite" (nan, inf; "out of the range of a double" for an overflow) or
// "not a number: '<its first 80 bytes>'".
std::string NumberProblem(const std::string& cell);

// Checks that column `c` increases strictly (time, x); InputError otherwise.
void RequireIncreasing(const CsvTable& t, int c);

}  // namespace brvean
