// lvstab — time-domain state-space of a lumped feed line; propulsion-only modes.
#include "lvstab/propulsion/state_space.h"

#include "lvstab/core/balance.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "element_registry_internal.h"
#include "lvstab/core/numeric.h"
#include "state_space_internal.h"

namespace lvstab::propulsion {

namespace {

using detail::DescriptorNetwork;
using detail::Expr;
using detail::Outputs;
using Indices = std::vector<Eigen::Index>;

// Thresholds and sizes of the state-space route.
struct Tolerances {
  // FullPivLU threshold of the rank decision on the equilibrated algebraic block A_aa.
  static constexpr double kAlgebraicLuThreshold = 1e-12;
  // Singular values of the equilibrated rate block E_d at most this fraction of the largest
  // count as zero (the rank of the differential rows).
  static constexpr double kRateRankRelative = 1e-10;
};
// The input (velocity column) of the pump node.
constexpr Eigen::Index kPumpInput = static_cast<Eigen::Index>(VelocityColumn::kPump);

// Upper bound of the network's variables (and rows): the tank, pump and chamber need at most
// kFixedVariables, each element its ElementKind's stateVariables.
constexpr Eigen::Index kFixedVariables = 8;

// Row and column equilibration of a dense matrix for a rank decision.
bool isNonsingular(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return true;
  Eigen::MatrixXd s = m;
  for (Eigen::Index i = 0; i < s.rows(); ++i) {
    const double r = s.row(i).cwiseAbs().maxCoeff();
    if (r == 0.0) return false;
    s.row(i) /= r;
  }
  for (Eigen::Index j = 0; j < s.cols(); ++j) {
    const double c = s.col(j).cwiseAbs().maxCoeff();
    if (c == 0.0) return false;
    s.col(j) /= c;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(s);
  lu.setThreshold(Tolerances::kAlgebraicLuThreshold);
  return lu.isInvertible();
}

// Solves M X = R with row equilibration (entries of M span 1e-9 .. 1e7 in SI units).
Eigen::MatrixXd solveScaled(const Eigen::MatrixXd& m, const Eigen::MatrixXd& r) {
  if (m.rows() == 0) return Eigen::MatrixXd::Zero(0, r.cols());
  Eigen::MatrixXd ms = m;
  Eigen::MatrixXd rs = r;
  for (Eigen::Index i = 0; i < ms.rows(); ++i) {
    const double scale = ms.row(i).cwiseAbs().maxCoeff();
    ms.row(i) /= scale;
    rs.row(i) /= scale;
  }
  return Eigen::FullPivLU<Eigen::MatrixXd>(ms).solve(rs);
}

// The entries (rows[i], cols[j]) of m.
Eigen::MatrixXd pick(const Eigen::MatrixXd& m, const Indices& rows, const Indices& cols) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) out(i, j) = m(rows[i], cols[j]);
  }
  return out;
}

// 0, 1, ..., n - 1.
Indices allIndices(Eigen::Index n) {
  Indices all(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) all[static_cast<std::size_t>(j)] = j;
  return all;
}

Eigen::Index variableBound(const FeedSystemDescription& d) {
  Eigen::Index bound = kFixedVariables;
  for (const Element& e : d.feedline) bound += detail::stateVariables(e);
  return bound;
}

// The chain written as the network, tank to chamber: the flow q and the pressure p at the
// current station as expressions in the network variables, and the stations the outputs read.
struct ChainNetwork {
  ChainNetwork(const FeedSystemDescription& description, const KinematicsTerms& feed_terms,
               Eigen::Index inputs)
      : d(description),
        rho(description.density),
        terms(feed_terms),
        net(variableBound(description), inputs),
        q(net.zero()),
        p(net.zero()),
        p1(net.zero()),
        p_pin(net.zero()),
        q_pin(net.zero()),
        pc(net.zero()) {}

  // Seed eq. 1 with the absolute outlet flow q_1; with the flow relative to the moving tank
  // (q_rel = q_1 + A_1 xdot_T) it is p1 = rho h xddot_T - L_T q_rel'.
  void tankOutlet() {
    const double h = d.tank.liquid_height;
    const double tank_a =
        rho * h * (terms.tank_outlet ? 1.0 : 1.0 - d.tank.outlet_area / d.tank.area);
    const double tank_l = rho * h / d.tank.area;
    // Tank outlet (seed eq. 1): p1 = a xddot_T - L_T q1', q1 the flow leaving the tank.
    f0 = net.newVariable("flow out of the tank (q_1)");
    q = net.variable(f0);
    p = net.zero();
    p.ud(0) = tank_a;
    p.wd(f0) = -tank_l;
    p1 = p;
  }

  // The chain's station as the elements' StateStation (their ElementKind): the pump records
  // its inlet here.
  class Station final : public detail::StateStation {
   public:
    explicit Station(ChainNetwork& chain)
        : StateStation(chain.net, chain.q, chain.p, chain.rho, chain.terms), chain_(chain) {}
    int pumpInlet(const Expr& inlet_pressure, const Expr& inlet_flow) override {
      chain_.p_pin = inlet_pressure;
      chain_.q_pin = inlet_flow;
      return static_cast<int>(kPumpInput);
    }

   private:
    ChainNetwork& chain_;
  };

  void addElement(const Element& e, const DuctMotion& motion, const std::string& tag) {
    if (motion.joint_area != 0.0) {  // the relative flow gains A (xdot_new - xdot_old)
      q.u(motion.column) += motion.joint_area;
      q.u(motion.joint_from) -= motion.joint_area;
    }
    Station station(*this);
    detail::addStateSpace(station, e, motion, tag);
  }

  // Chamber: q_c = (tau/K) p_c' + p_c / K, and nothing flows further.
  void chamber() {
    const double k_chamber = rho * d.chamber.cstar / d.chamber.throat_area;
    detail::ensurePurePressure(net, p, "in the chamber");
    pc = p;
    Expr last = q;
    last.subtractDerivative(d.chamber.time_lag / k_chamber, p);
    last.subtract(1.0 / k_chamber, p);
    net.addRow(last);
  }

  const FeedSystemDescription& d;
  double rho;
  KinematicsTerms terms;
  DescriptorNetwork net;
  Eigen::Index f0 = 0;  // q_1, the flow out of the tank
  Expr q, p;            // at the current station
  Expr p1, p_pin, q_pin, pc;
};

// The whole chain as the network; throws InternalError if rows and variables disagree.
void assembleChain(const FeedSystem& feed, ChainNetwork& chain) {
  const FeedSystemDescription& d = feed.description();
  chain.tankOutlet();
  for (std::size_t i = 0; i < d.feedline.size(); ++i) {
    chain.addElement(d.feedline[i], feed.elementMotion(i), fmt::format("feedline[{}]", i));
  }
  chain.chamber();
}

// Outputs F1..F4 (seed eqs 4-7).
Outputs chainOutputs(const FeedSystem& feed, const ChainNetwork& chain) {
  const FeedSystemDescription& d = chain.d;
  const double rho = chain.rho;
  const double h = d.tank.liquid_height;
  const Eigen::Index nv = chain.net.vars_;
  const int np = feed.parallelPumps();
  const PumpElement& pump = std::get<PumpElement>(d.feedline[feed.pumpIndex()]);
  Outputs o(4, nv, chain.net.inputs_);
  const auto addOutput = [&](int row, double k_w, const Expr& x) { o.add(row, k_w, x); };
  // F1 = rho h (q1' + A_1 xdot_T'): q1 is the pure variable f0.
  o.cd(0, chain.f0) += rho * h;
  if (!chain.terms.tank_outlet) o.dd(0, 0) += rho * h * d.tank.outlet_area;
  addOutput(1, d.tank.outlet_area, chain.p1);  // F2
  detail::ElementKind<PumpElement>::stateSpaceForce(o, 2, np, pump, rho, chain.p_pin, chain.q_pin,
                                                    !chain.terms.pump_momentum, kPumpInput);  // F3
  addOutput(3, d.engines * d.chamber.throat_area * d.chamber.thrust_coefficient, chain.pc);   // F4
  return o;
}

// The descriptor system E w' = A w + B u + B1 u', and its variables split into differential
// ones dv (their rate appears) and algebraic ones av.
struct Descriptor {
  Eigen::MatrixXd e, a, b, b1;
  Indices dv, av;
};

Descriptor descriptorOf(const DescriptorNetwork& net) {
  const Eigen::Index nv = net.vars_;
  Descriptor sys;
  sys.e = net.e_.topLeftCorner(nv, nv);
  sys.a = net.a_.topLeftCorner(nv, nv);
  sys.b = net.b_.topRows(nv);
  sys.b1 = net.b1_.topRows(nv);
  for (Eigen::Index j = 0; j < nv; ++j) (sys.e.col(j).isZero(0.0) ? sys.av : sys.dv).push_back(j);
  return sys;
}

// The rows with a rate, T applied to them, stacked over the rows without one.
void transformRows(Eigen::MatrixXd& m, const Eigen::MatrixXd& t, const Indices& with_rate,
                   const Indices& without_rate) {
  const Eigen::Index m_rows = static_cast<Eigen::Index>(with_rate.size());
  const Eigen::MatrixXd top = t * pick(m, with_rate, allIndices(m.cols()));
  Eigen::MatrixXd out(m.rows(), m.cols());
  out.topRows(m_rows) = top;
  for (std::size_t k = 0; k < without_rate.size(); ++k) {
    out.row(m_rows + static_cast<Eigen::Index>(k)) = m.row(without_rate[k]);
  }
  m = out;
}

// The row transform of the compression: the rows kept (a maximal independent set of rate
// rows, column-pivoted QR of the equilibrated E_d^T) unchanged; each other rate row minus
// the combination of kept rows that cancels its rates (only the rows of its own cut set
// enter: no row mixes equations of other parts of the network or of other scales).
Eigen::MatrixXd compressionTransform(const Eigen::MatrixXd& es, const Eigen::VectorXd& row_scale,
                                     const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr,
                                     Eigen::Index nd) {
  const Eigen::Index m_rows = es.rows();
  const Eigen::VectorXi& order = qr.colsPermutation().indices();
  Eigen::MatrixXd kept_t(nd, nd);  // columns: the kept rows of es
  for (Eigen::Index k = 0; k < nd; ++k) kept_t.col(k) = es.row(order(k)).transpose();
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(m_rows, m_rows);
  for (Eigen::Index k = 0; k < nd; ++k) t(k, order(k)) = 1.0;
  if (m_rows == nd) return t;
  Eigen::MatrixXd rhs(nd, m_rows - nd);
  for (Eigen::Index r = nd; r < m_rows; ++r) rhs.col(r - nd) = es.row(order(r)).transpose();
  const Eigen::MatrixXd c = Eigen::FullPivLU<Eigen::MatrixXd>(kept_t).solve(rhs);
  for (Eigen::Index r = nd; r < m_rows; ++r) {
    t(r, order(r)) = row_scale(order(r));
    for (Eigen::Index k = 0; k < nd; ++k) t(r, order(k)) = -c(k, r - nd) * row_scale(order(k));
  }
  return t;
}

// Row compression: inertances in series through a node without compliance put the same
// rates in several rows (an inductor cut set). T (compressionTransform) turns E_d into
// [E_1; 0]: the first r rows are differential, the others algebraic (the node pressure is
// then the algebraic unknown of the cut set). Returns the rank r of the rate block; sys is
// transformed only when r is the number of differential variables.
Eigen::Index compressRows(Descriptor& sys) {
  const Eigen::Index nv = sys.e.rows();
  const Eigen::Index nd = static_cast<Eigen::Index>(sys.dv.size());
  Indices with_rate, without_rate;
  for (Eigen::Index i = 0; i < nv; ++i)
    (sys.e.row(i).isZero(0.0) ? without_rate : with_rate).push_back(i);
  const Eigen::Index m_rows = static_cast<Eigen::Index>(with_rate.size());
  Eigen::MatrixXd es = pick(sys.e, with_rate, sys.dv);
  Eigen::VectorXd row_scale(m_rows);
  for (Eigen::Index i = 0; i < m_rows; ++i) row_scale(i) = 1.0 / es.row(i).cwiseAbs().maxCoeff();
  es = row_scale.asDiagonal() * es;
  Eigen::VectorXd col_scale = Eigen::VectorXd::Ones(nd);
  for (Eigen::Index j = 0; j < nd; ++j) col_scale(j) = 1.0 / es.col(j).cwiseAbs().maxCoeff();
  es = es * col_scale.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(es);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) {
    if (sv(i) > Tolerances::kRateRankRelative * sv(0)) ++rank;
  }
  if (rank != nd) return rank;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(es.transpose());
  const Eigen::MatrixXd t = compressionTransform(es, row_scale, qr, nd);
  transformRows(sys.e, t, with_rate, without_rate);
  transformRows(sys.a, t, with_rate, without_rate);
  transformRows(sys.b, t, with_rate, without_rate);
  transformRows(sys.b1, t, with_rate, without_rate);
  sys.e.bottomRows(nv - rank).setZero();  // zero up to round-off by construction
  return rank;
}

// x_d' = Ahat x_d + Bhat u + B1hat u' with x_a = X_ad x_d + X_au u + X_au' u'.
struct Reduced {
  Eigen::MatrixXd ahat, bhat, b1hat;
  Eigen::MatrixXd xad, xau, xau1;
};

// Eliminates the algebraic variables from the compressed system (the first `rank` rows
// differential); false when A_aa is singular.
bool eliminateAlgebraic(const Descriptor& sys, Eigen::Index rank, Reduced& r) {
  const Eigen::Index nv = sys.e.rows();
  const Eigen::Index nd = static_cast<Eigen::Index>(sys.dv.size());
  const Eigen::Index ni = sys.b.cols();
  const Indices all_b = allIndices(ni);
  Indices dr, ar;
  for (Eigen::Index i = 0; i < nv; ++i) (i < rank ? dr : ar).push_back(i);
  const Eigen::MatrixXd edd = pick(sys.e, dr, sys.dv);
  const Eigen::MatrixXd aaa = pick(sys.a, ar, sys.av);
  if (!isNonsingular(aaa)) return false;
  const Eigen::MatrixXd add = pick(sys.a, dr, sys.dv), ada = pick(sys.a, dr, sys.av);
  const Eigen::MatrixXd aad = pick(sys.a, ar, sys.dv);
  const Eigen::MatrixXd bd = pick(sys.b, dr, all_b), ba = pick(sys.b, ar, all_b);
  const Eigen::MatrixXd b1d = pick(sys.b1, dr, all_b), b1a = pick(sys.b1, ar, all_b);
  // x_a = -A_aa^-1 (A_ad x_d + B_a u + B1_a u').
  Eigen::MatrixXd rhs(static_cast<Eigen::Index>(ar.size()), aad.cols() + 2 * ni);
  rhs << aad, ba, b1a;
  const Eigen::MatrixXd xa = -solveScaled(aaa, rhs);  // [X_ad, X_au, X_au']
  r.xad = xa.leftCols(nd);
  r.xau = xa.middleCols(nd, ni);
  r.xau1 = xa.rightCols(ni);
  // E_dd x_d' = (A_dd + A_da X_ad) x_d + (B_d + A_da X_au) u + (B1_d + A_da X_au') u'.
  Eigen::MatrixXd rhs2(nd, nd + 2 * ni);
  rhs2 << add + ada * r.xad, bd + ada * r.xau, b1d + ada * r.xau1;
  const Eigen::MatrixXd sol = solveScaled(edd, rhs2);
  r.ahat = sol.leftCols(nd);
  r.bhat = sol.middleCols(nd, ni);
  r.b1hat = sol.rightCols(ni);
  return true;
}

// Outputs in x_d: F = Chat x_d + Dhat u + D1hat u'; then the shift z = x_d - B1hat u:
// z' = A z + (A B1hat + Bhat) u; F = C z + (Dhat + C B1hat) u + D1 u'.
void stateSpaceModel(const Outputs& o, const Descriptor& sys, const Reduced& r,
                     LumpedStateSpace& m) {
  const Indices out_rows = allIndices(o.cw.rows());
  const Eigen::MatrixXd cwd = pick(o.cw, out_rows, sys.dv), cwa = pick(o.cw, out_rows, sys.av);
  const Eigen::MatrixXd cdd = pick(o.cd, out_rows, sys.dv);
  const Eigen::MatrixXd chat = cwd + cwa * r.xad + cdd * r.ahat;
  const Eigen::MatrixXd dhat = o.du + cwa * r.xau + cdd * r.bhat;
  const Eigen::MatrixXd d1hat = o.dd + cwa * r.xau1 + cdd * r.b1hat;
  m.A = r.ahat;
  m.B = r.ahat * r.b1hat + r.bhat;
  m.C = chat;
  m.D = dhat + chat * r.b1hat;
  m.D1 = d1hat;
}

bool outputNeedsAlgebraicRate(const Outputs& o, const Descriptor& sys) {
  for (Eigen::Index j : sys.av) {
    if (!o.cd.col(j).isZero(0.0)) return true;
  }
  return false;
}

StateSpaceResult unsupported(const std::string& why) {
  return detail::failedStateSpace(StateSpaceStatus::kUnsupportedTopology,
                                  "the state-space route cannot represent this chain: " + why +
                                      " (R(s) from the chain is still valid)");
}

}  // namespace

namespace detail {

void ensurePurePressure(DescriptorNetwork& net, Expr& p, const std::string& name) {
  if (!p.pure()) p = net.materialize(p, "pressure " + name);
}

void seriesImpedance(DescriptorNetwork& net, Expr& q, Expr& p, double r, double l,
                     const std::string& name) {
  if (r == 0.0 && l == 0.0) return;
  if (!q.pure()) q = net.materialize(q, "flow through " + name);
  Expr drop = net.zero();
  drop.subtract(-r, q);            // + r q
  drop.subtractDerivative(-l, q);  // + l q'
  p.subtract(1.0, drop);
}

void shuntCompliance(DescriptorNetwork& net, Expr& q, Expr& p, double c, const std::string& name) {
  ensurePurePressure(net, p, name);
  q.subtractDerivative(c, p);
}

DescriptorNetwork::DescriptorNetwork(Eigen::Index max_vars, Eigen::Index inputs)
    : n_(max_vars),
      inputs_(inputs),
      e_(Eigen::MatrixXd::Zero(max_vars, max_vars)),
      a_(Eigen::MatrixXd::Zero(max_vars, max_vars)),
      b_(Eigen::MatrixXd::Zero(max_vars, inputs)),
      b1_(Eigen::MatrixXd::Zero(max_vars, inputs)) {}

Eigen::Index DescriptorNetwork::newVariable(std::string name) {
  if (vars_ >= n_) throw InternalError("state-space: variable bound exceeded");
  names_.push_back(std::move(name));
  return vars_++;
}

Expr DescriptorNetwork::variable(Eigen::Index v) const {
  Expr x(n_, inputs_);
  x.w(v) = 1.0;
  return x;
}

void DescriptorNetwork::addRow(const Expr& x) {
  if (rows_ >= n_) throw InternalError("state-space: row bound exceeded");
  e_.row(rows_) = -x.wd.transpose();
  a_.row(rows_) = x.w.transpose();
  b_.row(rows_) = x.u.transpose();
  b1_.row(rows_) = x.ud.transpose();
  ++rows_;
}

Expr DescriptorNetwork::materialize(const Expr& x, std::string name) {
  const Eigen::Index v = newVariable(std::move(name));
  Expr row = x;
  row.w(v) -= 1.0;
  addRow(row);
  return variable(v);
}

void DescriptorNetwork::substitute(Eigen::Index v, const Expr& by) {
  for (Eigen::Index r = 0; r < rows_; ++r) {
    const double k = a_(r, v);
    const double kd = e_(r, v);  // e = -wd
    a_(r, v) = 0.0;
    e_(r, v) = 0.0;
    a_.row(r) += k * by.w.transpose();
    b_.row(r) += k * by.u.transpose();
    e_.row(r) += kd * by.w.transpose();
    b1_.row(r) -= kd * by.u.transpose();
  }
  Expr gone = variable(v);
  addRow(gone);
}

Outputs::Outputs(Eigen::Index rows, Eigen::Index vars, Eigen::Index inputs)
    : cw(Eigen::MatrixXd::Zero(rows, vars)),
      cd(Eigen::MatrixXd::Zero(rows, vars)),
      du(Eigen::MatrixXd::Zero(rows, inputs)),
      dd(Eigen::MatrixXd::Zero(rows, inputs)) {}

void Outputs::add(Eigen::Index row, double k, const Expr& x) {
  const Eigen::Index nv = cw.cols();
  cw.row(row) += k * x.w.head(nv).transpose();
  cd.row(row) += k * x.wd.head(nv).transpose();
  du.row(row) += k * x.u.transpose();
  dd.row(row) += k * x.ud.transpose();
}

StateSpaceResult failedStateSpace(StateSpaceStatus status, std::string message) {
  StateSpaceResult result;
  result.status = status;
  result.message = std::move(message);
  return result;
}

StateSpaceResult reduceDescriptor(const DescriptorNetwork& net, const Outputs& outputs) {
  if (net.rows_ != net.vars_) {
    throw InternalError(fmt::format("state-space: {} rows for {} variables", net.rows_, net.vars_));
  }
  Descriptor sys = descriptorOf(net);
  if (outputNeedsAlgebraicRate(outputs, sys)) {
    return unsupported("an output needs the rate of an algebraic variable");
  }
  const Eigen::Index nd = static_cast<Eigen::Index>(sys.dv.size());
  const Eigen::Index rank = compressRows(sys);
  if (rank != nd) {
    return unsupported(
        fmt::format("{} independent differential equations for {} states", rank, nd));
  }
  Reduced reduced;
  if (!eliminateAlgebraic(sys, rank, reduced)) {
    return unsupported(
        "a node without compliance joins only inertive branches (inductor cut set) that the "
        "reduction could not resolve");
  }
  StateSpaceResult result;
  stateSpaceModel(outputs, sys, reduced, result.model);
  for (Eigen::Index j : sys.dv) {
    result.model.states.push_back(net.names_[static_cast<std::size_t>(j)]);
  }
  return result;
}

ModesSummary modesOf(const StateSpaceResult& ss) {
  ModesSummary summary;
  if (ss.status != StateSpaceStatus::kOk) {
    summary.status = ss.status == StateSpaceStatus::kNotLumped ? ModesStatus::kNotLumped
                                                               : ModesStatus::kUnsupportedTopology;
    summary.message = ss.message;
    return summary;
  }
  Eigen::MatrixXd a = ss.model.A;
  if (a.rows() == 0) return summary;
  (void)balanceInPlace(a);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, false);
  if (solver.info() != Eigen::Success) {
    summary.status = ModesStatus::kEigenSolverFailed;
    summary.message = "the eigenvalue solver did not converge";
    return summary;
  }
  const Eigen::VectorXcd& lambda = solver.eigenvalues();
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    const Complex s = lambda(i);
    if (s.imag() < 0.0) continue;  // listed with its conjugate
    PropulsionMode m;
    m.eigenvalue = s;
    m.frequency_hz = hzFromRadPerSecond(s.imag());
    m.natural_frequency_hz = hzFromRadPerSecond(std::abs(s));
    m.damping_ratio = std::abs(s) > 0.0 ? -s.real() / std::abs(s) : 0.0;
    summary.modes.push_back(m);
  }
  std::sort(summary.modes.begin(), summary.modes.end(),
            [](const PropulsionMode& x, const PropulsionMode& y) {
              return x.natural_frequency_hz < y.natural_frequency_hz;
            });
  return summary;
}

}  // namespace detail

MatrixXcd LumpedStateSpace::evaluate(Complex s) const {
  const Eigen::Index n = A.rows();
  MatrixXcd r = D.cast<Complex>() + s * D1.cast<Complex>();
  if (n == 0) return r;
  const Eigen::MatrixXcd m = s * Eigen::MatrixXcd::Identity(n, n) - A.cast<Complex>();
  const Eigen::MatrixXcd x = m.partialPivLu().solve(B.cast<Complex>());
  r += C.cast<Complex>() * x;
  return r;
}

StateSpaceResult lumpedStateSpace(const FeedSystem& feed) {
  if (!feed.isLumped()) {
    return detail::failedStateSpace(
        StateSpaceStatus::kNotLumped,
        "the state-space route needs a lumped chain: the model has a distributed line, a "
        "chamber delay or a measured element (R(s) from the chain is still available)");
  }
  ChainNetwork chain(feed.description(), feed.kinematicsTerms(), feed.velocityColumns());
  assembleChain(feed, chain);
  StateSpaceResult result = detail::reduceDescriptor(chain.net, chainOutputs(feed, chain));
  if (result.status == StateSpaceStatus::kOk) {
    result.force_nodes = feed.forceNodes();
    result.velocity_nodes = feed.velocityNodes();
  }
  return result;
}

std::string ModesSummary::briefReport() const {
  if (status != ModesStatus::kOk) return "propulsion-only modes: not available: " + message;
  std::string text = fmt::format("{} propulsion-only mode(s)", modes.size());
  for (std::size_t i = 0; i < modes.size() && i < 6; ++i) {
    text += fmt::format("{} {:.4g} Hz (zeta {:.3g})", i == 0 ? ":" : ",",
                        modes[i].natural_frequency_hz, modes[i].damping_ratio);
  }
  if (modes.size() > 6) text += ", ...";
  return text;
}

std::string ModesSummary::fullReport() const {
  if (status != ModesStatus::kOk) return briefReport() + "\n";
  std::string text = fmt::format("{:>4}  {:>14}  {:>14}  {:>12}  {:>12}  {:>10}\n", "mode",
                                 "sigma (1/s)", "omega (rad/s)", "f (Hz)", "f_n (Hz)", "zeta");
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const PropulsionMode& m = modes[i];
    text += fmt::format("{:>4}  {:>14.6g}  {:>14.6g}  {:>12.6g}  {:>12.6g}  {:>10.4g}\n", i + 1,
                        m.eigenvalue.real(), m.eigenvalue.imag(), m.frequency_hz,
                        m.natural_frequency_hz, m.damping_ratio);
  }
  return text;
}

ModesSummary propulsionModes(const FeedSystem& feed) {
  return detail::modesOf(lumpedStateSpace(feed));
}

}  // namespace lvstab::propulsion
