// lvstab — feed-system model and velocity impedance R(s) (seed 000, eqs 1-8).
#include "lvstab/propulsion/feed_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/LU>

#include "element_registry_internal.h"
#include "lvstab/core/numeric.h"

namespace lvstab::propulsion {

using namespace detail;  // NOLINT(google-build-using-namespace): this module's own steps

namespace {

// The velocity columns of the tank node and of the pump node (VelocityColumn), and the
// force rows F1..F4 (ForceRow).
constexpr int kTankColumn = static_cast<int>(VelocityColumn::kTank);
constexpr int kPumpColumn = static_cast<int>(VelocityColumn::kPump);
constexpr Eigen::Index kForceRows = 4;

std::string where(std::size_t index, const Element& e) {
  return fmt::format("feedline[{}] ({})", index, elementTypeName(e));
}

}  // namespace

namespace detail {

Complex sweepQuotient(Complex num, Complex den) { return num / den; }

void requirePositive(double value, const std::string& what) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InputError(fmt::format("{}: expected a positive number, found {}", what, value));
  }
}
void requireNonNegative(double value, const std::string& what) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw InputError(fmt::format("{}: expected a number >= 0, found {}", what, value));
  }
}

/// Scales of the feed system (s) farther apart than this many decades: ill-conditioned (a
/// physical feed system spans about 3; 1e-300 m/s wave speeds span 300).
constexpr double kMaxTimeScaleDecades = 30.0;

/// Throws InputError "ill-conditioned: the model's scales span N decades" when the time
/// scales of the elements, or a derived parameter, cannot be represented together.
void checkScaleSpan(const std::vector<TimeScale>& scales) {
  const TimeScale* lo = nullptr;
  const TimeScale* hi = nullptr;
  for (const TimeScale& t : scales) {
    if (!(t.seconds > 0.0) || !std::isfinite(t.seconds)) {
      throw InputError(
          fmt::format("ill-conditioned: the time scale {} is {} s, which overflows or "
                      "underflows; check these values",
                      t.what, t.seconds));
    }
    if (!lo || t.seconds < lo->seconds) lo = &t;
    if (!hi || t.seconds > hi->seconds) hi = &t;
  }
  if (!lo) return;
  const double decades = std::log10(hi->seconds / lo->seconds);
  if (decades > kMaxTimeScaleDecades) {
    throw InputError(fmt::format(
        "ill-conditioned: the model's scales span {:.0f} decades (time scales from "
        "{:.3g} s, {}, to {:.3g} s, {}; at most {:.0f} decades can be resolved together); check "
        "these values",
        decades, lo->seconds, lo->what, hi->seconds, hi->what, kMaxTimeScaleDecades));
  }
}

}  // namespace detail

namespace {

/// The time scales of the feed system's elements: each line's length / wave speed, the
/// chamber lag and delay, an accumulator's R C and sqrt(L C). Elements with a non-positive
/// length or wave speed are skipped (their own checks name them).
std::vector<TimeScale> timeScales(const FeedSystemDescription& d) {
  std::vector<TimeScale> scales;
  if (d.chamber.time_lag > 0.0)
    scales.push_back({d.chamber.time_lag, "propulsion.chamber.time_lag"});
  if (d.chamber.delay > 0.0) scales.push_back({d.chamber.delay, "propulsion.chamber.delay"});
  for (std::size_t i = 0; i < d.feedline.size(); ++i) {
    collectTimeScales(d.feedline[i], "propulsion." + where(i, d.feedline[i]), scales);
  }
  return scales;
}

}  // namespace

std::string elementTypeName(const Element& element) {
  return std::string(elementKindName(static_cast<int>(element.index())));
}

struct FeedSystem::Prepared {
  int kind = 0;           // index of the Element alternative
  int count = 1;          // segments (line) or branches (junction)
  double c[6] = {};       // per-kind coefficients (see below)
  std::size_t index = 0;  // position in feedline() (measured elements read their table)
};

FeedSystem::~FeedSystem() = default;
FeedSystem::FeedSystem(const FeedSystem& other) = default;
FeedSystem::FeedSystem(FeedSystem&& other) noexcept = default;
FeedSystem& FeedSystem::operator=(const FeedSystem& other) = default;
FeedSystem& FeedSystem::operator=(FeedSystem&& other) noexcept = default;

namespace {

void checkScalars(const FeedSystemDescription& d) {
  requirePositive(d.density, "propulsion.density");
  if (d.engines < 1) {
    throw InputError(
        fmt::format("propulsion.engines: expected an integer >= 1, found {}", d.engines));
  }
  requirePositive(d.tank.liquid_height, "propulsion.tank.liquid_height");
  requirePositive(d.tank.area, "propulsion.tank.area");
  requirePositive(d.tank.outlet_area, "propulsion.tank.outlet_area");
  if (d.tank.outlet_area > d.tank.area) {
    throw InputError(fmt::format(
        "propulsion.tank.outlet_area: expected at most the tank area {} m^2, found {} m^2",
        d.tank.area, d.tank.outlet_area));
  }
  requirePositive(d.chamber.cstar, "propulsion.chamber.cstar");
  requirePositive(d.chamber.throat_area, "propulsion.chamber.throat_area");
  requirePositive(d.chamber.thrust_coefficient, "propulsion.chamber.thrust_coefficient");
  requireNonNegative(d.chamber.time_lag, "propulsion.chamber.time_lag");
  requireNonNegative(d.chamber.delay, "propulsion.chamber.delay");
}

}  // namespace

namespace detail {

/// The first derived parameter of the element that overflows, as the problem ("" if none).
std::string overflowProblem(const Coefficients& k, const std::string& w) {
  for (double c : k.c) {
    if (!std::isfinite(c)) {
      return fmt::format(
          "{}: ill-conditioned: a derived parameter of the element overflows ({}); check its "
          "values and propulsion.density",
          w, c);
    }
  }
  return "";
}

}  // namespace detail

FeedSystem::FeedSystem(FeedSystemDescription description) : description_(std::move(description)) {
  const FeedSystemDescription& d = description_;
  const double rho = d.density;
  checkScalars(d);

  int pumps = 0;
  long long branches_total = 1;
  std::string overflow;
  checkScaleSpan(timeScales(d));  // before anything is derived from the scales
  prepared_.reserve(d.feedline.size());
  for (std::size_t i = 0; i < d.feedline.size(); ++i) {
    Element& e = description_.feedline[i];
    const std::string w = "propulsion." + where(i, e);
    const Coefficients k = prepareElement(e, PrepareContext{rho, d.auto_segments_fmax_hz}, w);
    Prepared p;
    p.kind = static_cast<int>(e.index());
    p.index = i;
    p.count = k.count;
    std::copy(std::begin(k.c), std::end(k.c), std::begin(p.c));
    if (detail::isTranscendental(e)) transcendental_ = true;
    if (isTabulated(e)) measured_ = true;
    branches_total *= k.branches;
    if (pumps == 0) parallel_pumps_ *= k.branches;
    if (isPump(e)) {
      ++pumps;
      pump_index_ = i;
    }
    if (overflow.empty()) overflow = overflowProblem(k, w);
    prepared_.push_back(p);
  }
  if (!overflow.empty()) throw InputError(overflow);
  if (pumps != 1) {
    throw InputError(fmt::format(
        "propulsion.feedline: expected exactly one pump element (the pump velocity is the "
        "second column of R(s)), found {}",
        pumps));
  }
  if (branches_total != d.engines) {
    throw InputError(fmt::format(
        "propulsion.engines: {} engines, but the junctions of the feedline split the flow into "
        "{} branch(es); the product of the junction branches must equal the number of engines",
        d.engines, branches_total));
  }
  if (d.chamber.delay > 0.0) transcendental_ = true;

  const KinematicsTerms terms = kinematicsTerms();
  tank_a_ = rho * d.tank.liquid_height *
            (terms.tank_outlet ? 1.0 : 1.0 - d.tank.outlet_area / d.tank.area);
  tank_b_ = rho * d.tank.liquid_height / d.tank.area;
  f1_area_ = terms.tank_outlet ? 0.0 : d.tank.outlet_area;
  pump_injection_ =
      terms.node_joints ? 0.0 : std::get<PumpElement>(d.feedline[pump_index_]).inlet_area;
  pump_velocity_term_ = terms.pump_momentum ? 0.0 : 1.0;
  chamber_k_ = rho * d.chamber.cstar / d.chamber.throat_area;
  prepareMotion();
}

void FeedSystem::prepareColumns() {
  const FeedSystemDescription& d = description_;
  if (!d.element_nodes.empty() && d.element_nodes.size() != d.feedline.size()) {
    throw InputError(fmt::format("propulsion: {} element nodes for {} feedline elements",
                                 d.element_nodes.size(), d.feedline.size()));
  }
  velocity_nodes_ = {tankNode(), pumpNode()};
  if (d.kinematics == Kinematics::kSeed) return;  // the seed's ducts do not move
  std::vector<std::string> others;
  for (std::size_t i = 0; i < d.element_nodes.size(); ++i) {
    const std::string& node = d.element_nodes[i];
    if (i == pump_index_ || node.empty() || node == tankNode() || node == pumpNode()) continue;
    if (std::find(others.begin(), others.end(), node) == others.end()) others.push_back(node);
  }
  if (!d.node_order.empty()) {
    const auto rank = [&](const std::string& node) {
      const auto it = std::find(d.node_order.begin(), d.node_order.end(), node);
      if (it == d.node_order.end()) {
        throw InputError(
            fmt::format("propulsion.feedline: node '{}' is not a node of the structure", node));
      }
      return it - d.node_order.begin();
    };
    for (const std::string& node : others) (void)rank(node);  // each must be a structural node
    std::stable_sort(others.begin(), others.end(),
                     [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  }
  velocity_nodes_.insert(velocity_nodes_.end(), others.begin(), others.end());
}

void FeedSystem::prepareMotion() {
  const FeedSystemDescription& d = description_;
  motion_.assign(d.feedline.size(), DuctMotion{});
  prepareColumns();
  const KinematicsTerms terms = kinematicsTerms();
  if (!terms.node_joints && !terms.inertial_pressure) return;
  const double rho = d.density;
  int current = 0;  // the tank outlet moves with the tank node
  double duct_area = d.tank.outlet_area;
  for (std::size_t i = 0; i < d.feedline.size(); ++i) {
    const Element& e = d.feedline[i];
    DuctMotion& m = motion_[i];
    m.column = columnOf(i);
    const double inlet = inletArea(e) > 0.0 ? inletArea(e) : duct_area;
    if (m.column != current && terms.node_joints) {
      m.joint_area = inlet;
      m.joint_from = current;
      current = m.column;
    }
    if (terms.inertial_pressure) m.inertial_mass = inertialMass(e, rho);  // else the seed's form
    duct_area = inlet;  // a duct's own area, else the area before a point element
  }
}

int FeedSystem::columnOf(std::size_t index) const {
  const int by_rule = index < pump_index_ ? kTankColumn : kPumpColumn;
  if (index == pump_index_ || description_.element_nodes.empty()) return by_rule;
  const std::string& node = description_.element_nodes[index];
  if (node.empty() || (tankNode() == pumpNode() && node == tankNode())) return by_rule;
  if (node == tankNode()) return kTankColumn;
  if (node == pumpNode()) return kPumpColumn;
  const auto it = std::find(velocity_nodes_.begin() + 2, velocity_nodes_.end(), node);
  return it == velocity_nodes_.end() ? by_rule : static_cast<int>(it - velocity_nodes_.begin());
}

const std::string& FeedSystem::elementNode(std::size_t index) const {
  if (index >= description_.feedline.size()) {
    throw InputError(fmt::format("elementNode: index {} out of range (0..{})", index,
                                 description_.feedline.size()));
  }
  const int column = columnOf(index);
  if (description_.kinematics == Kinematics::kSeed) return column == 0 ? tankNode() : pumpNode();
  return velocity_nodes_[static_cast<std::size_t>(column)];
}

std::vector<std::string> FeedSystem::forceNodes() const {
  return {tankNode(), tankNode(), pumpNode(), chamberNode()};
}

CouplingDofs couplingDofs(const FeedSystem& feed,
                          const std::function<Eigen::Index(const std::string&)>& dof_of) {
  std::vector<Eigen::Index> rows;
  std::vector<Eigen::Index> columns;
  for (const std::string& node : feed.forceNodes()) rows.push_back(dof_of(node));
  for (const std::string& node : feed.velocityNodes()) columns.push_back(dof_of(node));
  return CouplingDofs(std::move(rows), std::move(columns));
}

const std::vector<std::string>& FeedSystem::forceNames() {
  static const std::vector<std::string> names = {"F1 tank momentum", "F2 tank pressure", "F3 pump",
                                                 "F4 thrust"};
  return names;
}

KinematicsTerms FeedSystem::kinematicsTerms() const {
  return description_.kinematics == Kinematics::kSeed ? KinematicsTerms::none()
                                                      : description_.relative_terms;
}

std::string kinematicsName(Kinematics kinematics) {
  return kinematics == Kinematics::kSeed ? "seed" : "relative";
}

const std::string& FeedSystem::pumpNode() const {
  return std::get<PumpElement>(description_.feedline[pump_index_]).node;
}

Matrix2cd FeedSystem::transfer(const Prepared& e, Complex s) const {
  const Matrix2cd t = isTabulatedKind(e.kind) ? tabulatedTransfer(description_.feedline[e.index], s,
                                                                  "feedline", e.index)
                                              : Matrix2cd::Identity().eval();
  return kindTransfer(SweepElement{e.kind, e.count, e.c, motion_[e.index], t, kPumpColumn, 0.0}, s);
}

Matrix2cd FeedSystem::elementTransferMatrix(std::size_t index, Complex s) const {
  if (index >= prepared_.size()) {
    throw InputError(fmt::format("elementTransferMatrix: index {} out of range (0..{})", index,
                                 prepared_.size()));
  }
  return transfer(prepared_[index], s);
}

Matrix2cd FeedSystem::chainTransferMatrix(Complex s) const {
  Matrix2cd t = Matrix2cd::Identity();
  for (const Prepared& e : prepared_) t = (transfer(e, s) * t).eval();
  return t;
}

Complex FeedSystem::characteristicFunction(Complex s) const {
  const Matrix2cd t = chainTransferMatrix(s);
  const Complex zc = chamberImpedance(s);
  return zc * t(1, 1) - t(0, 1) - s * tank_b_ * (zc * t(1, 0) - t(0, 0));
}

Complex FeedSystem::chamberImpedance(Complex s) const {
  Complex z = chamber_k_ / (1.0 + description_.chamber.time_lag * s);
  if (description_.chamber.delay > 0.0) z *= std::exp(-s * description_.chamber.delay);
  return z;
}

Vector2cd FeedSystem::pumpMotionVector(Complex s) const {
  const Prepared& pump = prepared_[pump_index_];
  const Complex zp = pump.c[0] + s * pump.c[1];
  Vector2cd e(-pump.c[4] * zp, Complex(pump.c[4], 0.0));
  for (std::size_t i = pump_index_ + 1; i < prepared_.size(); ++i) {
    e = (transfer(prepared_[i], s) * e).eval();
  }
  return e;
}

namespace {

// ---- the forces: the numbers of seed eqs 4-7 and the stations where the sweeps meet.
struct ForceCoefficients {
  double rho;
  double rho_h;        // rho h_T
  double outlet_area;  // A_1
  double ap;           // A_p
  double qs;           // Q_s
  double np;           // parallel pumps
  double thrust;       // engines A_t C_F
  // Seed eq. 6 has rho Q_s (2 q_pin / A_p + xdot_pump); the consistent momentum flux is
  // 2 rho Q_s q_rel / A_p with q_rel relative to the pump (the chain's q under kRelative).
  double pump_velocity_term;
  double tank_a;   // rho h_T (1 - A_1/A_T) (seed), rho h_T (relative)
  double tank_b;   // rho h_T / A_T
  double f1_area;  // A_1 in F1 (seed), 0 (relative)
};

// The chain's flows and pressures where the sweeps meet: the tank outlet (q_1), the pump
// inlet and the chamber; F1..F4 from them per unit velocity of each column of the block
// (column 0 is the tank node, column 1 the pump node), into r.
void forcesFromSweeps(Complex s, Complex zc, const Downstream& down, const Downstream& down_pin,
                      const Upstream& up, const Upstream& up_pin, const ForceCoefficients& k,
                      MatrixXcd& r) {
  // Tank outlet: p1 = s a xT - s b q1 (seed eq. 1) = Z1 q1 + g1 . x.
  const Complex den1 = down.z + s * k.tank_b;
  const Complex den_pin = up_pin.zu + down_pin.z;
  const Complex den_c = up.zu + zc;
  const int base = down.g.base;
  const int end = std::min(base + kSweepBlock, static_cast<int>(r.cols()));
  for (int col = base; col < end; ++col) {
    const int b = col - base;
    const double xt = col == kTankColumn ? 1.0 : 0.0;
    const double xp = col == kPumpColumn ? 1.0 : 0.0;
    const Complex q1 = (s * k.tank_a * xt - down.g.c[b]) / den1;
    const Complex p1 = s * k.tank_a * xt - s * k.tank_b * q1;
    const Complex q_pin = (up_pin.h.c[b] - down_pin.g.c[b]) / den_pin;
    const Complex p_pin = down_pin.z * q_pin + down_pin.g.c[b];
    const Complex p_c = zc * up.h.c[b] / den_c;
    r(0, col) = k.rho_h * s * (q1 + k.f1_area * xt);  // F1, seed eq. 4
    r(1, col) = k.outlet_area * p1;                   // F2, seed eq. 5
    r(2, col) = ElementKind<PumpElement>::force(k.np, k.ap, k.rho, k.qs, k.pump_velocity_term,
                                                p_pin, q_pin, xp);  // F3, seed eq. 6
    r(3, col) = k.thrust * p_c;                                     // F4, seed eq. 7
  }
}

}  // namespace

MatrixXcd FeedSystem::velocityImpedance(Complex s) const {
  MatrixXcd r(kForceRows, velocityColumns());
  velocityImpedance(s, r);
  return r;
}

void FeedSystem::velocityImpedance(Complex s, MatrixXcd& r) const {
  // Seed eq. 3 solved by two stable sweeps instead of forming T = T_n ... T_1 (whose entries
  // grow like cosh of the electrical length and cancel in the boundary conditions):
  //  * backward, from the chamber: the chain downstream of a station as
  //    p = Z q + sum_j g_j xdot_j;
  //  * forward, from the tank: the chain upstream as p = sum_j h_j xdot_j - Zu q.
  // The two meet at the tank outlet (q_1), at the pump inlet and at the chamber. Under
  // kRelative q is the flow relative to the current duct; the lines' inertial pressures and
  // the joints where the node changes enter g and h (docs/propulsion.md, "Kinematics").
  // The columns are swept kSweepBlock at a time.
  r.resize(kForceRows, velocityColumns());
  const Complex zc = chamberImpedance(s);
  const auto measured = [&](const Prepared& e) {
    return isTabulatedKind(e.kind) ? transfer(e, s) : Matrix2cd::Identity().eval();
  };
  const auto sweepElement = [&](const Prepared& e, const DuctMotion& motion, const Matrix2cd& t) {
    return SweepElement{e.kind,
                        e.count,
                        e.c,
                        motion,
                        t,
                        kPumpColumn,
                        e.index == pump_index_ ? pump_injection_ : 0.0};
  };
  const FeedSystemDescription& d = description_;
  const ForceCoefficients k{d.density,
                            d.density * d.tank.liquid_height,
                            d.tank.outlet_area,
                            prepared_[pump_index_].c[4],
                            std::get<PumpElement>(d.feedline[pump_index_]).steady_flow,
                            static_cast<double>(parallel_pumps_),
                            d.engines * d.chamber.throat_area * d.chamber.thrust_coefficient,
                            pump_velocity_term_,
                            tank_a_,
                            tank_b_,
                            f1_area_};
  for (int base = 0; base < velocityColumns(); base += kSweepBlock) {
    Downstream down{zc, ColumnBlock{base, blockWidth(base, velocityColumns())}};
    Downstream down_pin{};
    for (std::size_t i = prepared_.size(); i-- > 0;) {
      const Prepared& e = prepared_[i];
      const Matrix2cd t = measured(e);
      backwardStep(down, down_pin, sweepElement(e, motion_[i], t), s);
    }
    Upstream up{s * tank_b_, ColumnBlock{base, blockWidth(base, velocityColumns())}};
    up.h.add(kTankColumn, s * tank_a_);
    Upstream up_pin{};
    for (std::size_t i = 0; i < prepared_.size(); ++i) {
      const Prepared& e = prepared_[i];
      const Matrix2cd t = measured(e);
      forwardStep(up, up_pin, sweepElement(e, motion_[i], t), s);
    }
    forcesFromSweeps(s, zc, down, down_pin, up, up_pin, k, r);
  }
}

Matrix2cd elementTransferMatrix(const Element& element, double density, Complex s) {
  // A one-element system (plus a neutral placeholder pump when the element is not a pump)
  // evaluated through the same code as the chain.
  FeedSystemDescription d;
  d.density = density;
  d.engines = 1;
  d.tank = Tank{"tank", 1.0, 1.0, 0.5};
  d.chamber = Chamber{"chamber", 1.0, 1.0, 1.0, 0.0, 0.0};
  d.engines = branchesOf(element);
  if (!isPump(element)) {
    PumpElement placeholder;
    placeholder.node = "pump";
    placeholder.inlet_area = 1.0;
    d.feedline.emplace_back(placeholder);
  }
  d.feedline.push_back(element);
  const FeedSystem f(std::move(d));
  return f.elementTransferMatrix(f.feedline().size() - 1, s);
}

}  // namespace lvstab::propulsion
