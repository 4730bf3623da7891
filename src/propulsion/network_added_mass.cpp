// lvstab — the added mass lim R(s)/s of a propulsion network (seed eqs 14, 25).
//
// The leading-order network of added_mass.cpp (pressures O(s), flows O(1) as s -> +inf:
// inertances carry the order-s pressure, compliances, resistive shunts, the cavitation
// compliance, distributed lines and the chambers ground it) on every system's tree: an
// explicit junction keeps the pressure and splits the flow into one unknown per branch
// (their sum is the flow arriving), every outlet ends on its chamber (bounded p_c for one or
// two propellants: a ground). Each ground gives one equation, each junction one, each island
// between grounds and each branch one unknown flow. A branch or island whose flow enters no
// order-s pressure leaves that flow undetermined (and irrelevant to M_pq): the equations are
// solved in the least-squares sense of minimum norm.
#include <functional>

#include <fmt/format.h>
#include <Eigen/QR>

#include "added_mass_internal.h"
#include "element_registry_internal.h"
#include "lvstab/core/error.h"
#include "lvstab/propulsion/network.h"
#include "state_space_internal.h"

namespace lvstab::propulsion {

namespace {

using detail::NetworkLayout;

// Rank threshold of the equilibrated leading-order equations (relative to the largest
// pivot): flows that no order-s pressure sees give exact zero rows and columns.
constexpr double kLeadingOrderRankThreshold = 1e-12;

// A linear expression in the unknown flows y and the inputs u (R's velocity columns).
struct Lin {
  Eigen::VectorXd y, u;
  Lin(Eigen::Index unknowns, Eigen::Index columns)
      : y(Eigen::VectorXd::Zero(unknowns)), u(Eigen::VectorXd::Zero(columns)) {}
  void addScaled(double k, const Lin& other) {
    y += k * other.y;
    u += k * other.u;
  }
};

// The order-s pressure P and the order-1 flow Q at the current station.
struct Lead {
  Lin p, q;
};

Eigen::Index unknownBound(const NetworkDescription& d) {
  Eigen::Index bound = 0;
  for (const SystemDescription& sys : d.systems) {
    bound += 1;
    for (const Segment& seg : sys.segments) {
      bound += 1;
      for (const Element& e : seg.elements) bound += detail::leadingOrderUnknowns(e);
    }
  }
  return bound;
}

void rejectMeasured(const NetworkDescription& d) {
  for (const SystemDescription& sys : d.systems) {
    for (const Segment& seg : sys.segments) {
      for (const Element& e : seg.elements) {
        if (detail::isTabulated(e)) {
          throw MeasuredElementError(fmt::format(
              "the added mass lim R(s)/s (s -> infinity) is not defined for a network with a "
              "measured element ({}, system '{}'): the table is known only on a band of the "
              "imaginary axis; take M_pq from a rational fit of R(j omega) instead",
              detail::tableSource(e), sys.name));
        }
      }
    }
  }
}

class LeadingOrderTree {
 public:
  explicit LeadingOrderTree(const NetworkLayout& layout)
      : layout_(layout),
        n_(unknownBound(layout.description)),
        cols_(layout.columns()),
        rows_(Eigen::MatrixXd::Zero(n_, n_)),
        rhs_(Eigen::MatrixXd::Zero(n_, cols_)) {}

  void assemble() {
    const NetworkDescription& d = layout_.description;
    for (std::size_t s = 0; s < d.systems.size(); ++s) {
      system_ = static_cast<int>(s);
      const SystemDescription& sys = d.systems[s];
      const double rho_h = sys.density * sys.tank.liquid_height;
      const double tank_a =
          rho_h * (layout_.terms.tank_outlet ? 1.0 : 1.0 - sys.tank.outlet_area / sys.tank.area);
      Lead at = fresh();
      at.p.u(layout_.systems[s].tank_column) = tank_a;  // seed eq. 1 at order s
      at.p.y -= (rho_h / sys.tank.area) * at.q.y;
      tank_flow_.push_back(at.q);
      tank_pressure_.push_back(at.p);
      walk(0, at);
    }
  }

  // M_pq from the solved flows.
  [[nodiscard]] MatrixXd addedMass() const;

 private:
  Lead fresh() {
    Lead at{Lin(n_, cols_), Lin(n_, cols_)};
    at.q.y(newUnknown()) = 1.0;
    return at;
  }
  Eigen::Index newUnknown() {
    if (unknowns_ >= n_) throw InternalError("leading-order network: unknown bound exceeded");
    return unknowns_++;
  }
  void equation(const Lin& x) {  // 0 = x
    if (equations_ >= n_) throw InternalError("leading-order network: equation bound exceeded");
    rows_.row(equations_) = x.y.transpose();
    rhs_.row(equations_) = -x.u.transpose();
    ++equations_;
  }
  // P = 0 here; a fresh island after it.
  void ground(Lead& at) {
    equation(at.p);
    at = fresh();
  }
  static void seriesInertance(Lead& at, double l) { at.p.addScaled(-l, at.q); }

  // The station `at` of the tree as the elements' LeadingOrderBuilder (their ElementKind).
  class Station final : public detail::LeadingOrderBuilder {
   public:
    Station(LeadingOrderTree& tree, Lead& at) : tree_(tree), at_(at) {}
    [[nodiscard]] double density() const override { return tree_.system().density; }
    void seriesInertance(double l) override { LeadingOrderTree::seriesInertance(at_, l); }
    void pressureSource(int column, double rho_l) override { at_.p.u(column) += rho_l; }
    void inductiveShunt(double l) override { at_.q.addScaled(-1.0 / l, at_.p); }
    void flowScale(double k) override {
      at_.q.y *= k;
      at_.q.u *= k;
    }
    void pressureGain(double g) override {
      at_.p.y *= g;
      at_.p.u *= g;
    }
    void ground() override { tree_.ground(at_); }
    void pumpInlet() override { tree_.pump_pressure_.push_back(at_.p); }
    void pumpMotion(double inlet_area) override {
      const detail::PumpRow& row = tree_.layout_.pumps.at(tree_.pump_++);
      if (!tree_.layout_.terms.node_joints) at_.q.u(row.column) += inlet_area;  // seed T^S
    }

   private:
    LeadingOrderTree& tree_;
    Lead& at_;
  };

  void element(Lead& at, const Element& e, const DuctMotion& motion) {
    if (motion.joint_area != 0.0) {
      at.q.u(motion.column) += motion.joint_area;
      at.q.u(motion.joint_from) -= motion.joint_area;
    }
    Station station(*this, at);
    detail::addLeadingOrder(station, e, motion);
  }

  void walk(int g, Lead at) {
    const Segment& seg = system().segments[static_cast<std::size_t>(g)];
    const detail::SegmentLayout& place =
        layout_.systems[static_cast<std::size_t>(system_)].segments[static_cast<std::size_t>(g)];
    for (std::size_t i = 0; i < seg.elements.size(); ++i) {
      const bool junction = place.ends_in_junction && i + 1 == seg.elements.size();
      element(at, junction ? Element(JunctionElement{1}) : seg.elements[i], place.motion[i]);
    }
    if (place.children.empty()) {
      equation(at.p);  // the chamber: bounded p_c
      return;
    }
    Lin kcl = at.q;
    for (int c : place.children) {
      Lead child{at.p, Lin(n_, cols_)};
      const Eigen::Index y = newUnknown();
      child.q.y(y) = 1.0;
      kcl.y(y) -= 1.0;
      walk(c, child);
    }
    equation(kcl);
  }

  [[nodiscard]] const SystemDescription& system() const {
    return layout_.description.systems[static_cast<std::size_t>(system_)];
  }

  // The flows per unit input (unknowns x columns), minimum norm.
  [[nodiscard]] Eigen::MatrixXd solve() const;

  const NetworkLayout& layout_;
  Eigen::Index n_, cols_;
  Eigen::MatrixXd rows_, rhs_;
  Eigen::Index unknowns_ = 0, equations_ = 0;
  int system_ = 0;
  std::size_t pump_ = 0;
  std::vector<Lin> tank_flow_, tank_pressure_, pump_pressure_;
};

Eigen::MatrixXd LeadingOrderTree::solve() const {
  if (equations_ != unknowns_) {
    throw InternalError(
        fmt::format("leading-order network: {} equations, {} unknowns", equations_, unknowns_));
  }
  Eigen::MatrixXd a = rows_.topLeftCorner(unknowns_, unknowns_);
  Eigen::MatrixXd b = rhs_.topRows(unknowns_);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {  // equilibrate (inertances 1e3..1e7 kg/m^4)
    const double scale = a.row(i).cwiseAbs().maxCoeff();
    if (scale > 0.0) {
      a.row(i) /= scale;
      b.row(i) /= scale;
    }
  }
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  cod.setThreshold(kLeadingOrderRankThreshold);
  cod.compute(a);
  return cod.solve(b);
}

MatrixXd LeadingOrderTree::addedMass() const {
  const Eigen::MatrixXd y = solve();
  const auto value = [&](const Lin& x) -> Eigen::VectorXd {
    return y.transpose() * x.y.head(unknowns_) + x.u;
  };
  const NetworkDescription& d = layout_.description;
  MatrixXd m = MatrixXd::Zero(layout_.rows(), cols_);
  for (std::size_t s = 0; s < d.systems.size(); ++s) {
    const SystemDescription& sys = d.systems[s];
    const int si = static_cast<int>(s);
    const double rho_h = sys.density * sys.tank.liquid_height;
    m.row(layout_.tankMomentumRow(si)) = rho_h * value(tank_flow_[s]).transpose();  // F1 / s
    if (!layout_.terms.tank_outlet) {
      m(layout_.tankMomentumRow(si), layout_.systems[s].tank_column) +=
          rho_h * sys.tank.outlet_area;
    }
    m.row(layout_.tankPressureRow(si)) =
        sys.tank.outlet_area * value(tank_pressure_[s]).transpose();  // F2 / s
  }
  for (std::size_t k = 0; k < layout_.pumps.size(); ++k) {
    const detail::PumpRow& row = layout_.pumps[k];
    const Segment& seg = d.systems[static_cast<std::size_t>(row.system)]
                             .segments[static_cast<std::size_t>(row.segment)];
    const auto* pump = std::get_if<PumpElement>(&seg.elements[row.element]);
    if (pump == nullptr) throw InternalError("leading-order network: pump row");
    const Eigen::VectorXd p_pin = value(pump_pressure_[k]);
    for (Eigen::Index j = 0; j < cols_; ++j) {  // F3 / s
      m(layout_.pumpRow(k), j) = detail::ElementKind<PumpElement>::leadingOrderForce(
          row.multiplicity, pump->inlet_area, p_pin(j));
    }
  }
  return m;  // F4 / s -> 0
}

}  // namespace

namespace detail {

MatrixXd networkAddedMass(const NetworkDescription& description) {
  rejectMeasured(description);
  const NetworkLayout layout = networkLayout(description);
  LeadingOrderTree tree(layout);
  tree.assemble();
  return tree.addedMass();
}

}  // namespace detail

MatrixXd asymptoticAddedMass(const Network& network) {
  if (const FeedSystem* single = network.singleSystem()) return single->asymptoticAddedMass();
  return detail::networkAddedMass(network.description());
}

}  // namespace lvstab::propulsion
