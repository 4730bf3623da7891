// lvstab propulsion — internal: what the stable backward/forward sweeps that give R(s) carry
// (FeedSystem and the general Network use the same), the checks both constructors share, and
// the generic pieces of the element steps (shunts, joints). Each kind's own steps are in its
// ElementKind (element_kind_internal.h); backwardStep / forwardStep dispatch to them
// (element_registry_internal.h). Not installed; src/propulsion and the tests only.
// docs/propulsion.md, "R(s): the velocity impedance".
#pragma once

#include <algorithm>

#include <cmath>
#include <complex>
#include <string>
#include <string_view>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/core/error.h"
#include "lvstab/propulsion/feed_system.h"

namespace lvstab::propulsion::detail {

// A measured element is usable only where |Re s| <= kAxisTolerance * |s|.
constexpr double kAxisTolerance = 1e-9;

// Below this |w| (w = sqrt((R + sL) sC) of a distributed line) tanh(w)/w and sech(w) are
// evaluated by their Taylor series (velocityImpedance).
constexpr double kLineSeriesBelowAbsW = 1e-4;

/// num / den as the sweeps divide (feed_system.cpp is compiled with GCC's -fcx-fortran-rules,
/// src/propulsion/CMakeLists.txt): for the tests, which compare it with operator/.
Complex sweepQuotient(Complex num, Complex den);

// ---- checks and s-independent coefficients (defined in feed_system.cpp).

/// InputError "<what>: expected a positive number, found <value>" unless 0 < value < inf.
void requirePositive(double value, const std::string& what);
/// InputError "<what>: expected a number >= 0, found <value>" unless 0 <= value < inf.
void requireNonNegative(double value, const std::string& what);
/// The fields a lumped and a distributed line share: length, area, wave speed > 0,
/// resistance >= 0 (`where` the element's path).
template <class Line>
void requireLineFields(const Line& line, const std::string& where) {
  requirePositive(line.length, where + ".length");
  requirePositive(line.area, where + ".area");
  requirePositive(line.wave_speed, where + ".wave_speed");
  requireNonNegative(line.resistance, where + ".resistance");
}

struct TimeScale {
  double seconds;
  std::string what;
};
/// InputError "ill-conditioned: ..." when the time scales span more than 30 decades or one
/// of them is not a positive finite number.
void checkScaleSpan(const std::vector<TimeScale>& scales);

/// The s-independent numbers of one element: count (segments of a line, branches of a
/// junction) and per-kind coefficients, as the sweep steps below read them.
struct Coefficients {
  int count = 1;
  double c[6] = {};
  int branches = 1;  ///< equal parallel branches downstream (a symmetric junction), else 1
};
/// The first derived parameter of the element that overflows, as the problem ("" if none).
std::string overflowProblem(const Coefficients& k, const std::string& w);

// ---- the sweep steps.

// Lossless-or-lossy line functions, stable for any |w|: with w = sqrt((R + sL) sC),
// tanhc = tanh(w)/w and sech = 1/cosh(w) (both even in w, so the branch of w is free).
struct LineFunctions {
  Complex tanhc;
  Complex sech;
};
inline LineFunctions lineFunctions(Complex series, Complex shunt) {
  Complex w = std::sqrt(series * shunt);
  if (w.real() < 0.0) w = -w;
  if (std::abs(w) < kLineSeriesBelowAbsW) {
    const Complex w2 = w * w;
    return {1.0 - w2 / 3.0 + 2.0 * w2 * w2 / 15.0, 1.0 - w2 / 2.0 + 5.0 * w2 * w2 / 24.0};
  }
  const Complex e2 = std::exp(-2.0 * w);  // |e2| <= 1
  const Complex tanh_w = (1.0 - e2) / (1.0 + e2);
  const Complex sech_w = 2.0 * std::exp(-w) / (1.0 + e2);
  return {tanh_w / w, sech_w};
}

// Particular solution of a distributed line with the uniform inertial pressure
// s rho l xdot along it: p = 0, q = k xdot with k = s rho l / (R + sL) (= A lossless).
inline Complex particularFlow(double rho_l, double area, Complex series, Complex s) {
  if (rho_l == 0.0) return Complex(0.0, 0.0);
  if (std::abs(series) == 0.0) return Complex(area, 0.0);  // s = 0 and R = 0: the limit
  return s * rho_l / series;
}

// What a sweep step reads of one element: its prepared kind (the index of its Element
// alternative), count and coefficients, the element's motion, and its transfer matrix when its
// kind is tabulated (ElementKind<T>::kTabulated).
struct SweepElement {
  int kind;
  int count;
  const double* c;
  const DuctMotion& motion;
  const Matrix2cd& measured;  // used only by a tabulated kind
  int pump_column = 0;        // pump: the velocity column of its node (seed injection)
  double pump_injection = 0;  // pump: A_p of the seed's injection A_p xdot_pump (else 0)
};

// The sweeps carry the velocity columns of R (and a network's coupled flows) in blocks of at
// most this many (no heap allocation; a chain with more columns is swept once per block): the
// scalar recursions of a chain, its impedances, are then computed once for up to this many
// columns.
constexpr int kSweepBlock = 16;

// The coefficients of the columns base .. base + width - 1 of one sweep quantity (width <=
// kSweepBlock: the columns left from base, at most a block).
struct ColumnBlock {
  int base = 0;
  int width = kSweepBlock;
  Complex c[kSweepBlock] = {};
  void add(int column, Complex v) {
    if (column >= base && column < base + width) c[column - base] += v;
  }
  void divide(Complex d) {
    for (int i = 0; i < width; ++i) c[i] /= d;
  }
  void multiply(Complex m) {
    for (int i = 0; i < width; ++i) c[i] *= m;
  }
};

/// The width of the block of columns from `base` of `columns`.
inline int blockWidth(int base, int columns) { return std::min(kSweepBlock, columns - base); }

// ---- backward sweep: the chain downstream of a station, p = z q + sum_j g_j xdot_j.
struct Downstream {
  Complex z;
  ColumnBlock g;
};

// A shunt admittance y at the station: p_out = p_in, q_out = q_in - y p_in.
inline void backwardShunt(Downstream& w, Complex y) {
  const Complex one(1.0, 0.0);
  const Complex d = one + y * w.z;
  w.z = w.z / d;
  w.g.divide(d);
}

// The joint at the element's inlet: q_before = q_after - A (xdot_new - xdot_old).
inline void backwardJoint(Downstream& w, const DuctMotion& mo) {
  if (mo.joint_area == 0.0) return;
  w.g.add(mo.column, w.z * mo.joint_area);
  w.g.add(mo.joint_from, -w.z * mo.joint_area);
}

// ---- forward sweep: the chain upstream of a station, p = sum_j h_j xdot_j - zu q.
struct Upstream {
  Complex zu;
  ColumnBlock h;
};

inline void forwardShunt(Upstream& w, Complex y) {
  const Complex one(1.0, 0.0);
  const Complex d = one + w.zu * y;
  w.zu /= d;
  w.h.divide(d);
}

// The joint at the element's inlet: q_after = q_before + A (xdot_new - xdot_old).
inline void forwardJoint(Upstream& w, const DuctMotion& mo) {
  if (mo.joint_area == 0.0) return;
  w.h.add(mo.column, w.zu * mo.joint_area);
  w.h.add(mo.joint_from, -w.zu * mo.joint_area);
}

inline Matrix2cd makeMatrix(Complex a, Complex b, Complex c, Complex d) {
  Matrix2cd m;
  m << a, b, c, d;
  return m;
}

}  // namespace lvstab::propulsion::detail
