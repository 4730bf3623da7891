// report::formatNumber (numbers in running text) and report::sensitivityText (the table of
// `lvstab sensitivity`), against the rules they document, on hand-made values.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "lvstab/report/sensitivity_text.h"
#include "lvstab/report/text.h"

namespace lvstab::report {
namespace {

TEST(FormatNumber, FixedInsideTheRangeScientificOutside) {
  EXPECT_EQ(formatNumber(1.5), "1.5000");
  EXPECT_EQ(formatNumber(0.0), "0.0000");
  EXPECT_EQ(formatNumber(-2.25, 2), "-2.25");
  EXPECT_EQ(formatNumber(kTextFixedMin), "0.0010");  // the lower end is fixed
  EXPECT_EQ(formatNumber(1e-4), "1.0000e-04");
  EXPECT_EQ(formatNumber(kTextFixedMax, 1), "1.0e+07");  // the upper end is scientific
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::quiet_NaN()), "n/a");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "n/a");
}

uncertainty::ParameterSensitivity parameter(const std::string& path, double value,
                                            double normalized) {
  uncertainty::ParameterSensitivity p;
  p.path = path;
  p.value = value;
  p.ok = true;
  p.normalized = normalized;
  return p;
}

TEST(SensitivityText, RanksByEffectAndCapsTheRows) {
  uncertainty::RootSensitivities rs;
  rs.root.s = Complex(-1.0, 2.0 * M_PI * 10.0);
  rs.parameters = {parameter("a.small", 2.0, 1e-3), parameter("b.large", 3.0, -0.5)};
  uncertainty::ParameterSensitivity failed;
  failed.path = "c.failed";
  failed.value = 4.0;
  failed.ok = false;
  failed.message = "the perturbed model is invalid";
  rs.parameters.push_back(failed);
  uncertainty::SensitivityResult result;
  result.roots = {rs};

  const std::string all = sensitivityText(result);
  EXPECT_EQ(all.rfind("root 10.000 Hz, damping ratio ", 0), 0u) << all;
  const std::size_t large = all.find("b.large");
  const std::size_t small = all.find("a.small");
  const std::size_t bad = all.find("c.failed");
  ASSERT_NE(large, std::string::npos);
  ASSERT_NE(small, std::string::npos);
  ASSERT_NE(bad, std::string::npos);
  EXPECT_LT(large, small);  // |p dzeta/dp| 0.5 before 1e-3
  EXPECT_LT(small, bad);    // the failed one last
  EXPECT_NE(all.find("(not differentiable: the perturbed model is invalid)"), std::string::npos);

  const std::string one = sensitivityText(result, 1);
  EXPECT_NE(one.find("b.large"), std::string::npos);
  EXPECT_EQ(one.find("a.small"), std::string::npos);
  EXPECT_EQ(one.find("c.failed"), std::string::npos);
}

}  // namespace
}  // namespace lvstab::report
