// The CSV reader on what spreadsheets and loggers write: a UTF-8 byte order mark, RFC 4180 quoting, CRLF line ends, subnormal
// numbers; and the refusals the catalogue checks end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "brvean/errors.h"
#include "io/csv_table.h"

namespace brvean {
namespace {

CsvTable Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseCsv(in, "t.csv");
}

TEST(CsvTable, ExcelUtf8ExportWithQuotesAndCrlf) {
  // Excel's "CSV UTF-8": a BOM, CRLF, quoted header cells, a quoted number.
  const CsvTable t = Parse("\xEF\xBB\xBF\"time\",\"strain, gauge 1\",\"a \"\"b\"\"\"\r\n0,\"1.5\",2\r\n0.01,2.5,3\r\n");
  ASSERT_EQ(t.header.size(), 3u);
  EXPECT_EQ(t.header[0], "time");
  EXPECT_EQ(t.header[1], "strain, gauge 1");
  EXPECT_EQ(t.header[2], "a \"b\"");
  EXPECT_EQ(t.column("time"), 0);
  EXPECT_EQ(t.values(0, 1), 1.5);
  EXPECT_EQ(t.values(1, 2), 3.0);
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3}));
}

TEST(CsvTable, SubnormalNumbersAreNumbers) {
  // 1e-310 is below DBL_MIN (2.2e-308): strtod reports ERANGE but returns the
  // subnormal value; it is a number, not an error. 1e400 overflows: refused.
  const CsvTable t = Parse("time,a\n0,1e-310\n1,-4.9e-324\n");
  EXPECT_GT(t.values(0, 1), 0.0);
  EXPECT_LT(t.values(0, 1), std::numeric_limits<double>::min());
  EXPECT_LT(t.values(1, 1), 0.0);
  EXPECT_THROW(Parse("time,a\n0,1e400\n"), InputError);
}

TEST(CsvTable, WhatIsNotCsvIsNamed) {
  auto message = [](const std::string& text) {
    try {
      Parse(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("time,a\r0,1\r").find("CR alone"), std::string::npos);
  EXPECT_NE(message("time,a\n# note\n0,1\n").find("t.csv:2: a line starting with '#'"), std::string::npos);
  EXPECT_NE(message(std::string("time,a\n0,1\0" "2\n", 13)).find("t.csv:2: a NUL byte"), std::string::npos);
  EXPECT_NE(message("time,a\n0,\"1\n").find("not closed"), std::string::npos);
}

// The line reader every CSV reader shares. A line longer than its bound is
// refused when the bound is passed (the 2 GB line of a broken logger once
// made the reader allocate it whole: bad_alloc after a minute); a BOM only
// before the first line; CR alone, NUL named with their line; the last line
// without its end is a line; a line cut by the end of the input (a file
// still being written) is kept and completed by what comes later.
TEST(LineReader, BoundsLinesAndKeepsTheDialectRules) {
  {
    std::istringstream in("\xEF\xBB\xBFtime,a\r\n0,1\n\xEF\xBB\xBF" "2,3");
    LineReader r(in, "f.csv");
    std::string line;
    ASSERT_TRUE(r.next(&line));
    EXPECT_EQ(line, "time,a");
    ASSERT_TRUE(r.next(&line));
    EXPECT_EQ(line, "0,1");
    ASSERT_TRUE(r.next(&line));
    EXPECT_EQ(line, "\xEF\xBB\xBF" "2,3");  // a BOM inside the file is data (then not a number)
    EXPECT_EQ(r.line_number(), 3);
    EXPECT_FALSE(r.next(&line));
  }
  {
    // 3 MB without a line end, bound 1 KiB: refused at line 2, at once.
    std::istringstream in("time,a\n" + std::string(3u << 20, '7'));
    LineReader r(in, "f.csv", 1024);
    std::string line;
    ASSERT_TRUE(r.next(&line));
    try {
      r.next(&line);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("f.csv:2: a line longer than 1 KiB"), std::string::npos) << e.what();
      EXPECT_LT(std::string(e.what()).size(), 200u);
    }
  }
  {
    std::stringstream io;
    io << "time,a\n0,1";  // the writer is in the middle of line 2
    LineReader r(io, "f.csv");
    std::string line;
    ASSERT_EQ(r.read(&line), LineReader::Status::kLine);
    EXPECT_EQ(r.read(&line), LineReader::Status::kPartial);
    EXPECT_EQ(r.pending(), 3u);
    io.clear();
    io << "5\n";
    ASSERT_EQ(r.read(&line), LineReader::Status::kLine);
    EXPECT_EQ(line, "0,15");
    EXPECT_EQ(r.read(&line), LineReader::Status::kEnd);
  }
}

// One number grammar: a leading '+', spaces and tabs around, an underflow as
// its subnormal; not hex, not inf or nan, not trailing text. The messages
// quote at most 80 bytes of the cell.
TEST(LineReader, OneNumberGrammarAndShortMessages) {
  auto parse = [](const std::string& s, double* v) { return ParseFiniteNumber(s.data(), s.data() + s.size(), v); };
  double v = 0;
  EXPECT_TRUE(parse("+0.0", &v));
  EXPECT_EQ(v, 0.0);
  EXPECT_TRUE(parse(" \t+2.5e3 ", &v));
  EXPECT_EQ(v, 2500.0);
  EXPECT_TRUE(parse("-.5", &v));
  EXPECT_EQ(v, -0.5);
  EXPECT_TRUE(parse("1e-310", &v));
  EXPECT_GT(v, 0.0);
  for (const char* bad : {"", "+", "++1", "+-1", "0x10", "inf", "nan", "1e400", "1,2", "1 2", "3m"}) EXPECT_FALSE(parse(bad, &v)) << bad;
  EXPECT_EQ(NumberProblem("nan"), "value is not finite");
  EXPECT_EQ(NumberProblem("-1e999"), "value is not finite (out of the range of a double)");
  const std::string huge(5u << 20, 'x');
  const std::string m = NumberProblem(huge);
  EXPECT_LT(m.size(), 140u);
  EXPECT_NE(m.find("(5242880 bytes)"), std::string::npos);
  // Quoted numbers and '+' read the same through the table reader.
  const CsvTable t = Parse("time,a\n\"0\",+1.5\n\"+0.01\",\" 2 \"\n");
  EXPECT_EQ(t.values(1, 0), 0.01);
  EXPECT_EQ(t.values(1, 1), 2.0);
  // An error message, however long its input, stays short (the backstop).
  EXPECT_LE(std::string(InputError("x: " + huge).what()).size(), kMaxMessage + 64);
  // A cut keeps UTF-8 whole: 81 bytes of 3-byte characters cut at 78.
  std::string euros;
  for (int k = 0; k < 27; ++k) euros += "\xE2\x82\xAC";
  EXPECT_EQ(Excerpt(euros).substr(0, 78), euros.substr(0, 78));
  EXPECT_EQ(Excerpt(euros).substr(78, 3), "\xE2\x80\xA6");
}

}  // namespace
}  // namespace brvean

#include <cstdio>
#include <cstdlib>
#include <random>

#include "io/output_set.h"

namespace brvean {
namespace {

// FormatDouble (to_chars, no trial) against the trial loop it replaced,
// written out here: "%.Pg" for P = 15, 16, 17, the first that strtod reads
// back exactly. Byte-identical on 4e5 values (2e6 when written): uniform in (-1, 1), scaled by
// 10^-20 .. 10^19, multiples of 0.0005 (times), values with three decimals,
// and edge cases (signed zero, subnormals, the largest double, integers
// beyond 2^53, powers of ten at %g's switch to exponents).
TEST(FormatDouble, SameBytesAsTheTrialLoop) {
  auto trial = [](double v) {
    char buf[40];
    for (int precision = 15; precision <= 17; ++precision) {
      std::snprintf(buf, sizeof buf, "%.*g", precision, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    return std::string(buf);
  };
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> values = {0.0, -0.0, 1e-300, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 0.1, 0.3,
                                1.0 / 3, 1e14, 1e15, 1e16, 1e17, 123456789012345678.0, 9007199254740993.0, 0.0001,
                                1e-5, 100.0, 1200.0, -2.5e-5, 0.30000000000000004, NAN, INFINITY, -INFINITY};
  for (int i = 0; i < 100000; ++i) values.push_back(u(rng));
  for (int i = 0; i < 100000; ++i) values.push_back(u(rng) * std::pow(10.0, static_cast<int>(rng() % 40) - 20));
  for (int i = 0; i < 100000; ++i) values.push_back(0.0005 * i);
  for (int i = 0; i < 100000; ++i) values.push_back(std::round(u(rng) * 1e6) / 1e3);
  long mismatches = 0;
  for (double v : values) {
    const std::string a = trial(v), b = FormatDouble(v);
    if (a != b && ++mismatches <= 5) ADD_FAILURE() << a << " vs " << b;
  }
  EXPECT_EQ(mismatches, 0);
  std::string text;
  AppendDouble(&text, 0.25);
  AppendDouble(&text, -1e-7);
  EXPECT_EQ(text, "0.25-1e-07");
}

}  // namespace
}  // namespace brvean
