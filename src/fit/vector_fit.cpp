#include "lvstab/fit/vector_fit.h"

#include "lvstab/core/balance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Householder>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "src_fit_detail.h"

namespace lvstab::fit {

namespace {

/// Gustavsen (2006): when the relaxed sigma constant |d~| falls below this, the step is
/// redone with d~ fixed to +/- this value.
constexpr double kSigmaConstantFloor = 1e-8;

/// Changes of the relative RMS error below this are rounding (an exact fit whose
/// surplus poles keep wandering is converged).
constexpr double kErrorChangeFloor = 64.0 * std::numeric_limits<double>::epsilon();

/// Below this condition number of the column-scaled basis, its orthonormal factor is
/// formed by a triangular solve (orthogonal to ~1e-12); above, from the reflectors.
constexpr double kTriangularQ1Condition = 1e4;

/// Errors below this are rounding: the accuracy-loss test compares against at least it.
constexpr double kAccuracyFloor = 1000.0 * std::numeric_limits<double>::epsilon();

int asymptoteTerms(Asymptote asymptote) {
  switch (asymptote) {
    case Asymptote::kNone:
      return 0;
    case Asymptote::kD:
      return 1;
    case Asymptote::kDE:
      return 2;
  }
  return 0;
}

const char* asymptoteName(Asymptote asymptote) {
  switch (asymptote) {
    case Asymptote::kNone:
      return "none";
    case Asymptote::kD:
      return "D";
    case Asymptote::kDE:
      return "D + sE";
  }
  return "?";
}

/// True when pole n is the first of a conjugate pair (layout of RationalModel).
bool isPairStart(const VectorXcd& poles, Eigen::Index n) { return poles[n].imag() > 0.0; }

/// Sorts poles into the RationalModel layout: real poles and pairs (Im > 0 first) ordered
/// by Im, then |Re|. `eigenvalues` holds every pole; the Im < 0 ones are dropped and
/// regenerated as exact conjugates of their partners.
VectorXcd arrangePoles(const VectorXcd& eigenvalues, bool flip_unstable) {
  std::vector<Complex> units;
  Eigen::Index count = 0;
  for (Eigen::Index n = 0; n < eigenvalues.size(); ++n) {
    Complex a = eigenvalues[n];
    if (a.imag() < 0.0) continue;
    if (flip_unstable && a.real() > 0.0) a = Complex(-a.real(), a.imag());
    units.push_back(a);
    count += a.imag() > 0.0 ? 2 : 1;
  }
  if (count != eigenvalues.size()) {
    throw InternalError("vector fitting: the relocated poles are not closed under conjugation");
  }
  std::sort(units.begin(), units.end(), [](const Complex& x, const Complex& y) {
    if (x.imag() != y.imag()) return x.imag() < y.imag();
    return std::abs(x.real()) < std::abs(y.real());
  });
  VectorXcd poles(eigenvalues.size());
  Eigen::Index n = 0;
  for (const Complex& a : units) {
    poles[n++] = a;
    if (a.imag() > 0.0) poles[n++] = std::conj(a);
  }
  return poles;
}

/// Symmetric nearest-neighbour relative distance between two pole sets.
double poleChange(const VectorXcd& before, const VectorXcd& after) {
  const auto oneWay = [](const VectorXcd& from, const VectorXcd& to, bool relative_to_from) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < from.size(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      Eigen::Index j_best = 0;
      for (Eigen::Index j = 0; j < to.size(); ++j) {
        const double d = std::abs(from[i] - to[j]);
        if (d < nearest) {
          nearest = d;
          j_best = j;
        }
      }
      const double scale = std::abs(relative_to_from ? from[i] : to[j_best]);
      worst = std::max(worst, nearest / (scale > 0.0 ? scale : 1.0));
    }
    return worst;
  };
  return std::max(oneWay(after, before, false), oneWay(before, after, true));
}

/// Below this the 2-norm condition number from the eigenvalues of M^T M is accurate to a few
/// digits; above it the singular values are computed.
constexpr double kGramConditionLimit = 1e6;

/// The condition number of a square matrix from the eigenvalues of M^T M (cheap), when it is
/// below kGramConditionLimit; NaN otherwise (the singular values are needed).
double gramConditionNumber(const MatrixXd& m) {
  if (m.size() == 0) return 1.0;
  const MatrixXd gram = m.transpose() * m;
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(gram, Eigen::EigenvaluesOnly);
  const VectorXd& ev = eig.eigenvalues();
  if (eig.info() == Eigen::Success && ev[0] > 0.0) {
    const double estimate = std::sqrt(ev[ev.size() - 1] / ev[0]);
    if (estimate < kGramConditionLimit) return estimate;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// 2-norm condition number of a square matrix: gramConditionNumber while it is below
/// kGramConditionLimit, otherwise from the singular values.
double conditionNumber(const MatrixXd& m) {
  const double estimate = gramConditionNumber(m);
  if (!std::isnan(estimate)) return estimate;
  const Eigen::JacobiSVD<MatrixXd> svd(m);
  const VectorXd& sv = svd.singularValues();
  const double smallest = sv[sv.size() - 1];
  if (!(smallest > 0.0)) return std::numeric_limits<double>::infinity();
  return sv[0] / smallest;
}

/// m with its columns scaled to unit norm.
MatrixXd columnScaled(const MatrixXd& m) {
  MatrixXd scaled = m;
  for (Eigen::Index j = 0; j < scaled.cols(); ++j) {
    const double norm = scaled.col(j).norm();
    if (norm > 0.0) scaled.col(j) /= norm;
  }
  return scaled;
}

/// Condition number of a square matrix after scaling its columns to unit norm.
double scaledConditionNumber(const MatrixXd& m) { return conditionNumber(columnScaled(m)); }

/// Least squares min ||M x - b|| with column scaling, by SVD; returns the condition number
/// of the column-scaled M.
double solveScaled(const MatrixXd& m, const VectorXd& b, VectorXd& x) {
  VectorXd norms(m.cols());
  MatrixXd scaled = m;
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    norms[j] = m.col(j).norm();
    if (!(norms[j] > 0.0)) norms[j] = 1.0;
    scaled.col(j) /= norms[j];
  }
  const Eigen::ColPivHouseholderQR<MatrixXd> qr(scaled);
  x = qr.solve(b).cwiseQuotient(norms);
  // The singular values of the scaled matrix are those of its R factor.
  const MatrixXd r = qr.matrixR().topRows(m.cols()).triangularView<Eigen::Upper>();
  return conditionNumber(r);
}

/// The large matrices of a Fitter, kept from one fit to the next on the same thread (see
/// fitImpl): a dispersion or a sweep fits the same sizes again and again, and allocating them
/// afresh (up to 2K x entries (N+1) doubles) cost page faults on every fit. Every entry a fit
/// reads is written by that fit first.
struct FitterWorkspace {
  MatrixXcd basis;
  MatrixXd phi, q1, work, projection, block, stacked;
  Eigen::HouseholderQR<MatrixXd> qr_phi, qr_block;

  /// The matrices' memory (the QR objects hold copies of phi and of a block at most).
  [[nodiscard]] std::size_t bytes() const {
    const Eigen::Index reals =
        phi.size() + q1.size() + work.size() + projection.size() + block.size() + stacked.size();
    return sizeof(double) * static_cast<std::size_t>(reals) +
           sizeof(Complex) * static_cast<std::size_t>(basis.size());
  }
};

/// A workspace above this is released after its fit: a one-off large fit (32 entries x 2000
/// samples x 40 poles: ~45 MB) does not keep its memory for the thread's lifetime.
constexpr std::size_t kKeptWorkspaceBytes = std::size_t{8} << 20;

/// Everything one vector-fitting run needs, allocated once (normalized units).
class Fitter {
 public:
  Fitter(const FrequencyResponse& data, const VectorFitOptions& options, double omega_scale,
         FitterWorkspace& workspace)
      : options_(options),
        k_(data.sampleCount()),
        nc_(data.entryCount()),
        n_(options.order),
        offs_(asymptoteTerms(options.asymptote)),
        nb_(n_ + offs_),
        s_(data.s / omega_scale),
        h_(data.samples),
        basis_(workspace.basis),
        phi_(workspace.phi),
        q1_(workspace.q1),
        work_(workspace.work),
        projection_(workspace.projection),
        block_(workspace.block),
        stacked_(workspace.stacked),
        qr_phi_(workspace.qr_phi),
        qr_block_(workspace.qr_block) {
    setUpWeights(data);
    basis_.resize(k_, n_);
    common_ = weights_.cols() == 1;
    stacked_.resize(nc_ * (n_ + 1) + 1, n_ + 1);
    coefficients_.resize(nb_, nc_);
    entry_error2_.resize(nc_);
    if (common_) {
      phi_.resize(2 * k_, nb_);
      q1_.resize(2 * k_, nb_);
      work_.resize(2 * k_, nc_ * (n_ + 1));
      projection_.resize(nb_, work_.cols());
      householder_workspace_.resize(nb_);
    } else {
      block_.resize(2 * k_, nb_ + n_ + 1);
    }
    // Relaxation scale (Gustavsen 2006): sqrt(sum_e ||w_e h_e||^2) / K.
    weighted_norm2_ = 0.0;
    entry_norm2_.resize(nc_);
    for (Eigen::Index e = 0; e < nc_; ++e) {
      entry_norm2_[e] = (weightColumn(e).cast<Complex>().cwiseProduct(h_.col(e))).squaredNorm();
      weighted_norm2_ += entry_norm2_[e];
    }
    // An entry that is zero everywhere is measured against the average entry.
    for (Eigen::Index e = 0; e < nc_; ++e)
      if (!(entry_norm2_[e] > 0.0)) entry_norm2_[e] = weighted_norm2_ / static_cast<double>(nc_);
    relaxation_scale_ = std::sqrt(weighted_norm2_) / static_cast<double>(k_);
  }

  /// Result of one least-squares pass for the current poles.
  struct Pass {
    double relative_error = 0.0;     ///< weighted relative RMS error of the current poles
    double worst_entry_error = 0.0;  ///< max over entries of the same, per entry
    /// Of the residue problem of the current poles; NaN: above kGramConditionLimit, computed
    /// by residueCondition() only for the pass whose residues are returned.
    double residue_condition = 0.0;
  };

  /// Identifies the residues of `poles` (normalized) and, when `relocate`, the sigma
  /// function and the relocated poles.
  Pass identify(const VectorXcd& poles, bool relocate) {
    buildBasis(poles);
    Pass pass;
    if (common_) {
      passCommon(relocate, pass);
    } else {
      passPerEntry(relocate, pass);
    }
    pass.relative_error = std::sqrt(entry_error2_.sum() / weighted_norm2_);
    pass.worst_entry_error = std::sqrt(entry_error2_.cwiseQuotient(entry_norm2_).maxCoeff());
    return pass;
  }

  /// Relocated poles from the last identify(poles, true); fills the iteration record.
  VectorXcd relocate(const VectorXcd& poles, VectorFitIteration& record) {
    const Eigen::Index rows_r22 = nc_ * (n_ + 1);
    VectorXd x;
    double d_sigma = 1.0;
    bool fixed = !options_.relaxed;
    if (options_.relaxed) {
      // Non-triviality: scale * Re sum_k sigma(s_k) = scale * K.
      for (Eigen::Index j = 0; j < n_; ++j) {
        stacked_(rows_r22, j) = relaxation_scale_ * basis_.col(j).real().sum();
      }
      stacked_(rows_r22, n_) = relaxation_scale_ * static_cast<double>(k_);
      VectorXd rhs = VectorXd::Zero(rows_r22 + 1);
      rhs[rows_r22] = relaxation_scale_ * static_cast<double>(k_);
      record.condition_number = solveScaled(stacked_, rhs, x);
      d_sigma = x[n_];
      if (!(std::abs(d_sigma) >= kSigmaConstantFloor)) {
        fixed = true;
        d_sigma = d_sigma < 0.0 ? -kSigmaConstantFloor : kSigmaConstantFloor;
      }
    }
    if (fixed) {
      // sigma's constant fixed: R22 [c~; d~] ~ 0 becomes R22(:, 1:N) c~ ~ -R22(:, N+1) d~.
      const MatrixXd m = stacked_.topRows(rows_r22).leftCols(n_);
      const VectorXd rhs = -stacked_.topRows(rows_r22).col(n_) * d_sigma;
      VectorXd c;
      record.condition_number = solveScaled(m, rhs, c);
      x.resize(n_ + 1);
      x.head(n_) = c;
      x[n_] = d_sigma;
    }
    record.sigma_constant = d_sigma;
    record.sigma_constant_fixed = fixed && options_.relaxed;

    // Zeros of sigma: eigenvalues of A - b c~^T / d~ in the real form of the poles.
    MatrixXd a = MatrixXd::Zero(n_, n_);
    VectorXd b = VectorXd::Zero(n_);
    for (Eigen::Index n = 0; n < n_; ++n) {
      if (isPairStart(poles, n)) {
        const double re = poles[n].real();
        const double im = poles[n].imag();
        a(n, n) = re;
        a(n, n + 1) = im;
        a(n + 1, n) = -im;
        a(n + 1, n + 1) = re;
        b[n] = 2.0;
        ++n;
      } else {
        a(n, n) = poles[n].real();
        b[n] = 1.0;
      }
    }
    MatrixXd z = a;
    z.noalias() -= b * (x.head(n_).transpose() / d_sigma);
    if (!z.allFinite()) return VectorXcd();
    (void)balanceInPlace(z);
    const Eigen::EigenSolver<MatrixXd> eig(z, false);
    if (eig.info() != Eigen::Success) return VectorXcd();
    return arrangePoles(eig.eigenvalues(), options_.enforce_stable_poles);
  }

  /// Relative RMS error, weighted as fitted, of a model whose misfit at the samples is diff
  /// (K x entries): comparable with Pass::relative_error.
  [[nodiscard]] double weightedRelativeError(const MatrixXcd& diff) const {
    double sum = 0.0;
    for (Eigen::Index e = 0; e < nc_; ++e) {
      sum += (weightColumn(e).cast<Complex>().cwiseProduct(diff.col(e))).squaredNorm();
    }
    return std::sqrt(sum / weighted_norm2_);
  }

  /// Every entry has the same weights (one factorization of the basis per pass).
  [[nodiscard]] bool commonWeights() const { return common_; }

  /// The residue condition number of `pass`, the last identify(): the singular values of the
  /// column-scaled R11 when the pass left them out (NaN).
  [[nodiscard]] double residueCondition(const Pass& pass) const {
    if (!std::isnan(pass.residue_condition)) return pass.residue_condition;
    return scaledConditionNumber(
        qr_phi_.matrixQR().topLeftCorner(nb_, nb_).triangularView<Eigen::Upper>());
  }

  /// Residue coefficients (normalized) of the last identify(): nb x entries.
  [[nodiscard]] const MatrixXd& coefficients() const { return coefficients_; }

 private:
  void setUpWeights(const FrequencyResponse& data) {
    switch (options_.weighting) {
      case Weighting::kNone:
        weights_ = MatrixXd::Ones(k_, 1);
        break;
      case Weighting::kUser:
        weights_ = options_.user_weights;
        break;
      case Weighting::kInverseMagnitude: {
        weights_.resize(k_, nc_);
        for (Eigen::Index e = 0; e < nc_; ++e) {
          // A zero sample would get an infinite weight: floor |H| at 1e-8 of the entry's RMS.
          const double rms = data.samples.col(e).norm() / std::sqrt(static_cast<double>(k_));
          const double floor = rms > 0.0 ? 1e-8 * rms : 1.0;
          for (Eigen::Index k = 0; k < k_; ++k) {
            weights_(k, e) = 1.0 / std::max(std::abs(data.samples(k, e)), floor);
          }
        }
        break;
      }
    }
  }

  [[nodiscard]] Eigen::Ref<const VectorXd> weightColumn(Eigen::Index e) const {
    return weights_.col(weights_.cols() == 1 ? 0 : e);
  }

  /// Complex values at s_k of the real-form basis: 1/(s-a) for a real pole;
  /// 1/(s-a) + 1/(s-conj a) and j/(s-a) - j/(s-conj a) for a pair.
  void buildBasis(const VectorXcd& poles) {
    for (Eigen::Index n = 0; n < n_; ++n) {
      if (isPairStart(poles, n)) {
        const Complex a = poles[n];
        for (Eigen::Index k = 0; k < k_; ++k) {
          const Complex u = detail::reciprocal(s_[k] - a);
          const Complex v = detail::reciprocal(s_[k] - std::conj(a));
          const Complex d = u - v;
          basis_(k, n) = u + v;
          basis_(k, n + 1) = Complex(-d.imag(), d.real());
        }
        ++n;
      } else {
        const Complex a = poles[n];
        for (Eigen::Index k = 0; k < k_; ++k) basis_(k, n) = detail::reciprocal(s_[k] - a);
      }
    }
  }

  /// Fills rows [Re; Im] of the weighted basis [phi, 1, s] for weights w.
  template <typename Dest>
  void fillPhi(Dest&& phi, const Eigen::Ref<const VectorXd>& w) const {
    for (Eigen::Index j = 0; j < n_; ++j) {
      for (Eigen::Index k = 0; k < k_; ++k) {
        phi(k, j) = w[k] * basis_(k, j).real();
        phi(k_ + k, j) = w[k] * basis_(k, j).imag();
      }
    }
    if (offs_ >= 1) {
      phi.col(n_).head(k_) = w;
      phi.col(n_).tail(k_).setZero();
    }
    if (offs_ >= 2) {
      phi.col(n_ + 1).head(k_).setZero();
      phi.col(n_ + 1).tail(k_) = w.cwiseProduct(s_.imag());
    }
  }

  /// Fills [Re; Im] of the sigma columns of entry e: -w h_e phi_j (j < N), then -w h_e.
  template <typename Dest>
  void fillSigmaColumns(Eigen::Index e, Dest&& a12, bool with_phi) const {
    const Eigen::Ref<const VectorXd> w = weightColumn(e);
    for (Eigen::Index k = 0; k < k_; ++k) {
      const Complex wh = w[k] * h_(k, e);
      a12(k, n_) = -wh.real();
      a12(k_ + k, n_) = -wh.imag();
    }
    if (!with_phi) return;
    for (Eigen::Index j = 0; j < n_; ++j) {
      for (Eigen::Index k = 0; k < k_; ++k) {
        // -w h phi in real arithmetic (a12 col n_ holds -w h).
        const double hr = a12(k, n_);
        const double hi = a12(k_ + k, n_);
        const double br = basis_(k, j).real();
        const double bi = basis_(k, j).imag();
        a12(k, j) = hr * br - hi * bi;
        a12(k_ + k, j) = hr * bi + hi * br;
      }
    }
  }

  /// Same weights for every entry: factorize [phi, 1, s] once, project every entry's
  /// sigma columns [-w h phi, -w h] on its orthogonal complement with one matrix product,
  /// then QR each entry's projected block (Deschrijver 2008). The projected last column
  /// of each block is minus the residual of the entry's residue fit.
  void passCommon(bool relocate, Pass& pass) {
    fillPhi(phi_, weights_.col(0));
    qr_phi_.compute(phi_);
    for (Eigen::Index e = 0; e < nc_; ++e) {
      fillSigmaColumns(e, work_.middleCols(e * (n_ + 1), n_ + 1), relocate);
    }
    // Orthonormal basis Q1 of the weighted [phi, 1, s]. Q1 = Phi R11^-1 (a triangular
    // solve) is orthonormal to eps * cond(R11 column-scaled) (Skeel); below
    // kTriangularQ1Condition that is cheaper than and as good as forming Q1 from the
    // Householder reflectors, which is done otherwise.
    // The choice needs the condition number only below kTriangularQ1Condition, where the
    // cheap estimate is accurate; its singular values, when it is above, only for the pass
    // whose residues are returned (residueCondition).
    const double r11_condition = gramConditionNumber(
        columnScaled(qr_phi_.matrixQR().topLeftCorner(nb_, nb_).triangularView<Eigen::Upper>()));
    if (r11_condition < kTriangularQ1Condition) {
      q1_ = phi_;
      qr_phi_.matrixQR()
          .topLeftCorner(nb_, nb_)
          .triangularView<Eigen::Upper>()
          .solveInPlace<Eigen::OnTheRight>(q1_);
    } else {
      q1_.setIdentity();
      qr_phi_.householderQ().applyThisOnTheLeft(q1_, householder_workspace_);
    }
    if (relocate) {
      projection_.noalias() = q1_.transpose() * work_;
      work_.noalias() -= q1_ * projection_;
    } else {
      for (Eigen::Index e = 0; e < nc_; ++e) {
        const Eigen::Index col = e * (n_ + 1) + n_;
        projection_.col(col).noalias() = q1_.transpose() * work_.col(col);
        work_.col(col).noalias() -= q1_ * projection_.col(col);
      }
    }
    for (Eigen::Index e = 0; e < nc_; ++e) {
      const Eigen::Index col = e * (n_ + 1) + n_;
      coefficients_.col(e) = -projection_.col(col);
      entry_error2_[e] = work_.col(col).squaredNorm();
    }
    const auto r11 = qr_phi_.matrixQR().topLeftCorner(nb_, nb_).triangularView<Eigen::Upper>();
    r11.solveInPlace(coefficients_);
    pass.residue_condition = r11_condition;
    if (!relocate) return;
    for (Eigen::Index e = 0; e < nc_; ++e) {
      qr_block_.compute(work_.middleCols(e * (n_ + 1), n_ + 1));
      stacked_.middleRows(e * (n_ + 1), n_ + 1) =
          qr_block_.matrixQR().topRows(n_ + 1).triangularView<Eigen::Upper>();
    }
  }

  /// Weights differ per entry: one QR of [w phi, w 1, w s | -w h phi, -w h] per entry.
  /// The last column of R holds Q^T (-w h): its top nb rows give the residues, the rest
  /// the residual of the entry's residue fit.
  void passPerEntry(bool relocate, Pass& pass) {
    pass.residue_condition = 0.0;
    const Eigen::Index last = nb_ + n_;
    for (Eigen::Index e = 0; e < nc_; ++e) {
      fillPhi(block_.leftCols(nb_), weightColumn(e));
      fillSigmaColumns(e, block_.middleCols(nb_, n_ + 1), true);
      qr_block_.compute(block_);
      const MatrixXd& r = qr_block_.matrixQR();
      coefficients_.col(e) = -r.col(last).head(nb_);
      r.topLeftCorner(nb_, nb_).triangularView<Eigen::Upper>().solveInPlace(coefficients_.col(e));
      entry_error2_[e] = r.col(last).segment(nb_, n_ + 1).squaredNorm();
      if (!relocate) {  // only the final residue problem's conditioning is reported
        pass.residue_condition = std::max(
            pass.residue_condition,
            scaledConditionNumber(r.topLeftCorner(nb_, nb_).triangularView<Eigen::Upper>()));
      } else {
        stacked_.middleRows(e * (n_ + 1), n_ + 1) =
            r.block(nb_, nb_, n_ + 1, n_ + 1).triangularView<Eigen::Upper>();
      }
    }
  }

  const VectorFitOptions& options_;
  Eigen::Index k_;
  Eigen::Index nc_;
  Eigen::Index n_;
  Eigen::Index offs_;
  Eigen::Index nb_;
  VectorXcd s_;
  const MatrixXcd& h_;
  MatrixXd weights_;  // K x 1 (common) or K x entries
  bool common_ = true;
  double weighted_norm2_ = 0.0;
  double relaxation_scale_ = 0.0;
  MatrixXcd& basis_;
  MatrixXd& phi_;
  MatrixXd& q1_;
  MatrixXd& work_;
  MatrixXd& projection_;
  MatrixXd& block_;
  MatrixXd& stacked_;
  Eigen::HouseholderQR<MatrixXd>& qr_phi_;
  Eigen::HouseholderQR<MatrixXd>& qr_block_;
  MatrixXd coefficients_;
  VectorXd entry_error2_, entry_norm2_, householder_workspace_;
};

/// Builds the model in physical units from normalized poles and coefficients.
RationalModel buildModel(const FrequencyResponse& data, const VectorXcd& poles,
                         const MatrixXd& coefficients, int offs, double omega_scale) {
  RationalModel model;
  model.rows = data.rows;
  model.cols = data.cols;
  const Eigen::Index n_poles = poles.size();
  model.poles = poles * omega_scale;
  model.residues.assign(static_cast<std::size_t>(n_poles), MatrixXcd::Zero(data.rows, data.cols));
  model.D = MatrixXd::Zero(data.rows, data.cols);
  model.E = MatrixXd::Zero(data.rows, data.cols);
  for (Eigen::Index e = 0; e < data.entryCount(); ++e) {
    const Eigen::Index r = e / data.cols;
    const Eigen::Index c = e % data.cols;
    for (Eigen::Index n = 0; n < n_poles; ++n) {
      if (isPairStart(poles, n)) {
        const Complex residue = Complex(coefficients(n, e), coefficients(n + 1, e)) * omega_scale;
        model.residues[static_cast<std::size_t>(n)](r, c) = residue;
        model.residues[static_cast<std::size_t>(n + 1)](r, c) = std::conj(residue);
        ++n;
      } else {
        model.residues[static_cast<std::size_t>(n)](r, c) = coefficients(n, e) * omega_scale;
      }
    }
    if (offs >= 1) model.D(r, c) = coefficients(n_poles, e);
    if (offs >= 2) model.E(r, c) = coefficients(n_poles + 1, e) / omega_scale;
  }
  return model;
}

bool allFinite(const RationalModel& model) {
  if (!model.poles.allFinite() || !model.D.allFinite() || !model.E.allFinite()) return false;
  for (const MatrixXcd& c : model.residues) {
    if (!c.allFinite()) return false;
  }
  return true;
}

void fillErrors(const FrequencyResponse& data, const MatrixXcd& diff, VectorFitSummary& summary) {
  const Eigen::Index k = data.sampleCount();
  const Eigen::Index nc = data.entryCount();
  const double data_norm = data.samples.norm();
  const double diff_norm = diff.norm();
  summary.rms_error = diff_norm / std::sqrt(static_cast<double>(k * nc));
  summary.relative_rms_error = diff_norm / data_norm;
  const double entry_floor = data_norm / std::sqrt(static_cast<double>(nc));
  summary.entry_relative_rms_error.resize(nc);
  for (Eigen::Index e = 0; e < nc; ++e) {
    const double norm = data.samples.col(e).norm();
    summary.entry_relative_rms_error[e] = diff.col(e).norm() / (norm > 0.0 ? norm : entry_floor);
  }
  const double sample_floor = data_norm / std::sqrt(static_cast<double>(k));
  summary.sample_relative_error.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double norm = data.samples.row(i).norm();
    summary.sample_relative_error[i] = diff.row(i).norm() / (norm > 0.0 ? norm : sample_floor);
  }
  summary.worst_relative_error = summary.sample_relative_error.maxCoeff();
}

/// The error of the last kSettleWindow iterations did not improve by more than
/// kSettledImprovement on the best error before them: the iteration gains nothing more
/// (surplus poles of an over-ordered fit wander without changing the error much). An error
/// at the rounding floor (kRoundingFloorError) has settled too: what it still gains is noise.
bool errorSettled(const std::vector<VectorFitIteration>& history) {
  constexpr std::size_t kSettleWindow = 5;
  constexpr double kSettledImprovement = 0.1;
  constexpr double kRoundingFloorError = 1e-12;  ///< relative RMS error: ~5000 eps
  if (!history.empty() && history.back().relative_rms_error <= kRoundingFloorError) return true;
  if (history.size() < 2 * kSettleWindow) return false;
  double before = std::numeric_limits<double>::infinity();
  double recent = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < history.size(); ++i) {
    double& slot = i + kSettleWindow < history.size() ? before : recent;
    slot = std::min(slot, history[i].relative_rms_error);
  }
  return recent >= (1.0 - kSettledImprovement) * before;
}

/// The error of the target's measure, from the filled summary.
double targetError(const VectorFitOptions& options, const VectorFitSummary& summary) {
  return options.target_measure == ErrorMeasure::kWorstEntryRelativeRms
             ? summary.entry_relative_rms_error.maxCoeff()
             : summary.relative_rms_error;
}

/// Status and message from the iteration outcome and the measured accuracy.
void classify(const VectorFitOptions& options, const std::string& reason, bool finite,
              VectorFitSummary& summary) {
  const std::string why = reason.empty() ? "" : "; " + reason;
  const bool worst_entry = options.target_measure == ErrorMeasure::kWorstEntryRelativeRms;
  const char* measure_name =
      worst_entry ? "worst entry's relative RMS error" : "relative RMS error";
  const double claimed_floor = std::max(summary.claimed_relative_error, kAccuracyFloor);
  const bool accuracy_lost =
      !(summary.evaluated_relative_error <= options.max_accuracy_loss * claimed_floor);
  const bool high_condition = !(summary.residue_condition_number <= options.max_condition_number);
  summary.target_set = options.target_relative_rms_error > 0.0;
  summary.target_met = summary.target_set && finite &&
                       targetError(options, summary) <= options.target_relative_rms_error;
  const std::string conditioning =
      high_condition ? fmt::format(
                           "; residue condition number {:.2e} (above {:.1e}), accuracy kept within "
                           "max_accuracy_loss "
                           "(the reported model's error {:.3e}, the least-squares solve's {:.3e})",
                           summary.residue_condition_number, options.max_condition_number,
                           summary.evaluated_relative_error, summary.claimed_relative_error)
                     : std::string();
  if (!finite || summary.iteration == IterationOutcome::kRelocationFailed || accuracy_lost) {
    summary.status = VectorFitStatus::kIllConditioned;
    summary.message = fmt::format(
        "ill-conditioned: the model evaluated with the reported residues has a weighted relative "
        "error {:.3e}, the least-squares solve claimed {:.3e} (more than {:g} times, residue "
        "condition number {:.2e}){}{}",
        summary.evaluated_relative_error, summary.claimed_relative_error, options.max_accuracy_loss,
        summary.residue_condition_number, finite ? "" : "; the model is not finite", why);
  } else if (summary.iteration == IterationOutcome::kMaxIterations) {
    summary.status = VectorFitStatus::kMaxIterations;
    summary.message = fmt::format(
        "not converged: {} iterations (max_iterations) with the error still improving (last pole "
        "change {:.2e} > pole_tolerance {:.1e}){}{}",
        summary.iterations, summary.final_pole_change, options.pole_tolerance, why, conditioning);
  } else if (summary.target_set && !summary.target_met) {
    summary.status = VectorFitStatus::kToleranceNotReached;
    summary.message = fmt::format(
        "converged ({}), but the {} {:.3e} is above the target {:.1e}: the order {} is too low "
        "or the data are noisy{}",
        reason, measure_name, targetError(options, summary), options.target_relative_rms_error,
        options.order, conditioning);
  } else {
    summary.status = VectorFitStatus::kConverged;
    summary.message =
        summary.iteration == IterationOutcome::kErrorSettled && !summary.history.empty() &&
                summary.iterations >= options.max_iterations
            ? fmt::format(
                  "converged: the error settled at {:.3e} (no improvement over the last "
                  "iterations) while surplus poles kept moving (last pole change {:.2e}){}{}",
                  summary.relative_rms_error, summary.final_pole_change, why, conditioning)
            : "converged: " + reason + conditioning;
  }
}

void checkInitialPoles(const VectorXcd& poles, int order) {
  if (poles.size() != order) {
    throw InputError(
        fmt::format("VectorFitOptions.initial_poles: expected {} poles (the order), found {}",
                    order, poles.size()));
  }
  for (Eigen::Index n = 0; n < poles.size(); ++n) {
    const Complex a = poles[n];
    if (!std::isfinite(a.real()) || !std::isfinite(a.imag()) || a == Complex(0.0, 0.0)) {
      throw InputError(fmt::format(
          "VectorFitOptions.initial_poles[{}]: expected a finite, non-zero pole, found {}{:+}j", n,
          a.real(), a.imag()));
    }
    if (a.imag() < 0.0 ||
        (a.imag() > 0.0 && (n + 1 >= poles.size() || poles[n + 1] != std::conj(a)))) {
      throw InputError(fmt::format(
          "VectorFitOptions.initial_poles[{}]: expected a complex pole with Im > 0 followed by "
          "its exact conjugate, found {}{:+}j",
          n, a.real(), a.imag()));
    }
    if (a.imag() > 0.0) ++n;
  }
}

}  // namespace

std::string toString(VectorFitStatus status) {
  switch (status) {
    case VectorFitStatus::kConverged:
      return "converged";
    case VectorFitStatus::kMaxIterations:
      return "max iterations";
    case VectorFitStatus::kIllConditioned:
      return "ill-conditioned";
    case VectorFitStatus::kToleranceNotReached:
      return "tolerance not reached";
  }
  return "unknown";
}

void VectorFitOptions::validate() const {
  const auto fail = [](const std::string& what) { throw InputError("VectorFitOptions." + what); };
  if (order < 1) fail(fmt::format("order: expected >= 1, found {}", order));
  if (max_iterations < 1)
    fail(fmt::format("max_iterations: expected >= 1, found {}", max_iterations));
  if (!(pole_tolerance > 0.0 && pole_tolerance < 1.0)) {
    fail(fmt::format("pole_tolerance: expected a value in (0, 1), found {}", pole_tolerance));
  }
  if (!(error_change_tolerance > 0.0 && error_change_tolerance < 1.0)) {
    fail(fmt::format("error_change_tolerance: expected a value in (0, 1), found {}",
                     error_change_tolerance));
  }
  if (!(target_relative_rms_error >= 0.0) || !std::isfinite(target_relative_rms_error)) {
    fail(fmt::format("target_relative_rms_error: expected a finite value >= 0, found {}",
                     target_relative_rms_error));
  }
  if (!(max_condition_number > 1.0)) {
    fail(fmt::format("max_condition_number: expected > 1, found {}", max_condition_number));
  }
  if (!(max_accuracy_loss > 1.0)) {
    fail(fmt::format("max_accuracy_loss: expected > 1, found {}", max_accuracy_loss));
  }
  if (!(initial_damping > 0.0 && initial_damping < 1.0)) {
    fail(fmt::format("initial_damping: expected a value in (0, 1), found {}", initial_damping));
  }
  if (initial_poles.size() > 0) checkInitialPoles(initial_poles, order);
  if (weighting == Weighting::kUser) {
    if (user_weights.size() == 0) {
      fail("user_weights: expected weights (Weighting::kUser), found none");
    }
    for (Eigen::Index i = 0; i < user_weights.rows(); ++i) {
      for (Eigen::Index j = 0; j < user_weights.cols(); ++j) {
        const double w = user_weights(i, j);
        if (!(w > 0.0) || !std::isfinite(w)) {
          fail(fmt::format("user_weights({}, {}): expected a positive finite weight, found {}", i,
                           j, w));
        }
      }
    }
  } else if (user_weights.size() != 0) {
    fail("user_weights: given, but weighting is not Weighting::kUser");
  }
}

Eigen::Index minimumSampleCount(int order, Asymptote asymptote) {
  // 2K real rows >= 2N + 2 + asymptote terms columns.
  return order + 1 + (asymptoteTerms(asymptote) + 1) / 2;
}

VectorXcd initialPoles(int order, double omega_min_rad_s, double omega_max_rad_s,
                       InitialPoleSpacing spacing, double damping) {
  if (order < 1)
    throw InputError(fmt::format("initialPoles: expected order >= 1, found {}", order));
  if (!(omega_max_rad_s > 0.0) || !(omega_min_rad_s >= 0.0) ||
      !(omega_min_rad_s < omega_max_rad_s) || !std::isfinite(omega_max_rad_s)) {
    throw InputError(fmt::format(
        "initialPoles: expected 0 <= omega_min < omega_max (finite), found [{}, {}] rad/s",
        omega_min_rad_s, omega_max_rad_s));
  }
  bool logarithmic = spacing == InitialPoleSpacing::kLogarithmic;
  if (spacing == InitialPoleSpacing::kAuto) {
    logarithmic = omega_min_rad_s > 0.0 && omega_max_rad_s / omega_min_rad_s >= 1000.0;
  }
  const double low =
      logarithmic && omega_min_rad_s == 0.0 ? omega_max_rad_s / 1000.0 : omega_min_rad_s;
  const int pairs = order / 2;
  VectorXcd poles(order);
  Eigen::Index n = 0;
  if (order % 2 == 1) {
    const double mid =
        logarithmic ? std::sqrt(low * omega_max_rad_s) : 0.5 * (low + omega_max_rad_s);
    poles[n++] = Complex(-mid, 0.0);
  }
  for (int p = 0; p < pairs; ++p) {
    const double t = pairs == 1 ? 0.5 : static_cast<double>(p) / (pairs - 1);
    double beta =
        logarithmic ? low * std::pow(omega_max_rad_s / low, t) : low + t * (omega_max_rad_s - low);
    if (beta == 0.0) beta = omega_max_rad_s * 1e-3;  // no pair exactly at the origin
    const Complex a(-damping * beta, beta);
    poles[n++] = a;
    poles[n++] = std::conj(a);
  }
  return poles;
}

MatrixXcd evaluateAtSamples(const RationalModel& model, const Eigen::Ref<const VectorXcd>& s) {
  const Eigen::Index nc = model.rows * model.cols;
  const Eigen::Index k_count = s.size();
  MatrixXcd out(k_count, nc);
  for (Eigen::Index e = 0; e < nc; ++e) {
    const Eigen::Index r = e / model.cols;
    const Eigen::Index c = e % model.cols;
    for (Eigen::Index k = 0; k < k_count; ++k) {
      out(k, e) = Complex(model.D(r, c), 0.0) + s[k] * Complex(model.E(r, c), 0.0);
    }
  }
  VectorXcd u(k_count);
  VectorXcd v(k_count);
  for (Eigen::Index n = 0; n < model.order(); ++n) {
    // Same arithmetic as RationalModel::evaluate (pair terms C u + conj(C) v).
    const bool pair = model.poles[n].imag() > 0.0 && n + 1 < model.order();
    for (Eigen::Index k = 0; k < k_count; ++k) u[k] = detail::reciprocal(s[k] - model.poles[n]);
    if (pair) {
      for (Eigen::Index k = 0; k < k_count; ++k) {
        v[k] = detail::reciprocal(s[k] - model.poles[n + 1]);
      }
    }
    const MatrixXcd& c1 = model.residues[static_cast<std::size_t>(n)];
    for (Eigen::Index e = 0; e < nc; ++e) {
      const Complex a = c1(e / model.cols, e % model.cols);
      if (pair) {
        const Complex b =
            model.residues[static_cast<std::size_t>(n + 1)](e / model.cols, e % model.cols);
        for (Eigen::Index k = 0; k < k_count; ++k) out(k, e) += a * u[k] + b * v[k];
      } else {
        for (Eigen::Index k = 0; k < k_count; ++k) out(k, e) += a * u[k];
      }
    }
    if (pair) ++n;
  }
  return out;
}

namespace {

VectorFitResult fitImpl(const FrequencyResponse& data, const VectorFitOptions& options,
                        bool relocate) {
  data.validate();
  options.validate();
  const Eigen::Index k = data.sampleCount();
  const Eigen::Index nc = data.entryCount();
  if (options.weighting == Weighting::kUser) {
    if (options.user_weights.rows() != k ||
        (options.user_weights.cols() != 1 && options.user_weights.cols() != nc)) {
      throw InputError(fmt::format(
          "VectorFitOptions.user_weights: expected {} x 1 or {} x {} (samples x 1 or samples x "
          "entries), found {} x {}",
          k, k, nc, options.user_weights.rows(), options.user_weights.cols()));
    }
  }
  const Eigen::Index needed = minimumSampleCount(options.order, options.asymptote);
  if (k < needed) {
    throw InputError(fmt::format(
        "vector fitting: {} poles with asymptote {} need at least {} frequency samples, found {}",
        options.order, asymptoteName(options.asymptote), needed, k));
  }
  if (data.samples.norm() == 0.0) {
    throw InputError("vector fitting: every sample is zero; there is nothing to fit");
  }
  const VectorXd omega = data.omegaRadPerSecond();
  const double omega_scale = omega.mean() > 0.0 ? omega.mean() : 1.0;
  if (options.initial_poles.size() == 0 && !(omega[k - 1] > 0.0)) {
    throw InputError("vector fitting: the only frequency is 0 Hz; cannot place initial poles");
  }

  const VectorXcd initial =
      options.initial_poles.size() > 0
          ? VectorXcd(options.initial_poles)
          : initialPoles(options.order, omega[0], omega[k - 1], options.initial_pole_spacing,
                         options.initial_damping);
  VectorXcd poles = initial / omega_scale;
  const int offs = asymptoteTerms(options.asymptote);

  // One workspace per thread: fitImpl runs no parallel work itself, so a thread is in at most
  // one fit at a time.
  thread_local FitterWorkspace workspace;
  Fitter fitter(data, options, omega_scale, workspace);
  VectorFitSummary summary;
  summary.order = options.order;
  summary.sample_count = k;
  summary.entry_count = nc;
  summary.omega_scale_rad_s = omega_scale;
  bool converged = false;
  bool failed = false;
  IterationOutcome outcome = IterationOutcome::kMaxIterations;
  std::string reason;
  VectorXcd best_poles = poles;
  double best_error = std::numeric_limits<double>::infinity();
  double previous_error = std::numeric_limits<double>::quiet_NaN();
  double previous_target_error = std::numeric_limits<double>::quiet_NaN();
  const bool worst_entry_target = options.target_measure == ErrorMeasure::kWorstEntryRelativeRms;
  std::optional<Fitter::Pass> reusable;  // the last pass, when it is that of the final poles
  for (int it = 1; relocate && it <= options.max_iterations; ++it) {
    const Fitter::Pass pass = fitter.identify(poles, true);
    const double target_error = worst_entry_target ? pass.worst_entry_error : pass.relative_error;
    VectorFitIteration record;
    record.relative_rms_error = pass.relative_error;
    if (pass.relative_error < best_error) {
      best_error = pass.relative_error;
      best_poles = poles;
    }
    if (options.target_relative_rms_error > 0.0 &&
        target_error <= options.target_relative_rms_error &&
        previous_target_error <= options.target_relative_rms_error) {
      // The goal is met by the current poles and was by the previous ones: stop here,
      // without relocating (surplus poles of an over-ordered fit need not settle).
      converged = true;
      outcome = IterationOutcome::kTargetMet;
      reason = fmt::format(
          "the {} ({:.3e}, then {:.3e}) stayed below the target {:.1e}",
          worst_entry_target ? "worst entry's relative RMS error" : "relative RMS error",
          previous_target_error, target_error, options.target_relative_rms_error);
      // The same weights for every entry: that pass identified the residues of these poles
      // (and their conditioning) already.
      if (fitter.commonWeights()) reusable = pass;
      break;
    }
    previous_target_error = target_error;
    const VectorXcd relocated = fitter.relocate(poles, record);
    if (relocated.size() != poles.size() || !relocated.allFinite()) {
      failed = true;
      outcome = IterationOutcome::kRelocationFailed;
      summary.history.push_back(record);
      summary.iterations = it;
      reason = fmt::format("iteration {}: the pole relocation failed (non-finite sigma)", it);
      break;
    }
    record.pole_change = poleChange(poles, relocated);
    summary.history.push_back(record);
    summary.iterations = it;
    summary.pole_condition_number = record.condition_number;
    summary.final_pole_change = record.pole_change;
    poles = relocated;
    if (record.pole_change <= options.pole_tolerance) {
      converged = true;
      outcome = IterationOutcome::kPolesSettled;
      reason = fmt::format("the poles moved by {:.2e} (relative) <= pole_tolerance {:.1e}",
                           record.pole_change, options.pole_tolerance);
      break;
    }
    if (std::abs(pass.relative_error - previous_error) <=
        options.error_change_tolerance * pass.relative_error + kErrorChangeFloor) {
      converged = true;
      outcome = IterationOutcome::kErrorSettled;
      reason = fmt::format(
          "the relative RMS error stopped changing ({:.6e} -> {:.6e}, within "
          "error_change_tolerance {:.1e})",
          previous_error, pass.relative_error, options.error_change_tolerance);
      break;
    }
    previous_error = pass.relative_error;
  }

  Fitter::Pass final_pass = reusable ? *reusable : fitter.identify(poles, false);
  if (!relocate) {
    converged = true;
    outcome = IterationOutcome::kPolesGiven;
    reason = "no relocation: the residues of the given poles";
  }
  if (!converged && best_error < final_pass.relative_error) {
    poles = best_poles;
    final_pass = fitter.identify(poles, false);
    reason +=
        (reason.empty() ? "" : "; ") + std::string("returned the poles of the best iteration");
  }
  if (!converged && !failed) {
    outcome = errorSettled(summary.history) ? IterationOutcome::kErrorSettled
                                            : IterationOutcome::kMaxIterations;
  }
  VectorFitResult result;
  result.model = buildModel(data, poles, fitter.coefficients(), offs, omega_scale);
  summary.residue_condition_number = fitter.residueCondition(final_pass);
  summary.claimed_relative_error = final_pass.relative_error;
  summary.iteration = outcome;
  const bool finite = allFinite(result.model);
  if (finite) {
    const MatrixXcd diff = evaluateAtSamples(result.model, data.s) - data.samples;
    fillErrors(data, diff, summary);
    summary.evaluated_relative_error = fitter.weightedRelativeError(diff);
  } else {
    summary.evaluated_relative_error = std::numeric_limits<double>::infinity();
  }
  classify(options, reason, finite, summary);
  result.summary = std::move(summary);
  if (workspace.bytes() > kKeptWorkspaceBytes) workspace = FitterWorkspace{};
  return result;
}

}  // namespace

VectorFitResult vectorFit(const FrequencyResponse& data, const VectorFitOptions& options) {
  return fitImpl(data, options, true);
}

VectorFitResult fitResidues(const FrequencyResponse& data, const VectorFitOptions& options) {
  if (options.initial_poles.size() == 0) {
    throw InputError(
        "fitResidues: expected the poles in VectorFitOptions.initial_poles, found none");
  }
  return fitImpl(data, options, false);
}

std::string toString(IterationOutcome outcome) {
  switch (outcome) {
    case IterationOutcome::kPolesSettled:
      return "poles settled";
    case IterationOutcome::kErrorSettled:
      return "error settled";
    case IterationOutcome::kTargetMet:
      return "target met";
    case IterationOutcome::kMaxIterations:
      return "max iterations";
    case IterationOutcome::kRelocationFailed:
      return "relocation failed";
    case IterationOutcome::kPolesGiven:
      return "poles given";
  }
  return "unknown";
}

std::string VectorFitSummary::briefReport() const {
  return fmt::format(
      "vector fit: {}, order {}, {} iterations, relative RMS error {:.3e}, worst relative error "
      "{:.3e}",
      toString(status), order, iterations, relative_rms_error, worst_relative_error);
}

std::string VectorFitSummary::fullReport() const {
  std::ostringstream out;
  out << briefReport() << "\n";
  out << "  " << message << "\n";
  out << fmt::format("  {} samples x {} entries, omega scale {:.6g} rad/s\n", sample_count,
                     entry_count, omega_scale_rad_s);
  out << fmt::format(
      "  iteration: {}; accuracy: {}; weighted relative error of the reported model {:.3e} "
      "(least-squares solve {:.3e})\n",
      toString(iteration),
      target_set ? (target_met ? "target met" : "target NOT met") : "no target",
      evaluated_relative_error, claimed_relative_error);
  out << fmt::format("  RMS error {:.3e}; condition numbers: residues {:.2e}, poles {:.2e}\n",
                     rms_error, residue_condition_number, pole_condition_number);
  for (Eigen::Index e = 0; e < entry_relative_rms_error.size(); ++e) {
    out << fmt::format("  entry {}: relative RMS error {:.3e}\n", e + 1,
                       entry_relative_rms_error[e]);
  }
  out << "  iteration  rel. error (before)  pole change  d~ of sigma  cond(R22)\n";
  for (std::size_t i = 0; i < history.size(); ++i) {
    const VectorFitIteration& h = history[i];
    out << fmt::format("  {:9d}  {:19.3e}  {:11.3e}  {:11.3e}{} {:9.2e}\n", i + 1,
                       h.relative_rms_error, h.pole_change, h.sigma_constant,
                       h.sigma_constant_fixed ? "*" : " ", h.condition_number);
  }
  return out.str();
}

}  // namespace lvstab::fit
