// lvstab pogo — R(s) of a lumped network from its state space in the fast method's form
// (see state_space_fit.h).
#include "lvstab/pogo/state_space_fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "fast_internal.h"
#include "lvstab/core/balance.h"
#include "lvstab/core/numeric.h"
#include "lvstab/propulsion/state_space.h"
#include "state_space_fit_internal.h"

namespace lvstab::pogo {
namespace {

/// The checks: this many points on the imaginary axis, linear over the shares of the band
/// below (fmin / 2 to 1.5 fmax, the fast method's automatic fitted band), and as many on the
/// line Re s = -kCheckDecayShare x the decay limit over the band (inside the band region,
/// where the fast eigenvalues that matter lie).
constexpr int kCheckPointsPerLine = 24;
constexpr double kCheckFminShare = 0.5;
constexpr double kCheckFmaxShare = 1.5;
constexpr double kCheckDecayShare = 0.5;

/// Least distance of a pole to the axis for the effect of its residue (as
/// impedanceFitFromModel's width): this share of |a|.
constexpr double kMinWidthShare = 1e-6;

/// The eigen-decomposition of the balanced A: poles, C T V and V^-1 T^-1 B.
struct Modal {
  VectorXcd poles;
  MatrixXcd cv;  ///< rows of R x states
  MatrixXcd wb;  ///< states x columns of R
  double rcond = 0.0;
};

Modal modalForm(const propulsion::LumpedStateSpace& ss) {
  Modal m;
  MatrixXd a = ss.A;
  const VectorXd t = balanceInPlace(a);  // a = T^-1 A T
  const Eigen::EigenSolver<MatrixXd> eig(a, true);
  if (eig.info() != Eigen::Success) return m;
  const MatrixXcd& v = eig.eigenvectors();
  const Eigen::PartialPivLU<MatrixXcd> lu(v);
  m.rcond = lu.rcond();
  m.poles = eig.eigenvalues();
  m.cv = (ss.C * t.asDiagonal()).cast<Complex>() * v;
  m.wb = lu.solve((t.cwiseInverse().asDiagonal() * ss.B).cast<Complex>());
  return m;
}

/// Distance from the pole p to the checked stretch of the imaginary axis, s = j omega with
/// omega in [w_lo, w_hi] (its largest effect there is |residue| / this), at least
/// kMinWidthShare |p|.
double distanceToBand(Complex p, double w_lo, double w_hi) {
  const double w = std::abs(p.imag());
  const double along = std::max({0.0, w - w_hi, w_lo - w});
  return std::max(std::hypot(p.real(), along), kMinWidthShare * std::abs(p));
}

/// The eq. 13 form: M_pq = D1, D_pq = D, each eigenvalue with Im >= 0 a pole (a pair's
/// conjugate next to it, Im > 0 first) with its rank-1 residue; a residue whose largest effect
/// on the checked stretch of the axis (kCheckFminShare fmin to kCheckFmaxShare fmax) is below
/// rank_tolerance x the largest gets rank 0. (The fit's poles all lie near its band, where
/// this is its peak on the axis; a lumped line's stiff modes far above the band can have
/// peaks 1e9 times those of the band's modes, which must not make the band's negligible.)
ImpedanceFit impedanceFitOf(const propulsion::LumpedStateSpace& ss, const Modal& m,
                            const Band& band, double rank_tolerance) {
  ImpedanceFit fit;
  fit.M_pq = ss.D1;
  fit.D_pq = ss.D;
  fit.exact_poles = true;
  std::vector<Complex> poles;
  for (Eigen::Index k = 0; k < m.poles.size(); ++k) {
    const Complex p = m.poles(k);
    if (p.imag() < 0.0) continue;
    MatrixXcd residue = m.cv.col(k) * m.wb.row(k);
    if (p.imag() == 0.0) residue = residue.real().cast<Complex>();  // real eigenvector
    poles.push_back(p);
    fit.residues.push_back(residue);
    if (p.imag() > 0.0) {
      poles.push_back(std::conj(p));
      fit.residues.emplace_back(residue.conjugate());
    }
  }
  fit.poles = Eigen::Map<const VectorXcd>(poles.data(), static_cast<Eigen::Index>(poles.size()));
  std::vector<double> peak(poles.size());
  double largest = 0.0;
  const double w_lo = kCheckFminShare * band.omegaMin();
  const double w_hi = kCheckFmaxShare * band.omegaMax();
  for (std::size_t k = 0; k < poles.size(); ++k) {
    peak[k] = fit.residues[k].norm() / distanceToBand(poles[k], w_lo, w_hi);
    largest = std::max(largest, peak[k]);
  }
  for (std::size_t k = 0; k < poles.size(); ++k) {
    const bool kept = peak[k] > rank_tolerance * largest;
    fit.ranks.push_back(kept ? 1 : 0);
    if (!kept) fit.residues[k].setZero();
  }
  return fit;
}

/// max over the check points of ||R_fit - R||_F / ||R||_F (R: the network's own route).
double checkedError(const propulsion::Network& network, const ImpedanceFit& fit, const Band& band,
                    int& points) {
  const ImpedanceFunction evaluate = packedEvaluation(fit);
  const double w0 = kCheckFminShare * band.omegaMin();
  const double w1 = kCheckFmaxShare * band.omegaMax();
  double worst = 0.0;
  points = 0;
  for (const double sigma : {0.0, -kCheckDecayShare * band.decayLimit()}) {
    const double lo = sigma == 0.0 ? w0 : band.omegaMin();
    const double hi = sigma == 0.0 ? w1 : band.omegaMax();
    for (int i = 0; i < kCheckPointsPerLine; ++i) {
      const Complex s(sigma, lo + (hi - lo) * i / (kCheckPointsPerLine - 1));
      const MatrixXcd r = network.velocityImpedance(s);
      const double scale = r.norm();
      const double d = (evaluate(s) - r).norm();
      const double relative = scale > 0.0 ? d / scale : d;
      ++points;
      if (!std::isfinite(relative)) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, relative);
    }
  }
  return worst;
}

}  // namespace

StateSpaceFitResult detail::checkedStateSpaceFit(const propulsion::Network& network,
                                                 const Band& band, ImpedanceFit fit,
                                                 Eigen::Index states, const std::string& why,
                                                 std::chrono::steady_clock::time_point started) {
  StateSpaceFitResult out;
  auto result = std::make_shared<StateSpaceFit>();
  result->fit = std::move(fit);
  result->states = states;
  result->error = checkedError(network, result->fit, band, result->check_points);
  if (!(result->error <= kStateSpaceFitAgreement)) {
    out.message =
        fmt::format("its pole-residue form differs from R(s) by {:.2e} (more than {:.0e}{})",
                    result->error, kStateSpaceFitAgreement, why.empty() ? "" : "; " + why);
    return out;
  }
  result->seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  out.fit = std::move(result);
  return out;
}

StateSpaceFitResult stateSpaceFit(const propulsion::Network& network, const Band& band,
                                  double rank_tolerance) {
  const auto t0 = std::chrono::steady_clock::now();
  StateSpaceFitResult out;
  if (!network.isLumped()) {
    out.message = "the network is not lumped (a distributed line, a delay or a measured element)";
    return out;
  }
  const propulsion::StateSpaceResult ss = propulsion::lumpedStateSpace(network);
  if (ss.status != propulsion::StateSpaceStatus::kOk) {
    out.message = "no state space: " + ss.message;
    return out;
  }
  const Modal m = modalForm(ss.model);
  if (m.poles.size() != ss.model.A.rows()) {
    out.message = "the eigensolver of the state matrix did not converge";
    return out;
  }
  return detail::checkedStateSpaceFit(
      network, band, impedanceFitOf(ss.model, m, band, rank_tolerance), ss.model.A.rows(),
      fmt::format("eigenvector matrix reciprocal condition {:.1e}", m.rcond), t0);
}

std::string useStateSpaceFit(const propulsion::Network& network, PogoOptions& options) {
  if (network.singleSystem() != nullptr) return "the single-system shorthand keeps the fit";
  if (options.fast.fit_order != 0) return "an explicit fit order asks for the fit";
  StateSpaceFitResult r = stateSpaceFit(network, options.band, options.fast.rank_tolerance);
  if (!r.fit) return r.message;
  options.fast.state_space = std::move(r.fit);
  return {};
}

}  // namespace lvstab::pogo
