// lvstab — asymptotic added mass M_pq = lim_{s -> +inf} R(s)/s (seed eqs 14, 25).
//
// Leading-order analysis: with unit velocities, pressures grow like s (p = s P + O(1)) and
// flows stay bounded (q = Q + O(1/s)). At order s:
//  * an inertance L carries a pressure drop L Q; a resistance carries none;
//  * a compliance, a resistive or capacitive shunt, the cavitation compliance, the chamber
//    (bounded Z_c) and a distributed line (matched impedance as s -> +inf) hold P = 0:
//    they "ground" the order-s network and absorb any flow;
//  * an accumulator with inertance L_a draws Q = P / L_a;
//  * the junction divides Q, the pump gain multiplies P, the pump motion injects A_p.
// Each grounded node gives one equation, each island between grounds one unknown flow.
#include <fmt/format.h>

#include <Eigen/LU>

#include "lvstab/propulsion/feed_system.h"

namespace lvstab::propulsion {

namespace {

// A linear expression in the unknown island flows y and the inputs u (the velocities of the
// columns of R: tank node, pump node, other nodes).
struct Expr {
  Eigen::VectorXd y;
  Eigen::VectorXd u;
  Expr(Eigen::Index n, Eigen::Index columns)
      : y(Eigen::VectorXd::Zero(n)), u(Eigen::VectorXd::Zero(columns)) {}
};

class LeadingOrderNetwork {
 public:
  LeadingOrderNetwork(Eigen::Index max_unknowns, Eigen::Index columns)
      : rows_(Eigen::MatrixXd::Zero(max_unknowns, max_unknowns)),
        rhs_(Eigen::MatrixXd::Zero(max_unknowns, columns)),
        p_(max_unknowns, columns),
        q_(max_unknowns, columns) {}

  // Starts the first island: q = y0, p = a xT - L_T y0 (seed eq. 1 at order s).
  void start(double a, double tank_inertance) {
    island_ = newUnknown();
    q_.y(island_) = 1.0;
    p_.u(0) = a;
    p_.y(island_) = -tank_inertance;
  }
  void seriesInertance(double l) {
    p_.y -= l * q_.y;
    p_.u -= l * q_.u;
  }
  void inductiveShunt(double l) {
    q_.y -= p_.y / l;
    q_.u -= p_.u / l;
  }
  void flowScale(double k) {
    q_.y *= k;
    q_.u *= k;
  }
  void gain(double g) {
    p_.y *= g;
    p_.u *= g;
  }
  void flowSource(double area) { q_.u(static_cast<Eigen::Index>(VelocityColumn::kPump)) += area; }
  // A joint where the duct's node changes: the relative flow gains A (u_to - u_from).
  void joint(double area, int to, int from) {
    q_.u(to) += area;
    q_.u(from) -= area;
  }
  // The inertial pressure rho l xddot of a moving axial duct (order s: rho l u).
  void pressureSource(int column, double rho_l) { p_.u(column) += rho_l; }
  // P = 0 here; a fresh island starts after it (unless `last`).
  void ground(bool last) {
    const Eigen::Index row = equations_++;
    if (p_.y(island_) == 0.0 && p_.u.isZero(0.0)) {
      // No inertance in this island: its flow does not enter any order-s pressure.
      rows_(row, island_) = 1.0;
    } else {
      rows_.row(row) = p_.y.transpose();
      rhs_.row(row) = -p_.u.transpose();
    }
    if (last) return;
    p_ = Expr(p_.y.size(), p_.u.size());
    q_ = Expr(q_.y.size(), q_.u.size());
    island_ = newUnknown();
    q_.y(island_) = 1.0;
  }
  [[nodiscard]] const Expr& pressure() const { return p_; }
  [[nodiscard]] const Expr& flow() const { return q_; }

  // Solves the equations; returns the island flows per unit input (unknowns x columns).
  [[nodiscard]] Eigen::MatrixXd solve() const {
    if (equations_ != unknowns_) {
      throw InternalError(
          fmt::format("leading-order network: {} equations, {} unknowns", equations_, unknowns_));
    }
    Eigen::MatrixXd a = rows_.topLeftCorner(unknowns_, unknowns_);
    Eigen::MatrixXd b = rhs_.topRows(unknowns_);
    // Equilibrate the rows (inertances are 1e4..1e7 kg/m^4).
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double scale = a.row(i).cwiseAbs().maxCoeff();
      if (scale > 0.0) {
        a.row(i) /= scale;
        b.row(i) /= scale;
      }
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    if (!lu.isInvertible()) {
      throw InternalError("leading-order network of the feed line is singular");
    }
    return lu.solve(b);
  }

  static Eigen::VectorXd evaluate(const Expr& e, const Eigen::MatrixXd& y) {
    return (y.transpose() * e.y.head(y.rows())) + e.u;
  }

 private:
  Eigen::Index newUnknown() { return unknowns_++; }
  Eigen::MatrixXd rows_;
  Eigen::MatrixXd rhs_;
  Expr p_;
  Expr q_;
  Eigen::Index unknowns_ = 0;
  Eigen::Index equations_ = 0;
  Eigen::Index island_ = 0;
};

}  // namespace

MatrixXd FeedSystem::asymptoticAddedMass() const {
  const FeedSystemDescription& d = description_;
  Eigen::Index bound = 2;
  for (const Element& e : d.feedline) {
    if (const auto* line = std::get_if<LineElement>(&e)) {
      bound += line->segments;
    } else if (const auto* m = std::get_if<MeasuredElement>(&e)) {
      throw MeasuredElementError(fmt::format(
          "the added mass lim R(s)/s (s -> infinity) is not defined for a model with a "
          "measured element ({}): the table is known only on a band of the imaginary axis; "
          "take M_pq from a rational fit of R(j omega) instead",
          m->source));
    } else {
      bound += 1;
    }
  }
  const Eigen::Index columns = velocityColumns();
  LeadingOrderNetwork net(bound, columns);
  net.start(tank_a_, tank_b_);
  const Expr q1 = net.flow();
  const Expr p1 = net.pressure();
  Expr p_pin(bound, columns);
  const double rho = d.density;
  for (std::size_t i = 0; i < d.feedline.size(); ++i) {
    const Element& e = d.feedline[i];
    const DuctMotion& motion = motion_[i];
    if (motion.joint_area != 0.0) net.joint(motion.joint_area, motion.column, motion.joint_from);
    if (const auto* line = std::get_if<LineElement>(&e)) {
      const double l = rho * (line->length / line->segments) / line->area;
      for (int k = 0; k < line->segments; ++k) {
        net.seriesInertance(l);
        net.pressureSource(motion.column, motion.inertial_mass);
        net.ground(false);  // the segment's compliance
      }
    } else if (std::holds_alternative<DistributedLineElement>(e) ||
               std::holds_alternative<ComplianceElement>(e)) {
      net.ground(false);
    } else if (const auto* acc = std::get_if<AccumulatorElement>(&e)) {
      if (acc->inertance > 0.0) {
        net.inductiveShunt(acc->inertance);
      } else {
        net.ground(false);
      }
    } else if (const auto* j = std::get_if<JunctionElement>(&e)) {
      net.flowScale(1.0 / j->branches);
    } else if (const auto* pump = std::get_if<PumpElement>(&e)) {
      p_pin = net.pressure();
      if (pump->cavitation_compliance > 0.0) net.ground(false);
      net.gain(1.0 + pump->gain);
      net.flowSource(pump_injection_);
      net.seriesInertance(pump->inertance);
    }
  }
  net.ground(true);  // the chamber: bounded Z_c
  const Eigen::MatrixXd y = net.solve();
  const Eigen::VectorXd q1v = LeadingOrderNetwork::evaluate(q1, y);
  const Eigen::VectorXd p1v = LeadingOrderNetwork::evaluate(p1, y);
  const Eigen::VectorXd pinv = LeadingOrderNetwork::evaluate(p_pin, y);
  const PumpElement& pump = std::get<PumpElement>(d.feedline[pump_index_]);

  MatrixXd m(4, columns);
  const double rho_h = rho * d.tank.liquid_height;
  for (Eigen::Index j = 0; j < columns; ++j) {
    const double f1_area = j == 0 ? f1_area_ : 0.0;
    m(0, j) = rho_h * (q1v(j) + f1_area);                    // F1 / s
    m(1, j) = d.tank.outlet_area * p1v(j);                   // F2 / s
    m(2, j) = -parallel_pumps_ * pump.inlet_area * pinv(j);  // F3 / s
    m(3, j) = 0.0;                                           // F4 / s -> 0
  }
  return m;
}

}  // namespace lvstab::propulsion
