#include "lvstab/structure/structure_reader.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "lvstab/core/error.h"
#include "lvstab/structure/matrix_market.h"
#include "lvstab/structure/modal_analysis.h"

namespace lvstab::structure {

namespace {

/// Relative asymmetry of a matrix read from a file that is still accepted as symmetric
/// (FE exports print about 8-16 digits).
constexpr double kSymmetryTolerance = 1e-9;
/// K (and C) are accepted as positive semi-definite when K + kDefinitenessMargin s M is positive
/// definite, s = max K_ii / M_ii: eigenvalues down to -1e-8 s count as rounding of a zero.
constexpr double kDefinitenessMargin = 1e-8;
/// At most this many node names in a message.
constexpr std::size_t kNamesShown = 10;

using Triplets = std::vector<Eigen::Triplet<double>>;

std::string quotedList(const std::vector<std::string>& names) {
  std::string text;
  const std::size_t shown = std::min(names.size(), kNamesShown);
  for (std::size_t i = 0; i < shown; ++i) text += (i ? ", '" : "'") + names[i] + "'";
  if (shown < names.size()) text += fmt::format(" and {} more", names.size() - shown);
  return text;
}

/// The DOFs of a node/spring/bar model.
class DofTable {
 public:
  /// Adds a DOF; records "duplicate id" at `where` when the label exists. Returns its index.
  Eigen::Index add(const std::string& label, const io::NodeView& where) {
    auto it = index_.find(label);
    if (it != index_.end()) {
      where.problem("duplicate id '" + label + "' (already defined at " +
                    paths_[static_cast<std::size_t>(it->second)] + ")");
      return it->second;
    }
    const Eigen::Index index = static_cast<Eigen::Index>(labels_.size());
    index_.emplace(label, index);
    labels_.push_back(label);
    paths_.push_back(where.path());
    return index;
  }
  [[nodiscard]] std::optional<Eigen::Index> find(const std::string& label) const {
    auto it = index_.find(label);
    if (it == index_.end()) return std::nullopt;
    return it->second;
  }
  [[nodiscard]] const std::vector<std::string>& labels() const { return labels_; }
  [[nodiscard]] Eigen::Index size() const { return static_cast<Eigen::Index>(labels_.size()); }

 private:
  std::map<std::string, Eigen::Index> index_;
  std::vector<std::string> labels_;
  std::vector<std::string> paths_;
};

void addElement(Triplets& t, Eigen::Index a, Eigen::Index b, double k_aa, double k_ab) {
  t.emplace_back(a, a, k_aa);
  t.emplace_back(b, b, k_aa);
  t.emplace_back(a, b, k_ab);
  t.emplace_back(b, a, k_ab);
}

struct Assembled {
  SparseMatrixd M;
  SparseMatrixd K;
  SparseMatrixd C;  // explicit damping (matrices.damping), empty otherwise
  bool has_explicit_damping = false;
  std::vector<std::string> labels;
};

void readNodes(const io::NodeView& nodes, DofTable& dofs, Triplets& mass) {
  for (const io::NodeView& node : nodes.elements()) {
    node.allowOnlyKeys({"id", "mass"});
    const std::string id = node.requiredString("id");
    const double mass_kg = node.requiredNumber("mass", io::Check::kPositive);
    if (id.empty()) continue;
    const Eigen::Index i = dofs.add(id, node.child("id"));
    if (std::isfinite(mass_kg)) mass.emplace_back(i, i, mass_kg);
  }
}

// Axial bar element of length L, EA, mass per length m' (DESIGN.md 1.1):
//   K_e = EA/L [1 -1; -1 1],  consistent M_e = m'L/6 [2 1; 1 2],  lumped M_e = m'L/2 I.
void readBars(const io::NodeView& bars, DofTable& dofs, Triplets& mass, Triplets& stiffness) {
  if (!bars.allowOnlyKeys({"mass", "stations"})) return;
  const bool consistent = bars.choiceOr("mass", "consistent", {"consistent", "lumped"}) != "lumped";
  const std::vector<io::NodeView> stations = bars.child("stations").elements();
  if (bars.has("stations") && bars.child("stations").isSequence() && stations.size() < 2) {
    bars.child("stations")
        .problem(fmt::format("expected at least 2 stations (a bar needs two ends), found {}",
                             stations.size()));
    return;
  }
  struct Station {
    std::string id;
    double position = 0;
    double mass_per_length = 0;
    double ea = 0;
    long long elements = 1;
    double mass = 0;
    Eigen::Index dof = -1;
    bool ok = true;
  };
  std::vector<Station> read;
  for (std::size_t s = 0; s < stations.size(); ++s) {
    const io::NodeView& st = stations[s];
    const bool last = s + 1 == stations.size();
    st.allowOnlyKeys({"id", "position", "mass_per_length", "EA", "elements", "mass"});
    Station x;
    x.id = st.requiredString("id");
    x.position = st.requiredNumber("position");
    if (last) {
      for (const char* key : {"mass_per_length", "EA", "elements"}) {
        if (st.has(key)) {
          st.child(key).problem(std::string("the last station ends the chain: there is no "
                                            "segment after it for '") +
                                key + "'");
          x.ok = false;
        }
      }
    } else {
      x.mass_per_length = st.requiredNumber("mass_per_length", io::Check::kPositive);
      x.ea = st.requiredNumber("EA", io::Check::kPositive);
      x.elements = st.integerOr("elements", 1, 1, 1000000);
    }
    x.mass = st.numberOr("mass", 0.0, io::Check::kPositive);
    if (!read.empty() && std::isfinite(x.position) && std::isfinite(read.back().position) &&
        !(x.position > read.back().position)) {
      st.child("position")
          .problem(fmt::format("expected a position greater than the previous station's "
                               "({:g} m): stations go aft to forward, found {:g}",
                               read.back().position, x.position));
      x.ok = false;
    }
    if (!std::isfinite(x.position) || !std::isfinite(x.mass_per_length) || !std::isfinite(x.ea) ||
        !std::isfinite(x.mass) || x.id.empty()) {
      x.ok = false;
    }
    if (!x.id.empty()) x.dof = dofs.add(x.id, st.child("id"));
    read.push_back(x);
  }
  if (!std::all_of(read.begin(), read.end(), [](const Station& x) { return x.ok; })) return;
  for (std::size_t s = 0; s + 1 < read.size(); ++s) {
    const Station& a = read[s];
    const Station& b = read[s + 1];
    const double length = (b.position - a.position) / static_cast<double>(a.elements);
    const double k = a.ea / length;
    const double element_mass = a.mass_per_length * length;
    Eigen::Index previous = a.dof;
    for (long long e = 0; e < a.elements; ++e) {
      Eigen::Index next = b.dof;
      if (e + 1 < a.elements) {
        next = dofs.add(fmt::format("{}+{}", a.id, e + 1), stations[s].child("elements"));
      }
      addElement(stiffness, previous, next, k, -k);
      if (consistent) {
        addElement(mass, previous, next, element_mass / 3.0, element_mass / 6.0);
      } else {
        addElement(mass, previous, next, element_mass / 2.0, 0.0);
      }
      previous = next;
    }
  }
  for (const Station& x : read) {
    if (x.mass > 0.0) mass.emplace_back(x.dof, x.dof, x.mass);
  }
}

void readSprings(const io::NodeView& springs, const DofTable& dofs, Triplets& stiffness) {
  for (const io::NodeView& spring : springs.elements()) {
    spring.allowOnlyKeys({"between", "stiffness"});
    const double k = spring.requiredNumber("stiffness", io::Check::kPositive);
    const io::NodeView between = spring.child("between");
    if (between.isAbsent()) continue;
    if (!between.isSequence() || between.size() != 2) {
      between.problem(fmt::format(
          "expected a list of 2 node ids, found {}",
          between.isSequence() ? fmt::format("{} item(s)", between.size()) : between.describe()));
      continue;
    }
    const std::vector<io::NodeView> ends = between.elements();
    std::optional<Eigen::Index> index[2];
    std::string names[2];
    for (std::size_t e = 0; e < 2; ++e) {
      names[e] = ends[e].asString();
      if (names[e].empty()) {
        if (ends[e].isScalar()) ends[e].problem("expected a node id, found an empty string");
        continue;
      }
      index[e] = dofs.find(names[e]);
      if (!index[e]) {
        ends[e].problem("unknown node '" + names[e] + "' (known: " + quotedList(dofs.labels()) +
                        ")");
      }
    }
    if (index[0] && index[1] && *index[0] == *index[1]) {
      ends[1].problem("a spring between node '" + names[0] + "' and itself");
      continue;
    }
    if (index[0] && index[1] && std::isfinite(k))
      addElement(stiffness, *index[0], *index[1], k, -k);
  }
}

/// Labels of the DOFs outside the largest connected component of K's graph.
std::vector<std::string> unconnected(const SparseMatrixd& K, const std::vector<std::string>& labels,
                                     std::string& reference) {
  const Eigen::Index n = K.rows();
  std::vector<Eigen::Index> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), Eigen::Index{0});
  auto root = [&](Eigen::Index i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
      parent[static_cast<std::size_t>(i)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
      i = parent[static_cast<std::size_t>(i)];
    }
    return i;
  };
  for (Eigen::Index c = 0; c < K.outerSize(); ++c) {
    for (SparseMatrixd::InnerIterator it(K, c); it; ++it) {
      if (it.row() != it.col() && it.value() != 0.0) {
        parent[static_cast<std::size_t>(root(it.row()))] = root(it.col());
      }
    }
  }
  std::map<Eigen::Index, std::size_t> sizes;
  for (Eigen::Index i = 0; i < n; ++i) ++sizes[root(i)];
  Eigen::Index biggest = root(0);
  for (const auto& [r, count] : sizes) {
    if (count > sizes[biggest]) biggest = r;
  }
  std::vector<std::string> out;
  bool have_reference = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (root(i) != biggest) {
      out.push_back(labels[static_cast<std::size_t>(i)]);
    } else if (!have_reference) {
      reference = labels[static_cast<std::size_t>(i)];
      have_reference = true;
    }
  }
  return out;
}

std::optional<Assembled> readNetwork(const io::NodeView& section) {
  DofTable dofs;
  Triplets mass;
  Triplets stiffness;
  if (const std::optional<io::NodeView> nodes = section.optionalChild("nodes")) {
    readNodes(*nodes, dofs, mass);
  }
  if (const std::optional<io::NodeView> bars = section.optionalChild("bars")) {
    readBars(*bars, dofs, mass, stiffness);
  }
  if (const std::optional<io::NodeView> springs = section.optionalChild("springs")) {
    readSprings(*springs, dofs, stiffness);
  }
  if (dofs.size() == 0) {
    section.problem("the structure has no node (give 'nodes' or 'bars')");
    return std::nullopt;
  }
  Assembled a;
  const Eigen::Index n = dofs.size();
  a.M.resize(n, n);
  a.K.resize(n, n);
  a.M.setFromTriplets(mass.begin(), mass.end());
  a.K.setFromTriplets(stiffness.begin(), stiffness.end());
  a.labels = dofs.labels();
  // A node with no mass (possible only through bars' inner nodes, which always have mass, so
  // this is a safety net) would make M singular.
  return a;
}

/// Largest asymmetry |A_ij - A_ji| and where.
bool checkSymmetric(const io::NodeView& where, const SparseMatrixd& A,
                    const std::vector<std::string>& labels, const char* what) {
  const SparseMatrixd At = A.transpose();
  const SparseMatrixd D = A - At;
  double worst = 0.0;
  Eigen::Index wi = 0;
  Eigen::Index wj = 0;
  for (Eigen::Index c = 0; c < D.outerSize(); ++c) {
    for (SparseMatrixd::InnerIterator it(D, c); it; ++it) {
      if (std::abs(it.value()) > worst) {
        worst = std::abs(it.value());
        wi = it.row();
        wj = it.col();
      }
    }
  }
  double biggest = 0.0;
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    for (SparseMatrixd::InnerIterator it(A, c); it; ++it) {
      biggest = std::max(biggest, std::abs(it.value()));
    }
  }
  if (worst <= kSymmetryTolerance * biggest) return true;
  auto label = [&](Eigen::Index i) {
    return static_cast<std::size_t>(i) < labels.size()
               ? " '" + labels[static_cast<std::size_t>(i)] + "'"
               : std::string();
  };
  where.problem(fmt::format(
      "the {} matrix is not symmetric: entry ({}, {}) is {:.10g} but ({}, {}) is {:.10g} "
      "(DOFs{} and{}); a structural matrix must be symmetric",
      what, wi + 1, wj + 1, A.coeff(wi, wj), wj + 1, wi + 1, A.coeff(wj, wi), label(wi),
      label(wj)));
  return false;
}

/// The lowest eigenvalue of (A, M) for the message, when cheap enough.
std::string lowestEigenvalueText(const SparseMatrixd& A, const SparseMatrixd& M, const char* unit) {
  if (A.rows() > 1000) return {};
  const MatrixXd Ad = MatrixXd(A);
  const MatrixXd Md = MatrixXd(M);
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> solver(Ad, Md, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) return {};
  return fmt::format(" (lowest eigenvalue of the pencil with the mass matrix: {:.6g} {})",
                     solver.eigenvalues()(0), unit);
}

bool checkPositiveDefiniteMass(const io::NodeView& where, const SparseMatrixd& M,
                               const std::vector<std::string>& labels) {
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    if (!(M.coeff(i, i) > 0.0)) {
      where.problem(fmt::format(
          "the mass matrix is not positive definite: diagonal entry ({}, {}) of DOF '{}' is {:g}",
          i + 1, i + 1, labels[static_cast<std::size_t>(i)], M.coeff(i, i)));
      return false;
    }
  }
  Eigen::SimplicialLLT<SparseMatrixd, Eigen::Lower, Eigen::AMDOrdering<int>> llt(M);
  if (llt.info() != Eigen::Success) {
    std::string detail;
    if (M.rows() <= 1000) {
      const Eigen::SelfAdjointEigenSolver<MatrixXd> solver(MatrixXd(M), Eigen::EigenvaluesOnly);
      detail = fmt::format(" (its lowest eigenvalue is {:.6g} kg)", solver.eigenvalues()(0));
    }
    where.problem("the mass matrix is not positive definite" + detail);
    return false;
  }
  return true;
}

bool checkSemiDefinite(const io::NodeView& where, const SparseMatrixd& A, const SparseMatrixd& M,
                       const std::vector<std::string>& labels, const char* what, const char* unit) {
  double scale = 0.0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    if (A.coeff(i, i) < 0.0) {
      where.problem(fmt::format(
          "the {} matrix is not positive semi-definite: diagonal entry ({}, {}) of DOF '{}' is "
          "{:g}",
          what, i + 1, i + 1, labels[static_cast<std::size_t>(i)], A.coeff(i, i)));
      return false;
    }
    scale = std::max(scale, A.coeff(i, i) / M.coeff(i, i));
  }
  if (scale == 0.0) return true;  // zero diagonal and PSD => zero matrix; checked by LLT below
  const SparseMatrixd shifted = A + (kDefinitenessMargin * scale) * M;
  Eigen::SimplicialLLT<SparseMatrixd, Eigen::Lower, Eigen::AMDOrdering<int>> llt(shifted);
  if (llt.info() != Eigen::Success) {
    where.problem(fmt::format("the {} matrix is indefinite (not positive semi-definite){}", what,
                              lowestEigenvalueText(A, M, unit)));
    return false;
  }
  return true;
}

std::optional<SparseMatrixd> readMatrixFile(const io::NodeView& matrices, const char* key) {
  const std::filesystem::path path = matrices.requiredFilePath(key);
  if (path.empty() || !std::filesystem::exists(path)) return std::nullopt;
  try {
    return readMatrixMarket(path);
  } catch (const InputError& e) {
    matrices.child(key).problem(e.what());
    return std::nullopt;
  }
}

/// The mass, stiffness and (optional) damping matrices as read from their files.
struct RawMatrices {
  std::optional<SparseMatrixd> M;
  std::optional<SparseMatrixd> K;
  std::optional<SparseMatrixd> C;
};

/// A Matrix Market file named by a list element (relative to the model file's folder).
std::optional<SparseMatrixd> readMatrixNode(const io::NodeView& file) {
  const std::string text = file.asString();
  if (text.empty()) return std::nullopt;
  std::filesystem::path path(text);
  if (path.is_relative()) path = file.document().directory() / path;
  if (!std::filesystem::exists(path)) {
    file.problem("file '" + path.string() + "' does not exist");
    return std::nullopt;
  }
  try {
    return readMatrixMarket(path);
  } catch (const InputError& e) {
    file.problem(e.what());
    return std::nullopt;
  }
}

/// The matrix `key` at time index `index` of a structure given per time: the key's
/// index-th file when it is a list, its one file (the same at every time) otherwise.
std::optional<SparseMatrixd> readMatrixKey(const io::NodeView& matrices, const char* key,
                                           std::optional<std::size_t> index) {
  if (!index || !matrices.child(key).isSequence()) return readMatrixFile(matrices, key);
  const std::vector<io::NodeView> files = matrices.child(key).elements();
  if (*index >= files.size()) return std::nullopt;  // the count was checked
  return readMatrixNode(files[*index]);
}

RawMatrices readRawMatrices(const io::NodeView& matrices, std::optional<std::size_t> index) {
  RawMatrices raw;
  raw.M = readMatrixKey(matrices, "mass", index);
  raw.K = readMatrixKey(matrices, "stiffness", index);
  if (matrices.has("damping")) raw.C = readMatrixKey(matrices, "damping", index);
  return raw;
}

/// Checks and symmetrizes the matrices read from the files; labels from `dofs`.
std::optional<Assembled> assembleMatrices(const io::NodeView& matrices, const RawMatrices& raw) {
  const std::optional<SparseMatrixd>& M = raw.M;
  const std::optional<SparseMatrixd>& K = raw.K;
  const std::optional<SparseMatrixd>& C = raw.C;
  std::vector<std::string> labels;
  std::map<std::string, std::size_t> seen;
  const io::NodeView dofs = matrices.child("dofs");
  for (const io::NodeView& d : dofs.elements()) {
    const std::string label = d.asString();
    if (d.isScalar() && label.empty()) d.problem("expected a non-empty DOF label");
    if (!label.empty() && !seen.emplace(label, labels.size()).second) {
      d.problem(fmt::format("duplicate DOF label '{}' (also dofs[{}])", label, seen[label]));
    }
    labels.push_back(label);
  }
  if (!M || !K || (matrices.has("damping") && !C)) return std::nullopt;
  bool ok = true;
  const Eigen::Index n = M->rows();
  if (M->cols() != n) {
    matrices.child("mass").problem(
        fmt::format("expected a square matrix, found {} x {}", M->rows(), M->cols()));
    return std::nullopt;
  }
  auto sameSize = [&](const SparseMatrixd& A, const char* key) {
    if (A.rows() != n || A.cols() != n) {
      matrices.child(key).problem(
          fmt::format("expected a {} x {} matrix (the size of the mass matrix), found {} x {}", n,
                      n, A.rows(), A.cols()));
      return false;
    }
    return true;
  };
  ok = sameSize(*K, "stiffness") && ok;
  if (C) ok = sameSize(*C, "damping") && ok;
  if (!dofs.isAbsent() && dofs.isSequence() && static_cast<Eigen::Index>(labels.size()) != n) {
    dofs.problem(
        fmt::format("expected {} DOF labels (one per row of the {} x {} matrices), found {}", n, n,
                    n, labels.size()));
    ok = false;
  }
  if (!ok || static_cast<Eigen::Index>(labels.size()) != n) return std::nullopt;

  Assembled a;
  a.labels = labels;
  ok = checkSymmetric(matrices.child("mass"), *M, labels, "mass") && ok;
  ok = checkSymmetric(matrices.child("stiffness"), *K, labels, "stiffness") && ok;
  if (C) ok = checkSymmetric(matrices.child("damping"), *C, labels, "damping") && ok;
  if (!ok) return std::nullopt;
  // Remove the rounding asymmetry that was accepted.
  auto symmetrized = [](const SparseMatrixd& A) {
    const SparseMatrixd At = A.transpose();
    SparseMatrixd S = 0.5 * (A + At);
    S.makeCompressed();
    return S;
  };
  a.M = symmetrized(*M);
  a.K = symmetrized(*K);
  if (!checkPositiveDefiniteMass(matrices.child("mass"), a.M, labels)) return std::nullopt;
  ok = checkSemiDefinite(matrices.child("stiffness"), a.K, a.M, labels, "stiffness", "rad^2/s^2") &&
       ok;
  if (C) {
    a.C = symmetrized(*C);
    a.has_explicit_damping = true;
    ok = checkSemiDefinite(matrices.child("damping"), a.C, a.M, labels, "damping", "1/s") && ok;
  }
  if (!ok) return std::nullopt;
  return a;
}

/// Relative slack (of the time span) accepted at the ends of a structure given per time, as
/// for the tables of io::Scheduled.
constexpr double kMatrixTimeSlack = 1e-12;

/// The times of a structure given per time, strictly increasing, with as many files in each
/// list of files; empty on a problem.
std::vector<double> matrixTimes(const io::NodeView& matrices) {
  const std::vector<double> t = matrices.requiredNumberList("time");
  if (t.size() < 2) {
    matrices.problemAt("time", fmt::format("expected at least 2 times (one set of matrix files "
                                           "per time), found {}",
                                           t.size()));
    return {};
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) return {};
    if (i > 0 && !(t[i] > t[i - 1])) {
      matrices.problemAt("time", fmt::format("times must be strictly increasing: time[{}] = {} "
                                             "after time[{}] = {}",
                                             i, t[i], i - 1, t[i - 1]));
      return {};
    }
  }
  bool ok = true;
  for (const char* key : {"mass", "stiffness", "damping"}) {
    if (!matrices.has(key) || !matrices.child(key).isSequence()) continue;
    if (matrices.child(key).size() != t.size()) {
      matrices.problemAt(key, fmt::format("expected {} files (one per time), found {}", t.size(),
                                          matrices.child(key).size()));
      ok = false;
    }
  }
  return ok ? t : std::vector<double>{};
}

/// w A + (1 - w) B for two optional matrices of the same size (nullopt otherwise).
std::optional<SparseMatrixd> blend(const std::optional<SparseMatrixd>& a,
                                   const std::optional<SparseMatrixd>& b, double w) {
  if (!a || !b || a->rows() != b->rows() || a->cols() != b->cols()) return std::nullopt;
  SparseMatrixd out = (1.0 - w) * *a + w * *b;
  out.makeCompressed();
  return out;
}

/// A structure given per time: every set checked when collecting the tables, the linear
/// interpolation of the two sets around the Document's time otherwise.
std::optional<Assembled> readScheduledMatrices(const io::NodeView& matrices) {
  const std::vector<double> t = matrixTimes(matrices);
  if (t.empty()) return std::nullopt;
  const io::Document& document = matrices.document();
  switch (document.scheduleMode()) {
    case io::ScheduleMode::kRefuse:
      matrices.problem(
          "matrices given per flight time (`time:` and lists of files): this command reads the "
          "model at one time; give the time (lvstab pogo --time T) or read the file with "
          "model::ScheduledVehicle");
      return std::nullopt;
    case io::ScheduleMode::kCollect: {
      std::optional<Assembled> first;
      for (std::size_t i = 0; i < t.size(); ++i) {
        const std::optional<Assembled> a = assembleMatrices(matrices, readRawMatrices(matrices, i));
        if (!a) return std::nullopt;
        if (first && (a->M.rows() != first->M.rows() || a->labels != first->labels)) {
          matrices.problem(
              fmt::format("the matrices at time[{}] = {} s are {} x {}, those at "
                          "time[0] {} x {}: every time needs the same DOFs",
                          i, t[i], a->M.rows(), a->M.rows(), first->M.rows(), first->M.rows()));
          return std::nullopt;
        }
        if (!first) first = a;
      }
      document.recordSchedule(io::ScheduleRecord{matrices.path(), t});
      return first;
    }
    case io::ScheduleMode::kAtTime: {
      const double time_s = document.scheduleTime();
      const double slack = kMatrixTimeSlack * std::max(1.0, t.back() - t.front());
      if (!(time_s >= t.front() - slack && time_s <= t.back() + slack)) {
        matrices.problem(fmt::format("flight time {} s is outside the matrices' times [{}, {}] s",
                                     time_s, t.front(), t.back()));
        return std::nullopt;
      }
      // time[i] <= time_s <= time[i + 1]; w = 0 at time[i], 1 at time[i + 1].
      const double clamped = std::clamp(time_s, t.front(), t.back());
      const std::size_t above =
          static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), clamped) - t.begin());
      const std::size_t i = std::min(above == 0 ? 0 : above - 1, t.size() - 2);
      const double w = (clamped - t[i]) / (t[i + 1] - t[i]);
      const RawMatrices a = readRawMatrices(matrices, i);
      const RawMatrices b = readRawMatrices(matrices, i + 1);
      RawMatrices mixed;
      mixed.M = blend(a.M, b.M, w);
      mixed.K = blend(a.K, b.K, w);
      if (matrices.has("damping")) mixed.C = blend(a.C, b.C, w);
      if (!mixed.M || !mixed.K || (matrices.has("damping") && !mixed.C)) {
        matrices.problem("the matrices of two consecutive times differ in size");
        return std::nullopt;
      }
      return assembleMatrices(matrices, mixed);
    }
  }
  return std::nullopt;
}

/// `structure.matrices`: one set of files, or one per time ({time: [...], mass: [files]...}).
std::optional<Assembled> readMatrices(const io::NodeView& matrices) {
  if (matrices.isMap() && matrices.has("time")) {
    if (!matrices.allowOnlyKeys({"time", "mass", "stiffness", "damping", "dofs"})) {
      return std::nullopt;
    }
    return readScheduledMatrices(matrices);
  }
  if (!matrices.allowOnlyKeys({"mass", "stiffness", "damping", "dofs"})) return std::nullopt;
  return assembleMatrices(matrices, readRawMatrices(matrices, std::nullopt));
}

struct DampingRead {
  DampingDescription description;
  std::optional<io::NodeView> modal_list;  // the node of a per-mode list
  bool ok = true;
};

DampingRead readDamping(const io::NodeView& damping) {
  DampingRead out;
  if (!damping.allowOnlyKeys({"modal", "rayleigh"})) {
    out.ok = false;
    return out;
  }
  const std::vector<std::string> keys = damping.keys();
  if (keys.size() != 1) {
    damping.problem(keys.empty() ? "expected one of 'modal', 'rayleigh'"
                                 : "expected one of 'modal', 'rayleigh', not both");
    out.ok = false;
    return out;
  }
  if (keys[0] == "modal") {
    const io::NodeView modal = damping.child("modal");
    out.description.kind = DampingKind::kModal;
    if (modal.isSequence()) {
      out.description.modal_ratios = modal.asNumberList(io::Check::kBelowOne);
      out.modal_list = modal;
      if (out.description.modal_ratios.empty()) {
        modal.problem("expected at least one damping ratio");
        out.ok = false;
      }
    } else {
      out.description.modal_ratios = {modal.asNumber(io::Check::kBelowOne)};
    }
    for (double zeta : out.description.modal_ratios) out.ok = out.ok && std::isfinite(zeta);
  } else {
    const io::NodeView rayleigh = damping.child("rayleigh");
    if (!rayleigh.allowOnlyKeys({"alpha", "beta"})) {
      out.ok = false;
      return out;
    }
    if (!rayleigh.has("alpha") && !rayleigh.has("beta")) {
      rayleigh.problem("expected 'alpha' (1/s) and/or 'beta' (s)");
      out.ok = false;
    }
    const double alpha = rayleigh.numberOr("alpha", 0.0, io::Check::kNonNegative);
    const double beta = rayleigh.numberOr("beta", 0.0, io::Check::kNonNegative);
    out.description = DampingDescription::rayleigh(alpha, beta);
    out.ok = out.ok && std::isfinite(alpha) && std::isfinite(beta);
  }
  return out;
}

}  // namespace

std::optional<StructuralModel> readStructure(const io::NodeView& section) {
  const io::Diagnostics& diagnostics = section.document().diagnostics();
  const std::size_t problems_before = diagnostics.count();
  if (!section.allowOnlyKeys({"nodes", "springs", "bars", "matrices", "damping"})) {
    return std::nullopt;
  }
  const bool network = section.has("nodes") || section.has("springs") || section.has("bars");
  std::optional<Assembled> assembled;
  if (section.has("matrices")) {
    if (network) {
      section.child("matrices")
          .problem("'matrices' replaces 'nodes', 'springs' and 'bars': give one or the other");
      return std::nullopt;
    }
    assembled = readMatrices(section.child("matrices"));
  } else if (network) {
    assembled = readNetwork(section);
  } else {
    section.problem("expected 'nodes' and 'springs', 'bars', or 'matrices'");
    return std::nullopt;
  }
  DampingRead damping;
  if (const std::optional<io::NodeView> d = section.optionalChild("damping")) {
    damping = readDamping(*d);
  }
  if (!assembled || !damping.ok || diagnostics.count() != problems_before) return std::nullopt;

  std::string reference;
  const std::vector<std::string> loose = unconnected(assembled->K, assembled->labels, reference);
  if (!loose.empty()) {
    section.problem(fmt::format(
        "the structure is not connected: {} {} not joined by springs or bars (stiffness) to '{}'; "
        "a free-free vehicle must be one connected structure",
        quotedList(loose), loose.size() == 1 ? "is" : "are", reference));
    return std::nullopt;
  }

  if (assembled->has_explicit_damping) {
    if (section.has("damping")) {
      section.child("damping").problem(
          "the damping is given twice: as 'structure.matrices.damping' and here; keep one");
      return std::nullopt;
    }
    damping.description = DampingDescription::matrix();
  }
  if (damping.modal_list) {
    const long long rigid = countRigidModes(assembled->M, assembled->K);
    if (rigid >= 0) {
      const std::size_t elastic = static_cast<std::size_t>(assembled->M.rows() - rigid);
      if (damping.description.modal_ratios.size() != elastic) {
        damping.modal_list->problem(fmt::format(
            "expected {} damping ratios (one per elastic mode: {} DOFs - {} rigid-body mode{}), "
            "found {}",
            elastic, assembled->M.rows(), rigid, rigid == 1 ? "" : "s",
            damping.description.modal_ratios.size()));
        return std::nullopt;
      }
    }
  }
  try {
    return StructuralModel::assemble(assembled->M, assembled->K, std::move(assembled->labels),
                                     std::move(damping.description), assembled->C);
  } catch (const InputError& e) {
    section.problem(e.what());
    return std::nullopt;
  }
}

}  // namespace lvstab::structure
