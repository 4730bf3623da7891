// The CSV writer every output file goes through (lvstab/io/csv.h): the header convention
// `name [unit]`, shortest round-trip numbers, empty cells, quoting, ragged rows.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <regex>
#include <string>
#include <system_error>

#include "lvstab/core/error.h"
#include "lvstab/io/csv.h"
#include "test_support.h"

namespace lvstab::io {
namespace {

/// The header convention as documented (docs/io.md): a name without spaces, then
/// optionally one space and the unit in brackets.
const std::regex kHeaderCell(R"(^(\S+)( \[([^\[\],"]+)\])?$)");

/// Significant digits of a decimal number's text (sign, point, exponent, leading and
/// trailing zeros not counted).
int significantDigits(const std::string& text) {
  std::string mantissa = text.substr(0, text.find_first_of("eE"));
  std::string digits;
  for (char c : mantissa) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  digits = digits.substr(first);
  return static_cast<int>(digits.find_last_not_of('0') + 1);
}

/// The shortest round-trip text by the standard library (an algorithm independent of fmt).
std::string toCharsShortest(double v) {
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, v);
  EXPECT_EQ(r.ec, std::errc());
  return std::string(buffer, r.ptr);
}

TEST(CsvNumber, IsTheShortestTextThatReadsBackBitForBit) {
  EXPECT_EQ(csvNumber(0.1), "0.1");
  EXPECT_EQ(csvNumber(0.1 + 0.2), "0.30000000000000004");  // a different double than 0.3
  EXPECT_EQ(csvNumber(-2.5), "-2.5");
  EXPECT_EQ(csvNumber(60.0), "60");
  std::mt19937_64 random(20261216);
  constexpr int kSamples = 200000;
  for (int i = 0; i < kSamples; ++i) {
    const double v = std::bit_cast<double>(random());
    if (!std::isfinite(v)) continue;
    const std::string text = csvNumber(v);
    const double back = std::strtod(text.c_str(), nullptr);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(v)) << text;
    ASSERT_LE(significantDigits(text), significantDigits(toCharsShortest(v)))
        << text << " vs " << toCharsShortest(v);
  }
}

TEST(CsvNumber, NonFiniteIsAnEmptyCell) {
  EXPECT_EQ(csvNumber(std::nan("")), "");
  EXPECT_EQ(csvNumber(std::numeric_limits<double>::infinity()), "");
}

TEST(CsvHeaderCell, NameAndUnitInBrackets) {
  EXPECT_EQ(csvHeaderCell({"frequency", "Hz"}), "frequency [Hz]");
  EXPECT_EQ(csvHeaderCell({"R11_abs", "N s/m"}), "R11_abs [N s/m]");
  EXPECT_EQ(csvHeaderCell({"damping_ratio", "1"}), "damping_ratio [1]");
  EXPECT_EQ(csvHeaderCell({"dof", ""}), "dof");
  EXPECT_EQ(csvHeaderCell({"structure.nodes[2].mass", "kg"}), "structure.nodes[2].mass [kg]");
  // A name from a model file never breaks the convention.
  EXPECT_EQ(csvHeaderCell({"q_first mode, \"b\"", "m"}), "q_first_mode___b_ [m]");
  for (const char* unit : {"a[b", "a]", "a,b", "\""}) {
    EXPECT_THROW((void)csvHeaderCell({"x", unit}), InternalError) << unit;
  }
}

TEST(CsvWriter, WritesRowsThatReadCsvReadsBack) {
  CsvWriter csv({{"frequency", "Hz"}, {"gain", "dB"}, {"note", ""}});
  csv.number(0.1).number(std::optional<double>()).text("a, \"b\"").endRow();
  csv.number(1e-300).number(std::optional<double>(-3.25)).text("plain").endRow();
  const std::string text = csv.str();
  EXPECT_EQ(text,
            "frequency [Hz],gain [dB],note\n"
            "0.1,,\"a, \"\"b\"\"\"\n"
            "1e-300,-3.25,plain\n");
  std::smatch m;
  for (const std::string cell : {"frequency [Hz]", "gain [dB]", "note"}) {
    EXPECT_TRUE(std::regex_match(cell, m, kHeaderCell)) << cell;
  }
}

TEST(CsvWriter, RaggedRowsAreInternalErrors) {
  CsvWriter csv({{"a", "1"}, {"b", "1"}});
  csv.number(1.0);
  EXPECT_THROW(csv.endRow(), InternalError);
  EXPECT_THROW((void)csv.str(), InternalError);
  csv.number(2.0);
  EXPECT_THROW(csv.number(3.0), InternalError);
  csv.endRow();
  EXPECT_EQ(csv.str(), "a [1],b [1]\n1,2\n");
}

TEST(CsvWriter, ReadCsvReadsTheValuesBackBitForBit) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  CsvWriter csv({{"x", "m"}, {"y", "s"}});
  std::vector<double> values;
  constexpr int kRows = 1000;
  for (int i = 0; i < 2 * kRows; ++i) values.push_back(std::pow(10.0, exponent(random)) * 1.2345);
  for (int i = 0; i < kRows; ++i) csv.number(values[2 * i]).number(values[2 * i + 1]).endRow();
  const auto dir = lvstab::testing::makeTempDir("csv_writer");
  const auto path = lvstab::testing::writeTextFile(dir / "t.csv", csv.str());
  const CsvTable table = readCsv(path);
  ASSERT_EQ(table.values.rows(), kRows);
  EXPECT_EQ(table.columns, (std::vector<std::string>{"x [m]", "y [s]"}));
  for (int i = 0; i < kRows; ++i) {
    EXPECT_EQ(table.values(i, 0), values[2 * i]);
    EXPECT_EQ(table.values(i, 1), values[2 * i + 1]);
  }
}

}  // namespace
}  // namespace lvstab::io
