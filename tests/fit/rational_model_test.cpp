#include "lvstab/fit/rational_model.h"

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "test_support.h"

namespace lvstab::fit {
namespace {

RationalModel onePairModel() {
  RationalModel m;
  m.rows = 1;
  m.cols = 2;
  m.poles.resize(3);
  m.poles << Complex(-2.0, 0.0), Complex(-1.0, 10.0), Complex(-1.0, -10.0);
  MatrixXcd r0(1, 2);
  r0 << 4.0, -1.0;
  MatrixXcd r1(1, 2);
  r1 << Complex(1.0, 2.0), Complex(0.0, -3.0);
  m.residues = {r0, r1, r1.conjugate()};
  m.D = MatrixXd(1, 2);
  m.D << 0.5, 0.25;
  m.E = MatrixXd(1, 2);
  m.E << 0.01, 0.0;
  return m;
}

TEST(RationalModel, EvaluateMatchesTheClosedForm) {
  const RationalModel m = onePairModel();
  const Complex s(0.5, 7.0);
  // Entry (0,0) by hand: 4/(s+2) + 2 Re((1+2j)(s - conj a)) / |s - a|^2-style sum.
  const Complex a(-1.0, 10.0);
  const Complex expected = 4.0 / (s + 2.0) + Complex(1, 2) / (s - a) +
                           Complex(1, -2) / (s - std::conj(a)) + 0.5 + 0.01 * s;
  EXPECT_TRUE(testing::relativelyNear(m.evaluate(s)(0, 0), expected, 1e-14));
  EXPECT_EQ(m.realPoleCount(), 1);
  EXPECT_EQ(m.complexPairCount(), 1);
  EXPECT_TRUE(m.isStable());
  EXPECT_NO_THROW(m.validate());
  EXPECT_TRUE(m.evaluate(std::conj(s)) == m.evaluate(s).conjugate());
}

TEST(RationalModel, ValidateNamesTheBrokenPole) {
  RationalModel m = onePairModel();
  m.residues[2](0, 1) += Complex(1e-12, 0.0);
  try {
    m.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poles 2 and 3 are not exact conjugates"),
              std::string::npos)
        << e.what();
  }
  m = onePairModel();
  std::swap(m.poles[1], m.poles[2]);
  EXPECT_THROW(m.validate(), InputError);
  m = onePairModel();
  m.residues[0](0, 0) = Complex(4.0, 1.0);
  EXPECT_THROW(m.validate(), InputError);
  m = onePairModel();
  m.D.resize(2, 2);
  EXPECT_THROW(m.validate(), InputError);
}

}  // namespace
}  // namespace lvstab::fit
