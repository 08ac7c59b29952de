// Tests of core/common/csv.h: exact double formatting, strict parsing, quoting and the reader's
// error locations.
#include "core/common/csv.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "core/common/error.h"
#include "core/math/random.h"
#include "tests/testing/error_of.h"

namespace aerosens {
namespace {

using ::aerosens::testing::ErrorOf;

TEST(FormatDoubleTest, ShortestTextOfKnownValues) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(1.0), "1");
  EXPECT_EQ(FormatDouble(-2.5), "-2.5");
  EXPECT_EQ(FormatDouble(0.0), "0");
  EXPECT_EQ(FormatDouble(-0.0), "-0");
  EXPECT_EQ(FormatDouble(1e21), "1e+21");
  EXPECT_EQ(FormatDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatDouble(5e-324), "5e-324");  // smallest subnormal
}

TEST(FormatDoubleTest, RandomBitPatternsRoundTripExactly) {
  Rng rng(42, "csv_test.bits");
  int tested = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t bits = rng.NextU64();
    const double v = std::bit_cast<double>(bits);
    if (!std::isfinite(v)) continue;
    const auto back = ParseDouble(FormatDouble(v));
    ASSERT_TRUE(back.has_value()) << FormatDouble(v);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(*back), bits) << FormatDouble(v);
    ++tested;
  }
  EXPECT_GT(tested, 190000);
  for (double v : {std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::epsilon(), 1.0 / 3.0, -0.0}) {
    const auto back = ParseDouble(FormatDouble(v));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*back), std::bit_cast<std::uint64_t>(v))
        << FormatDouble(v);
  }
}

TEST(ParseDoubleTest, StrictWholeText) {
  EXPECT_EQ(ParseDouble("1.5"), 1.5);
  EXPECT_EQ(ParseDouble("-2e-3"), -2e-3);
  EXPECT_TRUE(std::isnan(*ParseDouble("nan")));
  EXPECT_EQ(ParseDouble("-inf"), -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(ParseDouble("").has_value());
  EXPECT_FALSE(ParseDouble(" 1").has_value());
  EXPECT_FALSE(ParseDouble("1 ").has_value());
  EXPECT_FALSE(ParseDouble("1.5x").has_value());
  EXPECT_FALSE(ParseDouble("abc").has_value());
  EXPECT_FALSE(ParseDouble("1e400").has_value());
  EXPECT_EQ(ParseInt64("-12"), -12);
  EXPECT_FALSE(ParseInt64("1.0").has_value());
}

TEST(CsvTest, QuotingAndReadingBack) {
  EXPECT_EQ(CsvQuote("plain"), "plain");
  EXPECT_EQ(CsvQuote("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvQuote("say \"hi\""), "\"say \"\"hi\"\"\"");

  std::ostringstream out;
  CsvWriter w(&out);
  w.Comment("key: value");
  w.Row({"name", "x", "note"});
  w.Cell("a,b");
  w.Cell(0.1);
  w.Cell("two\nlines");
  w.EndRow();
  w.Cell("q\"uote");
  w.Cell(std::int64_t{-7});
  w.EmptyCell();
  w.EndRow();
  EXPECT_EQ(out.str(),
            "# key: value\nname,x,note\n\"a,b\",0.1,\"two\nlines\"\n\"q\"\"uote\",-7,\n");

  std::istringstream in(out.str());
  CsvReader r(in, "mem.csv");
  ASSERT_EQ(r.comments().size(), 1u);
  EXPECT_EQ(r.comments()[0].text, "key: value");
  EXPECT_EQ(r.comments()[0].line, 1);
  EXPECT_EQ(r.header_line(), 2);
  ASSERT_EQ(r.columns().size(), 3u);
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(r.line(), 3);
  EXPECT_EQ(r.Cell(0), "a,b");
  EXPECT_EQ(r.Double(1), 0.1);
  EXPECT_EQ(r.Cell(2), "two\nlines");
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(r.line(), 5);  // the quoted field above spans lines 3 and 4
  EXPECT_EQ(r.Cell(0), "q\"uote");
  EXPECT_EQ(r.Int64(1), -7);
  EXPECT_TRUE(r.IsEmpty(2));
  EXPECT_FALSE(r.Next());
}

TEST(CsvTest, CrLfAndBlankLinesAccepted) {
  std::istringstream in("a,b\r\n1,2\r\n\r\n3,4\r\n");
  CsvReader r(in, "crlf.csv");
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(r.Cell(1), "2");
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(r.line(), 4);
  EXPECT_EQ(r.Cell(1), "4");
  EXPECT_FALSE(r.Next());
}

TEST(CsvTest, ErrorsNameOriginLineAndColumn) {
  const std::string text = "# c\nt_s,speed\n0,1\n1,fast\n2\n";
  {
    std::istringstream in(text);
    CsvReader r(in, "f.csv");
    ASSERT_TRUE(r.Next());
    ASSERT_TRUE(r.Next());
    EXPECT_EQ(ErrorOf([&] { r.Double(1); }),
              "f.csv:4: column 'speed': expected a number, got 'fast'");
    EXPECT_EQ(ErrorOf([&] { r.Next(); }),
              "f.csv:5: expected 2 fields as in the header row (line 2), got 1");
  }
  {
    std::istringstream in(text);
    CsvReader r(in, "f.csv");
    EXPECT_EQ(ErrorOf([&] { r.RequireColumn("alpha_rad"); }),
              "f.csv:2: missing required column 'alpha_rad'");
  }
  {
    std::istringstream in("a,b\n1,inf\n");
    CsvReader r(in, "g.csv");
    ASSERT_TRUE(r.Next());
    EXPECT_EQ(ErrorOf([&] { r.FiniteDouble(1); }),
              "g.csv:2: column 'b': expected a finite number, got 'inf'");
  }
  EXPECT_EQ(ErrorOf([] {
              std::istringstream in("a,a\n");
              CsvReader r(in, "d.csv");
            }),
            "d.csv:1: duplicate column 'a'");
  EXPECT_EQ(ErrorOf([] {
              std::istringstream in("# only a comment\n");
              CsvReader r(in, "e.csv");
            }),
            "e.csv:2: no header row of column names");
  EXPECT_EQ(ErrorOf([] {
              std::istringstream in("a\n\"open\n");
              CsvReader r(in, "q.csv");
              r.Next();
            }),
            "q.csv:2: unterminated quoted field (a '\"' is never closed)");
  EXPECT_EQ(ErrorOf([] { CsvReader::Open("/nonexistent/x.csv"); }),
            "/nonexistent/x.csv: file not found");
}

}  // namespace
}  // namespace aerosens
