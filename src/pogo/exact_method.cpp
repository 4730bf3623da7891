// lvstab pogo — exact refinement and completeness count (see exact_method.h).
#include "lvstab/pogo/exact_method.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/SVD>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "newton.h"

namespace lvstab::pogo {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct LogDet {
  double log_abs = 0.0;
  double arg = 0.0;
  bool ok = true;
};

LogDet logDet(const CoupledProblem& problem, Complex s, double omega_ref, MatrixXcd& t) {
  LogDet out;
  problem.assembleScaled(s, omega_ref, t);
  if (!t.allFinite()) {
    out.ok = false;
    return out;
  }
  const Eigen::PartialPivLU<MatrixXcd> lu(t);
  const MatrixXcd& f = lu.matrixLU();
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    const Complex u = f(i, i);
    if (u == Complex(0.0)) {
      out.ok = false;
      return out;
    }
    out.log_abs += std::log(std::abs(u));
    out.arg += std::arg(u);
  }
  if (lu.permutationP().determinant() < 0) out.arg += std::numbers::pi;
  return out;
}

double wrap(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a > std::numbers::pi) a -= two_pi;
  if (a <= -std::numbers::pi) a += two_pi;
  return a;
}

bool inside(Complex s, double re0, double re1, double im0, double im1) {
  return s.real() > re0 && s.real() < re1 && s.imag() > im0 && s.imag() < im1;
}

// A converged Newton iterate is accepted as a root only below this backward error.
constexpr double kAcceptResidual = 1e-8;

bool sameRoot(Complex a, Complex b, double omega_ref) {
  return std::abs(a - b) <= 1e-7 * std::max(std::abs(a), 1e-3 * omega_ref);
}

}  // namespace

void RefineOptions::validate() const {
  if (!(tolerance >= 1e-15 && tolerance <= 1e-3)) {
    throw InputError(fmt::format(
        "pogo option refine_tolerance: expected a relative step in [1e-15, 1e-3], found {}",
        tolerance));
  }
  if (max_iterations < 1 || max_iterations > 1000) {
    throw InputError(
        fmt::format("pogo option refine_max_iterations: expected an integer in [1, 1000], found {}",
                    max_iterations));
  }
  if (contour_points < 8 || contour_points > 100000) {
    throw InputError(
        fmt::format("pogo option contour_points: expected an integer in [8, 100000], found {}",
                    contour_points));
  }
  if (search_points_per_hz < 1 || search_points_per_hz > 100) {
    throw InputError(
        fmt::format("pogo option search_points_per_hz: expected an integer in [1, 100], found {}",
                    search_points_per_hz));
  }
}

const char* toString(CompletenessStatus status) {
  switch (status) {
    case CompletenessStatus::kComplete:
      return "complete";
    case CompletenessStatus::kRecovered:
      return "complete after search";
    case CompletenessStatus::kMismatch:
      return "count mismatch";
    case CompletenessStatus::kContourFailed:
      return "contour failed";
    case CompletenessStatus::kPoleUnconfirmed:
      return "pole count unconfirmed";
    case CompletenessStatus::kNotChecked:
      return "not checked";
  }
  return "?";
}

Winding windingNumber(const CoupledProblem& problem, double re_min, double re_max, double im_min,
                      double im_max, double omega_ref, int points_per_edge) {
  Winding out;
  MatrixXcd t;
  const std::array<Complex, 5> corners = {Complex(re_min, im_min), Complex(re_max, im_min),
                                          Complex(re_max, im_max), Complex(re_min, im_max),
                                          Complex(re_min, im_min)};
  double total = 0.0;
  for (std::size_t e = 0; e < 4; ++e) {
    const Complex z0 = corners[e];
    const Complex z1 = corners[e + 1];
    struct Node {
      double t;
      LogDet v;
    };
    std::vector<Node> stack;
    // Process segments left to right: keep (t_a, v_a) and a stack of pending right ends.
    Node left{0.0, logDet(problem, z0, omega_ref, t)};
    ++out.evaluations;
    if (!left.v.ok) {
      out.ok = false;
      return out;
    }
    for (int k = points_per_edge; k >= 1; --k) {
      const double tk = static_cast<double>(k) / points_per_edge;
      stack.push_back({tk, logDet(problem, z0 + tk * (z1 - z0), omega_ref, t)});
      ++out.evaluations;
    }
    while (!stack.empty()) {
      const Node right = stack.back();
      if (!right.v.ok) {
        out.ok = false;
        return out;
      }
      const double d_arg = wrap(right.v.arg - left.v.arg);
      const double d_abs = std::abs(right.v.log_abs - left.v.log_abs);
      if ((std::abs(d_arg) < std::numbers::pi / 4.0 && d_abs < 1.0) || right.t - left.t < 1e-10) {
        if (right.t - left.t < 1e-10) out.ok = false;
        total += d_arg;
        left = right;
        stack.pop_back();
        continue;
      }
      const double tm = 0.5 * (left.t + right.t);
      stack.push_back({tm, logDet(problem, z0 + tm * (z1 - z0), omega_ref, t)});
      ++out.evaluations;
      if (out.evaluations > 200000) {
        out.ok = false;
        return out;
      }
    }
  }
  const double turns = total / (2.0 * std::numbers::pi);
  out.winding = static_cast<int>(std::lround(turns));
  if (std::abs(turns - out.winding) > 0.05) out.ok = false;
  return out;
}

/// The near-zero candidates are the fast method's, not refined: a rational fit of relative
/// error e splits the double rigid-body root at s = 0 by about sqrt(e) times the scale of s,
/// and the augmentation may add an eigenvalue there that the exact T does not have. The
/// argument principle decides: when a box inside the near-zero tolerance holds as many roots of
/// the exact det T as a box holding every near-zero candidate, all the exact roots near zero
/// are within the tolerance, and they are listed as s = 0 (confirmed by the count).
void confirmNearZeroRoots(const CoupledProblem& problem, const Band& band, double omega_ref,
                          std::vector<Complex>& near_zero) {
  if (near_zero.empty()) return;
  constexpr double kBoxShare = 0.5;     ///< inner half-width: this share of the tolerance
  constexpr double kOuterMargin = 2.0;  ///< outer half-width: this times the largest candidate
  constexpr int kBoxPointsPerEdge = 16;
  const double inner = kBoxShare * band.nearZeroRadius();
  double outer = inner;
  for (const Complex& z : near_zero) outer = std::max(outer, kOuterMargin * std::abs(z));
  const Winding w_inner =
      windingNumber(problem, -inner, inner, -inner, inner, omega_ref, kBoxPointsPerEdge);
  const Winding w_outer =
      windingNumber(problem, -outer, outer, -outer, outer, omega_ref, kBoxPointsPerEdge);
  if (!w_inner.ok || !w_outer.ok || w_inner.winding != w_outer.winding || w_inner.winding < 1)
    return;
  near_zero.assign(1, Complex(0.0, 0.0));
}

ExactResult refineAndCount(const CoupledProblem& problem, const std::vector<Complex>& candidates,
                           const ImpedanceFit& fit, const Band& band,
                           const RefineOptions& options) {
  band.validate();
  options.validate();
  const double omega_ref = band.omegaMax();
  const double max_step = 0.2 * omega_ref;
  ExactResult out;
  auto t0 = std::chrono::steady_clock::now();

  // 1. Refinement of the fast eigenvalues (upper half-plane, within reach of the band).
  struct Start {
    Complex s0;
    detail::NewtonResult r;
  };
  std::vector<Start> starts;
  // Near-zero candidates (the free-free rigid-body motion, |s| < 2 pi rigid_body_hz) are
  // not refined: T(0) = K is singular, so s = 0 is a multiple root there, on which Newton
  // converges only linearly (it took 40 iterations per start, twice, and most of the
  // refinement time); they do not decide POGO stability and are listed as the fast method
  // gives them, with their residual on the exact T.
  std::vector<Complex> near_zero;
  const double rigid_radius = radPerSecondFromHz(band.rigid_body_hz);
  for (const Complex& c : candidates) {
    if (c.imag() < -1e-12 * std::abs(c)) continue;
    if (std::abs(c) > 2.0 * omega_ref) continue;
    const Complex c0(c.real(), std::max(c.imag(), 0.0));
    if (std::abs(c0) < rigid_radius) {
      near_zero.push_back(c0);
      continue;
    }
    starts.push_back(
        {c0, detail::newtonOnDeterminant(problem, c0, omega_ref, {}, options.max_iterations,
                                         options.tolerance, max_step)});
  }
  // Duplicates: keep the start closest to the root, re-run the others with deflation.
  std::vector<Complex> distinct;
  std::vector<std::size_t> order(starts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(starts[a].r.s - starts[a].s0) < std::abs(starts[b].r.s - starts[b].s0);
  });
  std::vector<Root> roots;
  auto addRoot = [&](const detail::NewtonResult& r) {
    const detail::ResidualResult res = detail::residualAt(problem, r.s, omega_ref);
    if (!(res.relative <= kAcceptResidual)) return false;  // a false convergence
    Root root;
    root.s = r.s;
    if (std::abs(root.s.imag()) <= 1e-11 * std::abs(root.s)) root.s = Complex(root.s.real(), 0.0);
    root.converged = r.converged;
    root.iterations = r.iterations;
    root.further_change = r.further_change;
    root.residual = res.relative;
    root.structure_share = res.structure_share;
    root.kind = classify(root.s, band);
    roots.push_back(root);
    distinct.push_back(root.s);
    return true;
  };
  std::vector<std::size_t> rerun;
  for (std::size_t i : order) {
    const detail::NewtonResult& r = starts[i].r;
    if (!r.converged) {
      rerun.push_back(i);
      continue;
    }
    const bool dup = std::any_of(distinct.begin(), distinct.end(),
                                 [&](Complex d) { return sameRoot(d, r.s, omega_ref); });
    if (dup || !addRoot(r)) rerun.push_back(i);
  }
  for (std::size_t i : rerun) {
    const detail::NewtonResult r =
        detail::newtonOnDeterminant(problem, starts[i].s0, omega_ref, distinct,
                                    options.max_iterations, options.tolerance, max_step);
    const bool dup = std::any_of(distinct.begin(), distinct.end(),
                                 [&](Complex d) { return sameRoot(d, r.s, omega_ref); });
    const bool added = r.converged && !dup && r.s.imag() >= -1e-9 * std::abs(r.s) && addRoot(r);
    if (!added && !dup && classify(starts[i].s0, band) == RootKind::kBand) {
      ++out.not_converged;
    }
  }
  confirmNearZeroRoots(problem, band, omega_ref, near_zero);
  for (const Complex& z : near_zero) {
    if (std::any_of(distinct.begin(), distinct.end(),
                    [&](Complex d) { return sameRoot(d, z, omega_ref); }))
      continue;
    const detail::ResidualResult res = detail::residualAt(problem, z, omega_ref);
    Root root;
    root.s = std::abs(z.imag()) <= 1e-11 * std::abs(z) ? Complex(z.real(), 0.0) : z;
    root.converged = false;  // not refined
    root.residual = res.relative;
    root.structure_share = res.structure_share;
    root.kind = classify(root.s, band);  // rigid body only within the near-zero tolerance
    roots.push_back(root);
    distinct.push_back(root.s);
  }
  out.refine_seconds = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();

  // 2. Completeness in the band region.
  Completeness& c = out.completeness;
  double re0 = -band.decayLimit();
  double re1 = band.decayLimit();
  double im0 = band.omegaMin();
  double im1 = band.omegaMax();
  // Poles of R inside (refined from the fitted poles).
  int unconfirmed_inside = 0;
  std::vector<Complex> poles;
  std::vector<int> pole_order;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k) {
    const Complex p0 = fit.poles(k);
    if (p0.imag() <= 0.0) continue;
    // A surplus pole of the fit (negligible residue, truncated to rank 0) is no pole of R.
    if (fit.ranks[static_cast<std::size_t>(k)] == 0) continue;
    if (!inside(p0, 1.2 * re0, 1.2 * re1, 0.8 * im0, 1.2 * im1)) continue;
    const Eigen::JacobiSVD<MatrixXcd> svd(fit.residues[static_cast<std::size_t>(k)],
                                          Eigen::ComputeThinU | Eigen::ComputeThinV);
    const VectorXcd u = svd.matrixU().col(0);
    const VectorXcd v = svd.matrixV().col(0);
    Complex p = p0;
    bool ok = false;
    double last_step = 0.0;
    // Newton on rho(s) = 1 / (u^H R(s) v), which is analytic with a simple zero at the pole.
    const auto rho = [&](Complex z) { return 1.0 / u.dot(problem.impedance(z) * v); };
    for (int it = 0; it < 50; ++it) {
      const Complex f = rho(p);
      if (!std::isfinite(std::abs(f))) {
        // R overflows exactly on its pole (and inf * e^{-s tau} is NaN): an iterate after a
        // small step has landed on the pole; a fitted pole exactly on it restarts next to it.
        if (it > 0 && last_step <= 1e-6 * std::abs(p)) {
          ok = true;
          break;
        }
        if (it > 0) break;
        p += Complex(1e-9, 1e-9) * std::abs(p);
        continue;
      }
      if (f == Complex(0.0)) {
        ok = true;
        break;
      }
      const double h = 1e-6 * std::abs(p);
      const Complex ih(0.0, h);
      const Complex df =
          ((rho(p + h) - rho(p - h)) - Complex(0.0, 1.0) * (rho(p + ih) - rho(p - ih))) / (4.0 * h);
      if (!std::isfinite(std::abs(f)) || !std::isfinite(std::abs(df)) || df == Complex(0.0)) break;
      const Complex step = f / df;
      p -= step;
      last_step = std::abs(step);
      if (std::abs(step) <= 1e-12 * std::abs(p)) {
        ok = true;
        break;
      }
    }
    if (!ok || std::abs(p - p0) > 0.05 * std::abs(p0)) {
      c.message +=
          fmt::format("fitted pole {:.4g}{:+.4g}j not confirmed on R(s); ", p0.real(), p0.imag());
      if (inside(p0, re0, re1, im0, im1)) ++unconfirmed_inside;
      continue;
    }
    // Order: rank of the residue of L_sp R L_qs (compressed to distinct DOFs).
    double radius = 1e-4 * std::abs(p);
    for (const Complex& q : distinct)
      if (std::abs(q - p) > 0.0) radius = std::min(radius, 0.3 * std::abs(q - p));
    const int m = 32;
    Matrix42cd res = Matrix42cd::Zero();
    for (int j = 0; j < m; ++j) {
      const Complex e = std::polar(radius, 2.0 * std::numbers::pi * j / m);
      res += problem.impedance(p + e) * e / static_cast<double>(m);
    }
    std::vector<Eigen::Index> fd;
    std::vector<Eigen::Index> vd;
    for (Eigen::Index d : problem.dofs().forceDofs())
      if (std::find(fd.begin(), fd.end(), d) == fd.end()) fd.push_back(d);
    for (Eigen::Index d : problem.dofs().velocityDofs())
      if (std::find(vd.begin(), vd.end(), d) == vd.end()) vd.push_back(d);
    MatrixXcd b =
        MatrixXcd::Zero(static_cast<Eigen::Index>(fd.size()), static_cast<Eigen::Index>(vd.size()));
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = 0; j < 2; ++j) {
        const auto fi = std::find(fd.begin(), fd.end(), problem.dofs().forceDofs()[i]) - fd.begin();
        const auto vj =
            std::find(vd.begin(), vd.end(), problem.dofs().velocityDofs()[j]) - vd.begin();
        b(fi, vj) += res(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      }
    }
    const Eigen::JacobiSVD<MatrixXcd> bs(b);
    int rank = 0;
    for (Eigen::Index i = 0; i < bs.singularValues().size(); ++i)
      if (bs.singularValues()(i) > 1e-8 * bs.singularValues()(0)) ++rank;
    if (rank == 0) continue;
    if (std::any_of(poles.begin(), poles.end(),
                    [&](Complex q) { return sameRoot(q, p, omega_ref); }))
      continue;
    poles.push_back(p);
    pole_order.push_back(rank);
  }
  // Move the edges away from known roots and poles.
  const double delta = 1e-3 * omega_ref;
  std::vector<Complex> known = distinct;
  known.insert(known.end(), poles.begin(), poles.end());
  for (int pass = 0; pass < 50; ++pass) {
    bool moved = false;
    for (const Complex& z : known) {
      const bool in_re = z.real() > re0 - delta && z.real() < re1 + delta;
      const bool in_im = z.imag() > im0 - delta && z.imag() < im1 + delta;
      if (in_re && std::abs(z.imag() - im0) < delta) {
        im0 -= 3.0 * delta;
        moved = true;
      }
      if (in_re && std::abs(z.imag() - im1) < delta) {
        im1 += 3.0 * delta;
        moved = true;
      }
      if (in_im && std::abs(z.real() - re0) < delta) {
        re0 -= 3.0 * delta;
        moved = true;
      }
      if (in_im && std::abs(z.real() - re1) < delta) {
        re1 += 3.0 * delta;
        moved = true;
      }
    }
    if (!moved) break;
  }
  c.region_re_min = re0;
  c.region_re_max = re1;
  c.region_im_min = im0;
  c.region_im_max = im1;
  for (std::size_t i = 0; i < poles.size(); ++i) {
    if (inside(poles[i], re0, re1, im0, im1)) {
      c.poles_inside += pole_order[i];
      c.poles.push_back(poles[i]);
    }
  }
  const Winding w = windingNumber(problem, re0, re1, im0, im1, omega_ref, options.contour_points);
  c.contour_evaluations = w.evaluations;
  c.winding = w.winding;
  c.count = w.winding + c.poles_inside;
  auto countFound = [&]() {
    return static_cast<int>(std::count_if(distinct.begin(), distinct.end(), [&](Complex z) {
      return inside(z, re0, re1, im0, im1);
    }));
  };
  c.found = countFound();
  if (!w.ok) {
    c.status = CompletenessStatus::kContourFailed;
    c.message += "the phase of det T(s) could not be tracked along the contour";
  } else if (c.count == c.found) {
    c.status = CompletenessStatus::kComplete;
  } else {
    // Deflated Newton from s0; a new root inside the region is added and counted.
    const auto searchFrom = [&](Complex s0) {
      const detail::NewtonResult r = detail::newtonOnDeterminant(
          problem, s0, omega_ref, distinct, options.max_iterations, options.tolerance, max_step);
      if (!r.converged || !inside(r.s, re0, re1, im0, im1)) return;
      if (std::any_of(distinct.begin(), distinct.end(),
                      [&](Complex d) { return sameRoot(d, r.s, omega_ref); }))
        return;
      if (!addRoot(r)) return;
      ++c.recovered;
      c.found = countFound();
    };
    // Search the region for the missing roots: deflated Newton from a grid.
    const double f0 = hzFromRadPerSecond(im0);
    const double f1 = hzFromRadPerSecond(im1);
    const int nf = std::max(2, static_cast<int>((f1 - f0) * options.search_points_per_hz));
    const std::array<double, 5> levels = {0.005, 0.02, 0.05, 0.15, 0.4};
    for (int i = 0; i <= nf && c.found < c.count; ++i) {
      const double wv = im0 + (im1 - im0) * i / nf;
      for (double zeta : levels) {
        if (c.found >= c.count) break;
        searchFrom(Complex(std::max(re0, -zeta * wv), wv));
      }
    }
    // Roots close to a pole of R (a feed-line mode barely coupled): start next to each pole.
    for (const Complex& p : c.poles) {
      for (const Complex& offset : {Complex(1e-3, 0.0), Complex(0.0, 1e-3), Complex(-1e-3, 0.0),
                                    Complex(0.0, -1e-3), Complex(1e-2, 1e-2)}) {
        if (c.found >= c.count) break;
        searchFrom(p + std::abs(p) * offset);
      }
    }
    if (c.found == c.count) {
      c.status = CompletenessStatus::kRecovered;
      c.message += fmt::format("{} root(s) missing from the fast method were found by search; ",
                               c.recovered);
    } else {
      c.status = CompletenessStatus::kMismatch;
      c.message += fmt::format("argument principle counts {} roots, {} found; ", c.count, c.found);
    }
  }
  if (unconfirmed_inside > 0 &&
      (c.status == CompletenessStatus::kComplete || c.status == CompletenessStatus::kRecovered)) {
    // P may be wrong (a pole of the fit that R does not have, or one of R placed too far
    // off): the count proves nothing.
    c.status = CompletenessStatus::kPoleUnconfirmed;
    c.message += fmt::format(
        "{} fitted pole(s) of R(s) in the region could not be confirmed on the exact R, so the "
        "pole count P is uncertain; ",
        unconfirmed_inside);
  }
  out.completeness_seconds = secondsSince(t0);
  for (const Root& r : roots)
    if (r.kind == RootKind::kBand)
      out.max_band_residual = std::max(out.max_band_residual, r.residual);
  sortRoots(roots);
  out.roots = std::move(roots);
  return out;
}

}  // namespace lvstab::pogo
