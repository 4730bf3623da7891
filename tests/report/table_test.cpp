#include "lvstab/report/table.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace lvstab::report
