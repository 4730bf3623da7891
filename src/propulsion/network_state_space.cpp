// lvstab — the time-domain state space of a propulsion network (network.h): every system's
// tree written as a descriptor network (as the one-system route of state_space.cpp), the
// chambers with one or two flows, reduced to x' = A x + B u, F = C x + D u + D1 u'.
#include <functional>

#include <fmt/format.h>

#include "element_registry_internal.h"
#include "lvstab/core/error.h"
#include "lvstab/propulsion/state_space.h"
#include "state_space_internal.h"

namespace lvstab::propulsion {

namespace {

using detail::DescriptorNetwork;
using detail::Expr;
using detail::NetworkLayout;
using detail::Outputs;

// Upper bound of the network's variables (and rows): each element its ElementKind's
// stateVariables, a segment kVariablesPerSegmentEnd (its inlet flow, the junction pressure), a
// tank kVariablesPerTank, an engine its feeds plus kVariablesPerEngine.
constexpr Eigen::Index kVariablesPerSegmentEnd = 2;
constexpr Eigen::Index kVariablesPerTank = 1;
constexpr Eigen::Index kVariablesPerEngine = 2;

Eigen::Index variableBound(const NetworkDescription& d) {
  Eigen::Index bound = 0;
  for (const SystemDescription& sys : d.systems) {
    bound += kVariablesPerTank;
    for (const Segment& seg : sys.segments) {
      bound += kVariablesPerSegmentEnd;
      for (const Element& e : seg.elements) bound += detail::stateVariables(e);
    }
  }
  for (const Engine& engine : d.engines) {
    bound += static_cast<Eigen::Index>(engine.feeds.size()) + kVariablesPerEngine;
  }
  return bound;
}

bool isLumped(const NetworkDescription& d) {
  for (const Engine& engine : d.engines) {
    if (engine.chamber.delay > 0.0) return false;
  }
  for (const SystemDescription& sys : d.systems) {
    for (const Segment& seg : sys.segments) {
      for (const Element& e : seg.elements) {
        if (!detail::isLumpedElement(e)) return false;
      }
    }
  }
  return true;
}

// The flow q and the pressure p at the current station of a path.
struct Station {
  Expr q, p;
};

// What the outputs read: per system the tank outlet, per pump (row order) its inlet, per
// outlet its end station, per engine the chamber pressure.
struct Readings {
  std::vector<Eigen::Index> tank_flow;  // the variable q_1 of each system
  std::vector<Expr> tank_pressure;      // p_1
  std::vector<Expr> pump_pressure, pump_flow;
  std::vector<Expr> chamber_pressure;
};

class TreeAssembler {
 public:
  explicit TreeAssembler(const NetworkLayout& layout)
      : layout_(layout), net_(variableBound(layout.description), layout.columns()) {}

  void assemble() {
    const NetworkDescription& d = layout_.description;
    ends_.assign(d.systems.size(), {});
    for (std::size_t s = 0; s < d.systems.size(); ++s) {
      ends_[s].assign(d.systems[s].segments.size(), Station{net_.zero(), net_.zero()});
      system_ = static_cast<int>(s);
      walk(0, tankOutlet());
    }
    if (pump_ != layout_.pumps.size()) throw InternalError("network state space: pump rows");
    for (std::size_t e = 0; e < d.engines.size(); ++e) chamber(e);
  }

  [[nodiscard]] Outputs outputs() const;
  [[nodiscard]] const DescriptorNetwork& network() const { return net_; }

 private:
  [[nodiscard]] const SystemDescription& system() const {
    return layout_.description.systems[static_cast<std::size_t>(system_)];
  }

  Station tankOutlet() {
    // Seed eq. 1 (kinematics as FeedSystem): p1 = a xddot_T - L_T q1'.
    const SystemDescription& sys = system();
    const double h = sys.tank.liquid_height;
    const double rho_h = sys.density * h;
    const double tank_a =
        rho_h * (layout_.terms.tank_outlet ? 1.0 : 1.0 - sys.tank.outlet_area / sys.tank.area);
    const Eigen::Index f0 =
        net_.newVariable(fmt::format("{}: flow out of the tank (q_1)", sys.name));
    Station at{net_.variable(f0), net_.zero()};
    at.p.ud(layout_.systems[static_cast<std::size_t>(system_)].tank_column) = tank_a;
    at.p.wd(f0) = -rho_h / sys.tank.area;
    readings_.tank_flow.push_back(f0);
    readings_.tank_pressure.push_back(at.p);
    return at;
  }

  void ensurePurePressure(Station& at, const std::string& name) {
    detail::ensurePurePressure(net_, at.p, name);
  }

  // The station `at` of a path as the elements' StateStation (their ElementKind): a pump
  // records its inlet in the readings of its row.
  class PathStation final : public detail::StateStation {
   public:
    PathStation(TreeAssembler& tree, Station& at)
        : StateStation(tree.net_, at.q, at.p, tree.system().density, tree.layout_.terms),
          tree_(tree) {}
    int pumpInlet(const Expr& p_pin, const Expr& q_pin) override {
      const detail::PumpRow& row = tree_.layout_.pumps.at(tree_.pump_++);
      tree_.readings_.pump_pressure.push_back(p_pin);
      tree_.readings_.pump_flow.push_back(q_pin);
      return row.column;
    }

   private:
    TreeAssembler& tree_;
  };

  void element(Station& at, const Element& e, const DuctMotion& motion, const std::string& tag) {
    if (motion.joint_area != 0.0) {  // the relative flow gains A (xdot_new - xdot_old)
      at.q.u(motion.column) += motion.joint_area;
      at.q.u(motion.joint_from) -= motion.joint_area;
    }
    PathStation station(*this, at);
    detail::addStateSpace(station, e, motion, tag);
  }

  // One segment from its inlet station; its children from the explicit junction (pressure
  // equal, flows add).
  void walk(int g, Station at) {
    const Segment& seg = system().segments[static_cast<std::size_t>(g)];
    const detail::SegmentLayout& place =
        layout_.systems[static_cast<std::size_t>(system_)].segments[static_cast<std::size_t>(g)];
    for (std::size_t i = 0; i < seg.elements.size(); ++i) {
      const std::string tag = detail::elementPath(layout_.description, system_, g, i);
      if (place.ends_in_junction && i + 1 == seg.elements.size()) {
        element(at, JunctionElement{1}, place.motion[i], tag);  // its joint only
      } else {
        element(at, seg.elements[i], place.motion[i], tag);
      }
    }
    if (place.children.empty()) {
      ends_[static_cast<std::size_t>(system_)][static_cast<std::size_t>(g)] = at;
      return;
    }
    ensurePurePressure(at, fmt::format("at the junction of {}", system().name));
    Expr kcl = at.q;
    for (int c : place.children) {
      const Eigen::Index qc =
          net_.newVariable(fmt::format("{}: flow into segment {}", system().name,
                                       system().segments[static_cast<std::size_t>(c)].name));
      kcl.w(qc) -= 1.0;
      walk(c, Station{net_.variable(qc), at.p});
    }
    net_.addRow(kcl);
  }

  // tau p_c' = sum_k G_k q_k - p_c; every feed's outlet pressure is p_c: the first feed's
  // (a state when the chain ends on a compliance), the others equal to it.
  void chamber(std::size_t e) {
    const Engine& engine = layout_.description.engines[e];
    const detail::EngineLayout& place = layout_.engines[e];
    const auto end = [&](std::size_t k) -> Station& {
      return ends_[static_cast<std::size_t>(place.systems[k])]
                  [static_cast<std::size_t>(place.segments[k])];
    };
    ensurePurePressure(end(0), fmt::format("in the chamber of {}", engine.name));
    const Expr pc = end(0).p;
    for (std::size_t k = 1; k < place.gains.size(); ++k) equalPressure(end(k).p, pc);
    Expr lag = net_.zero();
    lag.subtract(1.0, end(0).p);
    lag.subtractDerivative(engine.chamber.time_lag, end(0).p);
    for (std::size_t k = 0; k < place.gains.size(); ++k) lag.subtract(-place.gains[k], end(k).q);
    net_.addRow(lag);
    readings_.chamber_pressure.push_back(end(0).p);
  }

  // The row p = pc. When p is one pressure state (a compliance at the chain's end), that
  // state is pc itself: it is substituted everywhere (two equal pressure states would be a
  // loop of capacitive states the reduction cannot take).
  void equalPressure(const Expr& p, const Expr& pc) {
    Eigen::Index single = -1;
    int count = 0;
    for (Eigen::Index j = 0; j < p.w.size(); ++j) {
      if (p.w(j) != 0.0) {
        single = j;
        ++count;
      }
    }
    if (!p.pure() || count != 1) {
      Expr row = p;
      row.subtract(1.0, pc);
      net_.addRow(row);
      return;
    }
    // p = c v + m u = pc  =>  v = (pc - m u) / c.
    const double c = p.w(single);
    Expr by = pc;
    by.u -= p.u;
    by *= 1.0 / c;
    net_.substitute(single, by);
    substituteEverywhere(single, by);
  }

  void substituteEverywhere(Eigen::Index v, const Expr& by) {
    for (std::vector<Station>& system : ends_) {
      for (Station& st : system) {
        st.p.substitute(v, by);
        st.q.substitute(v, by);
      }
    }
    for (std::vector<Expr>* list : {&readings_.tank_pressure, &readings_.pump_pressure,
                                    &readings_.pump_flow, &readings_.chamber_pressure}) {
      for (Expr& x : *list) x.substitute(v, by);
    }
  }

  const NetworkLayout& layout_;
  DescriptorNetwork net_;
  int system_ = 0;
  std::size_t pump_ = 0;
  std::vector<std::vector<Station>> ends_;
  Readings readings_;
};

// F1, F2 per system, F3 per pump, F4 per engine (seed eqs 4-7, as FeedSystem).
Outputs TreeAssembler::outputs() const {
  const NetworkDescription& d = layout_.description;
  Outputs o(layout_.rows(), net_.vars_, net_.inputs_);
  const KinematicsTerms& terms = layout_.terms;
  for (std::size_t s = 0; s < d.systems.size(); ++s) {
    const SystemDescription& sys = d.systems[s];
    const int si = static_cast<int>(s);
    const double rho_h = sys.density * sys.tank.liquid_height;
    const Eigen::Index f1 = layout_.tankMomentumRow(si);
    o.cd(f1, readings_.tank_flow[s]) += rho_h;
    if (!terms.tank_outlet)
      o.dd(f1, layout_.systems[s].tank_column) += rho_h * sys.tank.outlet_area;
    o.add(layout_.tankPressureRow(si), sys.tank.outlet_area, readings_.tank_pressure[s]);
  }
  for (std::size_t k = 0; k < layout_.pumps.size(); ++k) {
    const detail::PumpRow& row = layout_.pumps[k];
    const SystemDescription& sys = d.systems[static_cast<std::size_t>(row.system)];
    const auto* pump_element = std::get_if<PumpElement>(
        &sys.segments[static_cast<std::size_t>(row.segment)].elements[row.element]);
    if (pump_element == nullptr) throw InternalError("network state space: pump row");
    const PumpElement& pump = *pump_element;
    const double np = row.multiplicity;
    const Eigen::Index f3 = layout_.pumpRow(k);
    detail::ElementKind<PumpElement>::stateSpaceForce(
        o, f3, np, pump, sys.density, readings_.pump_pressure[k], readings_.pump_flow[k],
        !terms.pump_momentum, row.column);
  }
  for (std::size_t e = 0; e < d.engines.size(); ++e) {
    o.add(layout_.thrustRow(e), layout_.engines[e].thrust_factor, readings_.chamber_pressure[e]);
  }
  return o;
}

}  // namespace

StateSpaceResult lumpedStateSpace(const NetworkDescription& network) {
  const NetworkLayout layout = detail::networkLayout(network);
  if (!isLumped(layout.description)) {
    return detail::failedStateSpace(
        StateSpaceStatus::kNotLumped,
        "the state-space route needs a lumped network: the model has a distributed line, a "
        "chamber delay or a measured element (R(s) from the network is still available)");
  }
  TreeAssembler tree(layout);
  tree.assemble();
  StateSpaceResult result = detail::reduceDescriptor(tree.network(), tree.outputs());
  if (result.status == StateSpaceStatus::kOk) {
    result.force_nodes = layout.force_nodes;
    result.velocity_nodes = layout.velocity_nodes;
  }
  return result;
}

StateSpaceResult lumpedStateSpace(const Network& network) {
  if (const FeedSystem* single = network.singleSystem()) return lumpedStateSpace(*single);
  return lumpedStateSpace(network.description());
}

ModesSummary propulsionModes(const NetworkDescription& network) {
  return detail::modesOf(lumpedStateSpace(network));
}

ModesSummary propulsionModes(const Network& network) {
  return detail::modesOf(lumpedStateSpace(network));
}

}  // namespace lvstab::propulsion
