// The CSV reader on what spreadsheets and loggers write: a UTF-8 byte order mark, RFC 4180 quoting, CRLF line ends, subnormal
// numbers; and the refusals the catalogue checks end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "brvean/errors.h"
#include "csv_table.h"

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
  EXPECT_NE(message(std::string("time,a\n0,1\0" "2\n", 13)).find("not a number"), std::string::npos);
  EXPECT_NE(message("time,a\n0,\"1\n").find("not closed"), std::string::npos);
}

}  // namespace
}  // namespace brvean

#include <cstdio>
#include <cstdlib>
#include <random>

#include "output_set.h"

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
