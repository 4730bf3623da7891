#include "lvstab/model/vehicle_file.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace lvstab::model {
namespace {

std::string errorOf(const std::string& text) {
  try {
    (void)openVehicleText(text, "v.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleFile, UnknownTopLevelKeyIsAnError) {
  const std::string message = errorOf("name: x\nstructur: {}\n");
  EXPECT_NE(message.find("v.yaml:2:1: structur: unknown key 'structur'"), std::string::npos)
      << message;
}

TEST(VehicleFile, NeedsASection) {
  const std::string message = errorOf("name: x\n");
  EXPECT_NE(message.find("at least one of"), std::string::npos) << message;
}

TEST(VehicleFile, AcceptsASection) { EXPECT_EQ(errorOf("flight: {}\n"), ""); }

TEST(VehicleFile, NotAMapIsAnError) {
  EXPECT_NE(errorOf("- a\n- b\n").find("expected a map"), std::string::npos);
}

}  // namespace
}  // namespace lvstab::model
