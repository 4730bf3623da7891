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

#include "element_registry_internal.h"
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

// The chain's leading-order network; the elements write their pieces through the
// LeadingOrderBuilder interface (their ElementKind), the chain's ends through start / ground.
class LeadingOrderNetwork final : public detail::LeadingOrderBuilder {
 public:
  // rho: the propellant's; pump_injection: the A_p of the seed's injection A_p xdot_pump (0
  // under the relative joints).
  LeadingOrderNetwork(Eigen::Index max_unknowns, Eigen::Index columns, double rho,
                      double pump_injection)
      : rho_(rho),
        pump_injection_(pump_injection),
        p_pin_(max_unknowns, columns),
        rows_(Eigen::MatrixXd::Zero(max_unknowns, max_unknowns)),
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
  [[nodiscard]] double density() const override { return rho_; }
  void seriesInertance(double l) override {
    p_.y -= l * q_.y;
    p_.u -= l * q_.u;
  }
  void inductiveShunt(double l) override {
    q_.y -= p_.y / l;
    q_.u -= p_.u / l;
  }
  void flowScale(double k) override {
    q_.y *= k;
    q_.u *= k;
  }
  void pressureGain(double g) override {
    p_.y *= g;
    p_.u *= g;
  }
  void pumpInlet() override { p_pin_ = p_; }
  void pumpMotion(double /*inlet_area*/) override {
    q_.u(static_cast<Eigen::Index>(VelocityColumn::kPump)) += pump_injection_;
  }
  void ground() override { ground(false); }
  // A joint where the duct's node changes: the relative flow gains A (u_to - u_from).
  void joint(double area, int to, int from) {
    q_.u(to) += area;
    q_.u(from) -= area;
  }
  // The inertial pressure rho l xddot of a moving axial duct (order s: rho l u).
  void pressureSource(int column, double rho_l) override { p_.u(column) += rho_l; }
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
  [[nodiscard]] const Expr& pumpInletPressure() const { return p_pin_; }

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
  double rho_;
  double pump_injection_;
  Expr p_pin_;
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
    if (detail::isTabulated(e)) {
      throw MeasuredElementError(fmt::format(
          "the added mass lim R(s)/s (s -> infinity) is not defined for a model with a "
          "measured element ({}): the table is known only on a band of the imaginary axis; "
          "take M_pq from a rational fit of R(j omega) instead",
          detail::tableSource(e)));
    }
    bound += detail::leadingOrderUnknowns(e);
  }
  const Eigen::Index columns = velocityColumns();
  const double rho = d.density;
  LeadingOrderNetwork net(bound, columns, rho, pump_injection_);
  net.start(tank_a_, tank_b_);
  const Expr q1 = net.flow();
  const Expr p1 = net.pressure();
  for (std::size_t i = 0; i < d.feedline.size(); ++i) {
    const DuctMotion& motion = motion_[i];
    if (motion.joint_area != 0.0) net.joint(motion.joint_area, motion.column, motion.joint_from);
    detail::addLeadingOrder(net, d.feedline[i], motion);
  }
  net.ground(true);  // the chamber: bounded Z_c
  const Eigen::MatrixXd y = net.solve();
  const Eigen::VectorXd q1v = LeadingOrderNetwork::evaluate(q1, y);
  const Eigen::VectorXd p1v = LeadingOrderNetwork::evaluate(p1, y);
  const Eigen::VectorXd pinv = LeadingOrderNetwork::evaluate(net.pumpInletPressure(), y);
  const PumpElement& pump = std::get<PumpElement>(d.feedline[pump_index_]);

  MatrixXd m(4, columns);
  const double rho_h = rho * d.tank.liquid_height;
  for (Eigen::Index j = 0; j < columns; ++j) {
    const double f1_area = j == 0 ? f1_area_ : 0.0;
    m(0, j) = rho_h * (q1v(j) + f1_area);   // F1 / s
    m(1, j) = d.tank.outlet_area * p1v(j);  // F2 / s
    m(2, j) = detail::ElementKind<PumpElement>::leadingOrderForce(parallel_pumps_, pump.inlet_area,
                                                                  pinv(j));  // F3 / s
    m(3, j) = 0.0;                                                           // F4 / s -> 0
  }
  return m;
}

}  // namespace lvstab::propulsion
