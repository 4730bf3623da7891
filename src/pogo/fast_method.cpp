// lvstab pogo — the fast method of seed 000 (eqs 13–28); see fast_method.h, docs/pogo.md.
#include "lvstab/pogo/fast_method.h"

#include "lvstab/core/balance.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/SVD>

#include "fast_internal.h"
#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "lvstab/fit/order_selection.h"
#include "lvstab/fit/sampled_fit.h"
#include "lvstab/fit/vector_fit.h"
#include "lvstab/pogo/state_space_fit.h"

namespace lvstab::pogo {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void FastOptions::validate() const {
  if (fit_order < 0 || fit_order > 200) {
    throw InputError(fmt::format(
        "pogo option fit_order: expected 0 (automatic) or an order in [1, 200], found {}",
        fit_order));
  }
  if (max_fit_order < 2 || max_fit_order > 200) {
    throw InputError(fmt::format(
        "pogo option max_fit_order: expected an order in [2, 200], found {}", max_fit_order));
  }
  if (!(fit_tolerance > 0.0 && fit_tolerance < 1.0)) {
    throw InputError(fmt::format(
        "pogo option fit_tolerance: expected a relative error in (0, 1), found {}", fit_tolerance));
  }
  if (!std::isfinite(fit_fmin_hz) || !std::isfinite(fit_fmax_hz) || fit_fmin_hz < 0.0 ||
      fit_fmax_hz < 0.0 || (fit_fmax_hz > 0.0 && fit_fmax_hz <= fit_fmin_hz)) {
    throw InputError(fmt::format(
        "pogo option fit_fmin/fit_fmax: expected 0 (automatic) or 0 <= fit_fmin < fit_fmax Hz, "
        "found {} and {}",
        fit_fmin_hz, fit_fmax_hz));
  }
  if (fit_samples < 20 || fit_samples > 100000) {
    throw InputError(fmt::format(
        "pogo option fit_samples: expected an integer in [20, 100000], found {}", fit_samples));
  }
  if (max_fit_samples < fit_samples || max_fit_samples > 100000) {
    throw InputError(fmt::format(
        "pogo option max_fit_samples: expected an integer in [fit_samples = {}, 100000], found {}",
        fit_samples, max_fit_samples));
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    throw InputError(fmt::format("pogo option rank_tolerance: expected a value in (0, 1), found {}",
                                 rank_tolerance));
  }
}

const char* toString(FastStatus status) {
  switch (status) {
    case FastStatus::kOk:
      return "ok";
    case FastStatus::kFitNotConverged:
      return "fit did not reach its tolerance";
    case FastStatus::kIllConditioned:
      return "ill-conditioned";
    case FastStatus::kEigenFailed:
      return "eigensolver failed";
  }
  return "?";
}

MatrixXcd ImpedanceFit::evaluate(Complex s) const {
  MatrixXcd r = s * M_pq.cast<Complex>() + D_pq.cast<Complex>();
  // One complex division per pole (not one per entry: Eigen divides a matrix by a complex
  // scalar entry by entry).
  for (Eigen::Index k = 0; k < poles.size(); ++k) {
    const Complex w = 1.0 / (s - poles(k));
    r.noalias() += w * residues[static_cast<std::size_t>(k)];
  }
  return r;
}

MatrixXcd ImpedanceFit::derivative(Complex s) const {
  MatrixXcd dr = M_pq.cast<Complex>();
  for (Eigen::Index k = 0; k < poles.size(); ++k) {
    const Complex w = 1.0 / (s - poles(k));
    dr.noalias() -= (w * w) * residues[static_cast<std::size_t>(k)];
  }
  return dr;
}

namespace {

/// Below this |s - a|^2 the reciprocal 1 / (s - a) is a complex division (range-reduced), above
/// it conj(s - a) / |s - a|^2 (no overflow of the square for |s - a| up to 1e150).
constexpr double kDirectReciprocalMinAbs2 = 1e-280;
constexpr double kDirectReciprocalMaxAbs2 = 1e300;

Complex reciprocal(Complex z) {
  const double abs2 = std::norm(z);
  if (abs2 > kDirectReciprocalMinAbs2 && abs2 < kDirectReciprocalMaxAbs2)
    return Complex(z.real() / abs2, -z.imag() / abs2);
  return Complex(1.0, 0.0) / z;
}

/// The fit packed for repeated evaluation: the residues' real and imaginary parts as the
/// columns of one real matrix (entries x terms), so that R(s) - s M_pq - D_pq and R'(s) - M_pq
/// are one real product with the terms' complex weights. A conjugate pair (a, conj a) whose
/// residues are conjugate (c, conj c) is one pair of columns, Re c and Im c:
///   c / (s - a) + conj(c) / (s - conj a) = Re c (w1 + w2) + Im c i (w1 - w2),
/// w1 = 1 / (s - a), w2 = 1 / (s - conj a) (R': w^2 in place of w, negated); any other pole
/// is the columns Re c, Im c with the weights w, i w. The sums are those of
/// ImpedanceFit::evaluate / derivative in another order (round-off apart, the same values).
class PackedFit {
 public:
  explicit PackedFit(const ImpedanceFit& fit)
      : rows_(fit.M_pq.rows()),
        cols_(fit.M_pq.cols()),
        m_(Eigen::Map<const VectorXd>(fit.M_pq.data(), fit.M_pq.size())),
        d_(Eigen::Map<const VectorXd>(fit.D_pq.data(), fit.D_pq.size())) {
    const Eigen::Index entries = rows_ * cols_;
    std::vector<Eigen::Index> kept;
    for (Eigen::Index k = 0; k < fit.poles.size(); ++k) {
      if (fit.residues[static_cast<std::size_t>(k)].cwiseAbs().maxCoeff() > 0.0) kept.push_back(k);
    }
    parts_.resize(entries, 2 * static_cast<Eigen::Index>(kept.size()));
    Eigen::Index column = 0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      const Eigen::Index k = kept[i];
      const MatrixXcd& c = fit.residues[static_cast<std::size_t>(k)];
      const Eigen::Map<const VectorXcd> flat(c.data(), entries);
      parts_.col(column) = flat.real();
      parts_.col(column + 1) = flat.imag();
      column += 2;
      const bool paired = i + 1 < kept.size() && kept[i + 1] == k + 1 &&
                          fit.poles(k).imag() != 0.0 &&
                          fit.poles(k + 1) == std::conj(fit.poles(k)) &&
                          fit.residues[static_cast<std::size_t>(k + 1)] == c.conjugate();
      terms_.push_back(Term{fit.poles(k), paired});
      if (paired) ++i;
    }
    parts_.conservativeResize(entries, column);  // a pair has two columns, not four
  }

  [[nodiscard]] MatrixXcd evaluate(Complex s) const {
    const VectorXcd base = s * m_ + d_;
    return combine(base, weights(s, false));
  }
  [[nodiscard]] MatrixXcd derivative(Complex s) const {
    const VectorXcd base = m_.cast<Complex>();
    return combine(base, weights(s, true));
  }

 private:
  struct Term {
    Complex pole;
    bool pair;  ///< with its conjugate (conjugate residue)
  };

  /// The weights (terms' columns x {Re, Im}): w (R) or -w^2 (R') per column.
  [[nodiscard]] MatrixXd weights(Complex s, bool derivative) const {
    MatrixXd out(parts_.cols(), 2);
    Eigen::Index column = 0;
    for (const Term& t : terms_) {
      Complex w1 = reciprocal(s - t.pole);
      Complex w2 = t.pair ? reciprocal(s - std::conj(t.pole)) : Complex(0.0, 0.0);
      if (derivative) {
        w1 = -w1 * w1;
        w2 = -w2 * w2;
      }
      const Complex on_real = w1 + w2;
      const Complex on_imag = t.pair ? Complex(0.0, 1.0) * (w1 - w2) : Complex(0.0, 1.0) * w1;
      out(column, 0) = on_real.real();
      out(column, 1) = on_real.imag();
      out(column + 1, 0) = on_imag.real();
      out(column + 1, 1) = on_imag.imag();
      column += 2;
    }
    return out;
  }

  [[nodiscard]] MatrixXcd combine(const VectorXcd& base, const MatrixXd& weights) const {
    const MatrixXd product = parts_ * weights;
    MatrixXcd r(rows_, cols_);
    Eigen::Map<VectorXcd> flat(r.data(), rows_ * cols_);
    flat.real() = base.real() + product.col(0);
    flat.imag() = base.imag() + product.col(1);
    return r;
  }

  Eigen::Index rows_;
  Eigen::Index cols_;
  VectorXd m_;  ///< M_pq, column-major
  VectorXd d_;  ///< D_pq
  MatrixXd parts_;
  std::vector<Term> terms_;
};

}  // namespace

ImpedanceFunction packedEvaluation(const ImpedanceFit& fit) {
  const auto shared = std::make_shared<const PackedFit>(fit);
  return [shared](Complex s) { return shared->evaluate(s); };
}

CoupledProblem fittedProblem(const CoupledProblem& problem, const ImpedanceFit& fit) {
  const auto shared = std::make_shared<const PackedFit>(fit);
  return problem.withImpedance([shared](Complex s) { return shared->evaluate(s); },
                               [shared](Complex s) { return shared->derivative(s); });
}

CoupledProblem withFittedNewtonDerivative(const CoupledProblem& problem, const ImpedanceFit& fit) {
  const auto shared = std::make_shared<const PackedFit>(fit);
  return problem.withNewtonDerivative([shared](Complex s) { return shared->derivative(s); });
}

ImpedanceFit impedanceFitFromModel(const fit::RationalModel& h, double rank_tolerance) {
  if (h.rows < 1 || h.cols < 1) {
    throw InputError(fmt::format(
        "pogo: the fit of R(s)/s must have rows and columns, found {} x {}", h.rows, h.cols));
  }
  if (h.E.size() > 0 && h.E.cwiseAbs().maxCoeff() > 0.0) {
    throw InputError("pogo: the fit of R(s)/s must not have an E term (R would grow like s^2)");
  }
  ImpedanceFit out;
  out.M_pq = h.D.size() > 0 ? h.D : MatrixXd::Zero(h.rows, h.cols);
  MatrixXcd sum = MatrixXcd::Zero(h.rows, h.cols);
  out.poles = h.poles;
  // Peak size of each pole's term on the imaginary axis, |chat| / |Re a|: singular values
  // below rank_tolerance x the largest peak are dropped (a pole whose residue is negligible
  // gets rank 0 and no auxiliary variable).
  std::vector<MatrixXcd> chats;
  double peak = 0.0;
  for (Eigen::Index k = 0; k < h.poles.size(); ++k) {
    const MatrixXcd& c = h.residues[static_cast<std::size_t>(k)];
    sum += c;
    chats.emplace_back(h.poles(k) * c);  // s c/(s-a) = c + a c/(s-a)
    const double width = std::max(std::abs(h.poles(k).real()), 1e-6 * std::abs(h.poles(k)));
    peak = std::max(peak, chats.back().norm() / width);
  }
  for (Eigen::Index k = 0; k < h.poles.size(); ++k) {
    const MatrixXcd& chat = chats[static_cast<std::size_t>(k)];
    const double width = std::max(std::abs(h.poles(k).real()), 1e-6 * std::abs(h.poles(k)));
    const Eigen::JacobiSVD<MatrixXcd> svd(chat, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const VectorXd& sv = svd.singularValues();
    int rank = 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i)
      if (sv(i) > rank_tolerance * sv(0) && sv(i) / width > rank_tolerance * peak) ++rank;
    const MatrixXcd truncated = svd.matrixU().leftCols(rank) *
                                sv.head(rank).cast<Complex>().asDiagonal() *
                                svd.matrixV().leftCols(rank).adjoint();
    out.residues.push_back(truncated);
    out.ranks.push_back(rank);
  }
  out.D_pq = sum.real();
  return out;
}

AugmentedSystem buildAugmentedSystem(const CoupledProblem& problem, const ImpedanceFit& fit) {
  const Eigen::Index n = problem.size();
  Eigen::Index r_total = 0;
  Eigen::Index spurious = 0;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k) {
    const int r = fit.ranks[static_cast<std::size_t>(k)];
    if (fit.poles(k).imag() == 0.0) {
      r_total += r;
      spurious += r;
    } else if (fit.poles(k).imag() > 0.0) {
      r_total += r;
    }
  }
  if (fit.M_pq.rows() != problem.dofs().rows() || fit.M_pq.cols() != problem.dofs().cols()) {
    throw InputError(fmt::format(
        "pogo: the fit of R is {} x {}, but the coupling DOFs have {} force rows and {} velocity "
        "columns",
        fit.M_pq.rows(), fit.M_pq.cols(), problem.dofs().rows(), problem.dofs().cols()));
  }
  const MatrixXd lsp = problem.dofs().forceSelection(n);     // L_sp, n x rows
  const MatrixXd lqs = problem.dofs().velocitySelection(n);  // L_qs, cols x n

  AugmentedSystem a;
  a.structure_dofs = n;
  a.auxiliary_dofs = r_total;
  a.spurious_zero_roots = spurious;
  const Eigen::Index m = n + r_total;
  a.M_c = MatrixXd::Zero(m, m);
  a.C_c = MatrixXd::Zero(m, m);
  a.K_c = MatrixXd::Zero(m, m);
  // Structure rows (eq. 25): M_ss = M - L_sp M_pq L_qs, C - L_sp C_pq L_qs, K.
  a.M_c.topLeftCorner(n, n) = problem.mass() - lsp * fit.M_pq * lqs;
  MatrixXd c_pq = fit.D_pq;
  a.K_c.topLeftCorner(n, n) = problem.stiffness();
  Eigen::Index offset = n;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k) {
    const Complex pole = fit.poles(k);
    if (pole.imag() < 0.0) continue;  // the conjugate of the previous pole
    const int r = fit.ranks[static_cast<std::size_t>(k)];
    if (r == 0) continue;
    const MatrixXcd& chat = fit.residues[static_cast<std::size_t>(k)];
    const Eigen::JacobiSVD<MatrixXcd> svd(chat, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const MatrixXcd u = svd.matrixU().leftCols(r) *
                        svd.singularValues().head(r).cast<Complex>().asDiagonal();  // U S
    const MatrixXcd v = svd.matrixV().leftCols(r);
    if (pole.imag() == 0.0) {
      // Real pole: s^2 w - a s w - s V^T x_q = 0, force s U w (real SVD of chat).
      const Eigen::JacobiSVD<MatrixXd> rsvd(chat.real(), Eigen::ComputeThinU | Eigen::ComputeThinV);
      const MatrixXd ur = rsvd.matrixU().leftCols(r) * rsvd.singularValues().head(r).asDiagonal();
      const MatrixXd vr = rsvd.matrixV().leftCols(r);
      a.C_c.block(0, offset, n, r) = -lsp * ur;
      a.M_c.block(offset, offset, r, r).setIdentity();
      a.C_c.block(offset, offset, r, r) = -pole.real() * MatrixXd::Identity(r, r);
      a.C_c.block(offset, 0, r, n) = -vr.transpose() * lqs;
    } else {
      const double alpha = pole.real();
      const double beta = pole.imag();
      const MatrixXd ur = u.real();
      const MatrixXd ui = u.imag();
      const MatrixXd vr = v.real();
      const MatrixXd vi = v.imag();
      a.M_c.block(0, offset, n, r) = -lsp * ((2.0 / beta) * ui);
      a.C_c.block(0, offset, n, r) = -lsp * (2.0 * ur - (2.0 * alpha / beta) * ui);
      c_pq += -(2.0 / beta) * ui * vr.transpose();
      a.M_c.block(offset, offset, r, r).setIdentity();
      a.C_c.block(offset, offset, r, r) = -2.0 * alpha * MatrixXd::Identity(r, r);
      a.K_c.block(offset, offset, r, r) = std::norm(pole) * MatrixXd::Identity(r, r);
      a.C_c.block(offset, 0, r, n) = -vr.transpose() * lqs;
      a.K_c.block(offset, 0, r, n) = (alpha * vr.transpose() - beta * vi.transpose()) * lqs;
    }
    offset += r;
  }
  a.C_c.topLeftCorner(n, n) = problem.damping() - lsp * c_pq * lqs;
  return a;
}

FastResult solveWithFit(const CoupledProblem& problem, const ImpedanceFit& fit, double omega_ref) {
  const auto t0 = std::chrono::steady_clock::now();
  FastResult out;
  out.fit = fit;
  const AugmentedSystem a = buildAugmentedSystem(problem, fit);
  const Eigen::Index n = problem.size();
  const Eigen::Index m = a.M_c.rows();
  out.augmented_dofs = m;
  // DOF scaling (structure by 1/sqrt(M_ii)) and time scaling s = omega_ref z.
  VectorXd d = VectorXd::Ones(m);
  d.head(n) = problem.dofScale();
  const MatrixXd mh = d.asDiagonal() * a.M_c * d.asDiagonal();
  const MatrixXd ch = d.asDiagonal() * a.C_c * d.asDiagonal() / omega_ref;
  const MatrixXd kh = d.asDiagonal() * a.K_c * d.asDiagonal() / (omega_ref * omega_ref);
  // M_c = [[M_ss, M_sa], [0, I]] (eq. 25): nonsingular exactly when M_ss is. The condition is
  // M_ss's own (scaled); the whole M_c's would also measure the augmentation's coupling block
  // M_sa = -L_sp (2 / beta) Im(U S) (residues over Im p, the auxiliary states unscaled) against
  // the identity block, which no solve with M_c amplifies: the solve is
  // M_ss^-1 (y_s - M_sa y_a) below the identity block.
  const Eigen::PartialPivLU<MatrixXd> lu(mh);
  const double rcond = Eigen::PartialPivLU<MatrixXd>(mh.topLeftCorner(n, n)).rcond();
  if (!(rcond > 1e-13)) {
    out.status = FastStatus::kIllConditioned;
    out.message = fmt::format(
        "the effective mass M_ss = M - L_sp M_pq L_qs is singular (reciprocal condition {:.2e})",
        rcond);
    out.eigen_seconds = secondsSince(t0);
    return out;
  }
  // First-order companion form of eqs 27–28: z' = [[0, I], [-M^-1 K, -M^-1 C]] z.
  MatrixXd comp = MatrixXd::Zero(2 * m, 2 * m);
  comp.topRightCorner(m, m).setIdentity();
  comp.bottomLeftCorner(m, m) = -lu.solve(kh);
  comp.bottomRightCorner(m, m) = -lu.solve(ch);
  (void)balanceInPlace(comp);
  const Eigen::EigenSolver<MatrixXd> eig(comp, false);
  if (eig.info() != Eigen::Success) {
    out.status = FastStatus::kEigenFailed;
    out.message = "the QR algorithm did not converge";
    out.eigen_seconds = secondsSince(t0);
    return out;
  }
  std::vector<Complex> values;
  values.reserve(static_cast<std::size_t>(2 * m));
  for (Eigen::Index k = 0; k < 2 * m; ++k) values.push_back(omega_ref * eig.eigenvalues()(k));
  // Remove the spurious s = 0 roots of the real-pole auxiliaries (by count, smallest |s|).
  std::sort(values.begin(), values.end(),
            [](Complex x, Complex y) { return std::abs(x) < std::abs(y); });
  values.erase(values.begin(), values.begin() + a.spurious_zero_roots);
  out.eigenvalues = std::move(values);
  out.eigen_seconds = secondsSince(t0);
  return out;
}

namespace {

/// H(j 2 pi f) = R(j 2 pi f)/(j 2 pi f) at n frequencies linear over [f0, f1] (Hz).
fit::FrequencyResponse sampleOverS(const CoupledProblem& problem, double f0, double f1, int n) {
  fit::BandSampling sampling;
  sampling.fmin_hz = f0;
  sampling.fmax_hz = f1;
  sampling.spacing = fit::FrequencySpacing::kLinear;
  sampling.min_samples = n;
  sampling.max_samples = std::max(n, sampling.max_samples);
  const fit::MatrixFunction over_s = [&problem](Complex s) -> MatrixXcd {
    return problem.impedance(s) / s;
  };
  return fit::sampleFunction(over_s, sampling);
}

/// max over entries of ||h_fit,e - h_e|| / ||h_e|| at the samples of `data`.
double worstEntryError(const fit::RationalModel& model, const fit::FrequencyResponse& data) {
  const MatrixXcd diff = fit::evaluateAtSamples(model, data.s) - data.samples;
  const double overall = data.samples.norm() / std::sqrt(static_cast<double>(data.entryCount()));
  double worst = 0.0;
  for (Eigen::Index e = 0; e < diff.cols(); ++e) {
    const double norm = data.samples.col(e).norm();
    worst = std::max(worst, diff.col(e).norm() / (norm > 0.0 ? norm : overall));
  }
  return worst;
}

// The fit of solveFast (seed 000, step 1): its settings and thresholds.

/// The fitted band when fit_fmin/fit_fmax are 0 (automatic): these fractions of the band's ends.
constexpr double kAutoFitFminShare = 0.5;
constexpr double kAutoFitFmaxShare = 1.5;
/// An entry whose RMS is below this share of the overall RMS is scaled by the overall RMS.
constexpr double kNegligibleEntryRmsShare = 1e-300;
/// A fit of the search that stopped improving by 0.1 % per iteration is done: the search
/// then adds a pair (the error is always measured on the final model, so a loose stop
/// costs at most a larger order, never a wrong error).
constexpr double kFitErrorChangeTolerance = 1e-3;
/// One relocation per order on the way up (the poles only start the next order); the fit
/// that meets the target is then continued to convergence. On the distributed example this
/// takes the search from 35 to 7 iterations (14 -> 22 poles) at the same final error.
constexpr int kGrowthIterations = 1;
/// Given poles (a sweep's previous time, a dispersion's nominal): one relocation, kept when it
/// meets the target (a dispersion sample of the default example: 1.2e-2 before, 5e-10 after;
/// continuing it to convergence doubled the fit's cost for no error that matters).
constexpr int kGivenPolesIterations = 1;
/// The starting order: one pair per resonance peak plus what the peaks do not show: two real
/// poles (H = R/s has one at s = 0 when R(0) != 0) and three pairs (heavily damped propulsion
/// modes, poles beyond each end of the fitted band); at least this minimum.
constexpr int kPolesBesidesPeaks = 8;
constexpr int kMinInitialOrder = 2;

struct FitBand {
  double lo_hz = 0.0;
  double hi_hz = 0.0;
};

FitBand fitBand(const Band& band, const FastOptions& options) {
  return FitBand{
      options.fit_fmin_hz > 0.0 ? options.fit_fmin_hz : kAutoFitFminShare * band.fmin_hz,
      options.fit_fmax_hz > 0.0 ? options.fit_fmax_hz : kAutoFitFmaxShare * band.fmax_hz};
}

/// Each entry's RMS over the samples. Scaled to unit RMS, the unweighted least squares weighs
/// every entry by 1/||h_e|| (entries of R differ by orders of magnitude), and keeps the fit's
/// fast path (one factorization of the basis per iteration for all entries). The scale is
/// fixed from the first grid.
VectorXd entryScale(const fit::FrequencyResponse& data) {
  const Eigen::Index entries = data.samples.cols();
  VectorXd entry_scale = VectorXd::Ones(entries);
  const double sample_count = static_cast<double>(data.samples.rows());
  const double overall_rms = data.samples.norm() / std::sqrt(sample_count * entries);
  for (Eigen::Index e = 0; e < entries; ++e) {
    const double rms = data.samples.col(e).norm() / std::sqrt(sample_count);
    entry_scale(e) = rms > kNegligibleEntryRmsShare * overall_rms ? rms : overall_rms;
  }
  return entry_scale;
}

void scaleEntries(const VectorXd& entry_scale, fit::FrequencyResponse& d) {
  for (Eigen::Index e = 0; e < entry_scale.size(); ++e) d.samples.col(e) /= entry_scale(e);
}

/// Undoes the entry scaling (entry e is (e / cols, e % cols), see frequency_response.h).
void unscaleEntries(const VectorXd& entry_scale, fit::RationalModel& model) {
  for (Eigen::Index e = 0; e < entry_scale.size(); ++e) {
    const Eigen::Index i = e / model.cols;
    const Eigen::Index j = e % model.cols;
    for (MatrixXcd& c : model.residues) c(i, j) *= entry_scale(e);
    if (model.D.size() > 0) model.D(i, j) *= entry_scale(e);
    if (model.E.size() > 0) model.E(i, j) *= entry_scale(e);
  }
}

/// Starting order from the response: one pair per resonance peak of the (entry-scaled)
/// ||H(j omega)|| and kPolesBesidesPeaks; the search adds pairs from there.
int initialOrderFromPeaks(const fit::FrequencyResponse& data, int max_order) {
  const VectorXd level = data.samples.rowwise().norm();
  int peaks = 0;
  for (Eigen::Index k = 1; k + 1 < level.size(); ++k)
    if (level(k) > level(k - 1) && level(k) >= level(k + 1)) ++peaks;
  return std::clamp(2 * peaks + kPolesBesidesPeaks, kMinInitialOrder, max_order);
}

/// The order search for the worst entry's relative RMS error. No pruning: a pole the fit does
/// not need has a negligible residue, which impedanceFitFromModel truncates to rank 0 (no
/// auxiliary variable, no root), so the pruning fits (one removal that succeeds on a
/// negligible pole, one that fails) would cost 15-20 % of the fit iterations and change no
/// root. Given initial poles replace the order from the peaks.
fit::OrderSelectionOptions selectionOptions(const FastOptions& options,
                                            const fit::FrequencyResponse& data) {
  fit::OrderSelectionOptions selection;
  selection.target_relative_rms_error = options.fit_tolerance;
  selection.measure = fit::ErrorMeasure::kWorstEntryRelativeRms;
  selection.max_order = options.max_fit_order;
  selection.fit.asymptote = fit::Asymptote::kD;
  selection.fit.error_change_tolerance = kFitErrorChangeTolerance;
  selection.prune = false;
  selection.growth_iterations = kGrowthIterations;
  selection.given_poles_iterations = kGivenPolesIterations;
  selection.given_poles_residues_first = options.initial_poles_residues_first;
  selection.initial_order = initialOrderFromPeaks(data, selection.max_order);
  const auto given_order = static_cast<int>(options.initial_poles.size());
  if (given_order >= 1 && given_order <= selection.max_order) {
    selection.fit.initial_poles = options.initial_poles;
    selection.initial_order = given_order;
  }
  return selection;
}

/// What the fit loop found.
struct FitOutcome {
  fit::VectorFitResult fitted;
  std::string order_reason;
  double worst_entry_error = 0.0;
  int samples = 0;
  int refits = 0;
  int total_iterations = 0;
};

/// One fit of `data`: at the given order, or with the order search.
void fitSamples(const fit::FrequencyResponse& data, const fit::OrderSelectionOptions& selection,
                const FastOptions& options, FitOutcome& outcome) {
  if (options.fit_order > 0) {
    fit::VectorFitOptions vf = selection.fit;
    vf.order = options.fit_order;
    outcome.fitted = fit::vectorFit(data, vf);
    outcome.total_iterations += outcome.fitted.summary.iterations;
  } else {
    const fit::OrderSelectionResult chosen = fit::selectOrder(data, selection);
    outcome.fitted = chosen.fit;
    outcome.order_reason = chosen.reason;
    for (const fit::OrderSelectionStep& trial : chosen.steps)
      outcome.total_iterations += trial.iterations;
  }
}

/// The worst entry error on the fitted samples (the fit's summary has them already; none when
/// the fitted model is not finite) and on the midpoints `check`.
double checkedError(const fit::VectorFitResult& fitted, const fit::FrequencyResponse& check) {
  const VectorXd& fitted_errors = fitted.summary.entry_relative_rms_error;
  return fitted_errors.size() > 0
             ? std::max(fitted_errors.maxCoeff(), worstEntryError(fitted.model, check))
             : std::numeric_limits<double>::infinity();
}

/// The doubled grid: the samples and the midpoints, both already evaluated (and scaled),
/// interleaved.
fit::FrequencyResponse interleaved(const fit::FrequencyResponse& data,
                                   const fit::FrequencyResponse& check, int doubled) {
  fit::FrequencyResponse merged;
  merged.rows = data.rows;
  merged.cols = data.cols;
  merged.s.resize(doubled);
  merged.samples.resize(doubled, data.samples.cols());
  for (Eigen::Index k = 0; k < doubled; ++k) {
    const fit::FrequencyResponse& from = k % 2 == 0 ? data : check;
    merged.s(k) = from.s(k / 2);
    merged.samples.row(k) = from.samples.row(k / 2);
  }
  return merged;
}

/// The search restarts from the poles found (when they fit under the maximum order).
void restartFrom(const fit::RationalModel& model, fit::OrderSelectionOptions& selection) {
  selection.fit.initial_poles = model.poles;
  selection.initial_order = std::min(static_cast<int>(model.poles.size()), selection.max_order);
  if (selection.fit.initial_poles.size() != selection.initial_order)
    selection.fit.initial_poles.resize(0);
}

/// Step 1 (eqs 13-14): sample H(s) = R(s)/s on the imaginary axis and fit it with the fit
/// module (relaxed vector fitting, order chosen for the worst entry's relative RMS error).
/// The fit starts from fit_samples samples, linear in frequency, and is checked at the
/// midpoints between them, which it has not seen. When the check misses the tolerance
/// (a response the grid under-resolves), the grid is doubled (the samples plus the
/// midpoints) and the search restarts from the poles found, up to max_fit_samples.
FitOutcome fitImpedanceOverS(const CoupledProblem& problem, const FitBand& band,
                             const FastOptions& options) {
  FitOutcome outcome;
  outcome.samples = options.fit_samples;
  fit::FrequencyResponse data = sampleOverS(problem, band.lo_hz, band.hi_hz, outcome.samples);
  const VectorXd entry_scale = entryScale(data);
  scaleEntries(entry_scale, data);
  fit::OrderSelectionOptions selection = selectionOptions(options, data);
  for (;;) {
    fitSamples(data, selection, options, outcome);
    const double step = (band.hi_hz - band.lo_hz) / (outcome.samples - 1);
    fit::FrequencyResponse check =
        sampleOverS(problem, band.lo_hz + 0.5 * step, band.hi_hz - 0.5 * step, outcome.samples - 1);
    scaleEntries(entry_scale, check);
    outcome.worst_entry_error = checkedError(outcome.fitted, check);
    const int doubled = 2 * outcome.samples - 1;
    if (options.fit_order > 0 || outcome.worst_entry_error <= options.fit_tolerance ||
        doubled > options.max_fit_samples)
      break;
    data = interleaved(data, check, doubled);
    outcome.samples = doubled;
    restartFrom(outcome.fitted.model, selection);
    ++outcome.refits;
  }
  unscaleEntries(entry_scale, outcome.fitted.model);
  return outcome;
}

/// The fit's numbers in the result, and kFitNotConverged when a searched fit missed the
/// tolerance.
void recordFit(const FitOutcome& fitted, const FastOptions& options, double fit_seconds,
               FastResult& out) {
  out.fit_order = static_cast<int>(fitted.fitted.model.order());
  out.fit_error = fitted.worst_entry_error;
  out.fit_iterations = fitted.fitted.summary.iterations;
  out.fit_total_iterations = fitted.total_iterations;
  out.fit_samples = fitted.samples;
  out.fit_refits = fitted.refits;
  out.fit_seconds = fit_seconds;
  if (out.status == FastStatus::kOk && options.fit_order == 0 &&
      !(fitted.worst_entry_error <= options.fit_tolerance)) {
    out.status = FastStatus::kFitNotConverged;
    out.message = fmt::format(
        "fit error {:.2e} (fitted samples and their midpoints) above tolerance {:.2e} with up "
        "to {} samples and order {} ({})",
        fitted.worst_entry_error, options.fit_tolerance, fitted.samples, options.max_fit_order,
        fitted.order_reason);
  }
}

/// Steps 2-4 with R(s) from the network's state space (state_space_fit.h) instead of step 1.
FastResult solveWithStateSpace(const CoupledProblem& problem, const Band& band,
                               const StateSpaceFit& state_space) {
  FastResult out = solveWithFit(problem, state_space.fit, band.omegaMax());
  out.from_state_space = true;
  out.fit_order = static_cast<int>(state_space.fit.poles.size());
  out.fit_error = state_space.error;
  out.fit_samples = state_space.check_points;
  out.fit_seconds = state_space.seconds;
  return out;
}

}  // namespace

FastResult solveFast(const CoupledProblem& problem, const Band& band, const FastOptions& options) {
  band.validate();
  options.validate();
  if (options.continued) {
    FastResult out = *options.continued;
    out.continued = true;
    out.fit_iterations = 0;
    out.fit_total_iterations = 0;
    out.fit_refits = 0;
    out.fit_seconds = 0.0;
    out.eigen_seconds = 0.0;
    return out;
  }
  if (options.state_space && options.fit_order == 0)
    return solveWithStateSpace(problem, band, *options.state_space);
  const auto t0 = std::chrono::steady_clock::now();
  const FitOutcome fitted = fitImpedanceOverS(problem, fitBand(band, options), options);
  const ImpedanceFit fit = impedanceFitFromModel(fitted.fitted.model, options.rank_tolerance);
  const double fit_seconds = secondsSince(t0);
  FastResult out = solveWithFit(problem, fit, band.omegaMax());
  recordFit(fitted, options, fit_seconds, out);
  return out;
}

std::string FastResult::briefReport() const {
  return fmt::format(
      "fast: {} ({}), fit order {}, fit error {:.2e}, {} coupled DOFs, {} eigenvalues",
      toString(status), message.empty() ? "-" : message, fit_order, fit_error, augmented_dofs,
      eigenvalues.size());
}

}  // namespace lvstab::pogo
