// The CSV reader on what spreadsheets and loggers write (issue 15, item 13,
// 15): a UTF-8 byte order mark, RFC 4180 quoting, CRLF line ends, subnormal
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
