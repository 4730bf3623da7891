#include "lvstab/report/table.h"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include "lvstab/core/error.h"
#include "lvstab/report/json.h"

namespace lvstab::report {
namespace {

TEST(Table, AlignsColumns) {
  Table t({"i", "name"}, {Align::kRight, Align::kLeft});
  t.addRow({"1", "a"});
  t.addRow({"10", "bcd"});
  EXPECT_EQ(t.render(), " i  name\n--------\n 1  a\n10  bcd\n");
  EXPECT_THROW(t.addRow({"1"}), InternalError);
}

TEST(Json, RefusesNonFiniteNumbers) {
  nlohmann::json j = {{"a", {1.0, std::nan("")}}};
  EXPECT_THROW(requireFiniteNumbers(j), InternalError);
  nlohmann::json ok = {{"a", {1.0, 2.0}}, {"z", complexToJson({1.0, -2.0})}};
  EXPECT_NO_THROW(requireFiniteNumbers(ok));
  EXPECT_EQ(ok["z"][1].get<double>(), -2.0);
}

/// The cells of column `c` of a rendered table (after the header and its underline).
std::vector<std::string> columnCells(const std::string& rendered, std::size_t c) {
  std::vector<std::string> cells;
  std::istringstream in(rendered);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (n++ < 2) continue;
    std::istringstream words(line);
    std::string word;
    for (std::size_t k = 0; k <= c && words >> word; ++k) {
      if (k == c) cells.push_back(word);
    }
  }
  return cells;
}

const std::regex kFixed(R"(^-?[0-9]+\.[0-9]+$)");
const std::regex kScientific(R"(^-?[0-9]\.[0-9]+e[-+][0-9]+$)");

TEST(Table, OneNotationPerColumn) {
  Table t({"fixed", "mixed", "text"});
  t.addRow({Number{12.5, 2}, Number{0.5, 3}, "a"});
  t.addRow({Number{0.0, 2}, Number{2e-5, 3}, "b"});
  t.addRow({Number{-9999999.0, 2}, Number{3e8, 3}, "c"});
  const std::string out = t.render();
  for (const std::string& cell : columnCells(out, 0)) {
    EXPECT_TRUE(std::regex_match(cell, kFixed)) << cell << "\n" << out;
  }
  // One value outside [1e-4, 1e7) makes the whole column scientific.
  const std::vector<std::string> mixed = columnCells(out, 1);
  ASSERT_EQ(mixed.size(), 3U);
  for (const std::string& cell : mixed) {
    EXPECT_TRUE(std::regex_match(cell, kScientific)) << cell << "\n" << out;
  }
  EXPECT_EQ(mixed[0], "5.000e-01");
  EXPECT_EQ(columnCells(out, 0)[0], "12.50");
  // Fixed columns keep `digits` significant digits in their smallest value: 0.0050 would
  // keep 2, so the whole column gets 2 more decimals.
  Table small({"x"});
  small.addRow({Number{0.5, 4}});
  small.addRow({Number{0.005, 4}});
  EXPECT_EQ(columnCells(small.render(), 0), (std::vector<std::string>{"0.500000", "0.005000"}));
  Table tiny({"x"});
  tiny.addRow({Number{1.0, 2}});
  tiny.addRow({Number{1.5e-4, 2}});  // at most 3 more decimals
  EXPECT_EQ(columnCells(tiny.render(), 0), (std::vector<std::string>{"1.00000", "0.00015"}));
}

TEST(Table, ComplexCellsShareTheColumnNotation) {
  Table t({"s"});
  t.addRow({ComplexNumber{{-0.25, 24.9987}, 4}});
  EXPECT_NE(t.render().find("\n-0.2500 + 24.9987j\n"), std::string::npos) << t.render();
  t.addRow({ComplexNumber{{-1e-6, -3.0}, 2}});
  const std::string out = t.render();
  // A tiny real part makes both parts of every cell of the column scientific.
  EXPECT_NE(out.find("-2.5000e-01 + 2.4999e+01j"), std::string::npos) << out;
  EXPECT_NE(out.find("-1.00e-06 - 3.00e+00j"), std::string::npos) << out;
}

TEST(Table, NonFiniteAndMissingValues) {
  Table t({"x"});
  t.addRow({Number{std::nan(""), 2}});
  t.addRow({numberOr(std::nullopt, 2)});
  t.addRow({numberOr(1.5, 2)});
  EXPECT_EQ(t.render(), "   x\n----\n n/a\n   -\n1.50\n");
}

/// Significant digits of a decimal number's text.
int significantDigits(const std::string& text) {
  std::string digits;
  for (char c : text.substr(0, text.find_first_of("eE"))) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  digits = digits.substr(first);
  return static_cast<int>(digits.find_last_not_of('0') + 1);
}

TEST(JsonText, ShortestRoundTripNumbersInTheLayoutOfDump) {
  const nlohmann::json j = {{"f", 0.1},
                            {"n", 3},
                            {"list", {1.0, -2.5, 1e-300}},
                            {"e", {}},
                            {"o", nlohmann::json::object()},
                            {"s", "a\"b"},
                            {"b", true}};
  const std::string text = jsonText(j);
  EXPECT_NE(text.find("\"f\": 0.1,"), std::string::npos) << text;
  EXPECT_NE(text.find("1.0,"), std::string::npos) << text;  // stays a float
  EXPECT_EQ(nlohmann::json::parse(text), j);
  // Without floats the layout is nlohmann's dump(2) exactly.
  const nlohmann::json ints = {{"a", {1, 2, {{"b", "x"}}}}, {"c", nlohmann::json::array()}};
  EXPECT_EQ(jsonText(ints), ints.dump(2));
}

TEST(JsonText, RandomDoublesReadBackBitForBitWithTheFewestDigits) {
  std::mt19937_64 random(42);
  constexpr int kSamples = 100000;
  nlohmann::json values = nlohmann::json::array();
  std::vector<double> expected;
  for (int i = 0; i < kSamples; ++i) {
    const double v = std::bit_cast<double>(random());
    if (!std::isfinite(v)) continue;
    values.push_back(v);
    expected.push_back(v);
  }
  const std::string text = jsonText(values);
  const nlohmann::json back = nlohmann::json::parse(text);
  ASSERT_EQ(back.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_TRUE(back[i].is_number_float()) << i;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(back[i].get<double>()),
              std::bit_cast<std::uint64_t>(expected[i]));
  }
  // Each number as written has no more digits than std::to_chars's shortest form.
  std::istringstream in(text);
  std::string line;
  std::size_t i = 0;
  while (std::getline(in, line)) {
    if (line == "[" || line == "]") continue;
    std::string number = line.substr(line.find_first_not_of(' '));
    if (!number.empty() && number.back() == ',') number.pop_back();
    char buffer[64];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, expected[i++]);
    ASSERT_LE(significantDigits(number), significantDigits(std::string(buffer, r.ptr))) << number;
  }
  EXPECT_EQ(i, expected.size());
}

}  // namespace
}  // namespace lvstab::report
