// The sweeps' complex division (network.cpp and feed_system.cpp are compiled with GCC's
// -fcx-fortran-rules: Smith's formula inline) gives bit for bit the quotient of operator/ as this
// file computes it (libgcc's range-reduced __divdc3), the reference, for operands whose parts
// are zero or of a magnitude in [2^-200, 2^200] (R(s) and its sweep quantities are within
// 1e-40..1e40): the inline formula is __divdc3's own wherever that scales nothing. Outside
// that range (subnormal, overflowing, NaN operands) the two may differ; the sweeps never get
// there with finite physical inputs.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "propulsion/sweep_internal.h"

namespace lvstab::propulsion::detail {
namespace {

std::uint64_t bitsOf(double v) {
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

TEST(SweepDivision, SameBitsAsOperatorDivideOverTheSweepRange) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(-200, 199);
  std::uniform_int_distribution<int> shape(0, 7);
  const auto part = [&]() {
    const int k = shape(rng);
    if (k == 0) return 0.0;
    const double v = std::ldexp(mantissa(rng), k == 1 ? exponent(rng) % 30 : exponent(rng));
    return k % 2 == 0 ? -v : v;
  };
  constexpr int kSamples = 500000;
  int compared = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Complex num(part(), part());
    const Complex den(part(), part());
    if (den == Complex(0.0, 0.0)) continue;
    const Complex reference = num / den;
    const Complex q = sweepQuotient(num, den);
    // Zero parts: their sign may differ (-0 vs +0), which no later product or sum with a
    // nonzero number sees.
    const bool same_real =
        q.real() == 0.0 ? reference.real() == 0.0 : bitsOf(q.real()) == bitsOf(reference.real());
    const bool same_imag =
        q.imag() == 0.0 ? reference.imag() == 0.0 : bitsOf(q.imag()) == bitsOf(reference.imag());
    EXPECT_TRUE(same_real && same_imag) << num << " / " << den << ": " << q << " vs " << reference;
    ++compared;
  }
  EXPECT_GT(compared, kSamples / 2);
}

}  // namespace
}  // namespace lvstab::propulsion::detail
