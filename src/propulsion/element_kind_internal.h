// lvstab propulsion — internal: what one kind of feed element is made of (docs/propulsion.md,
// "The element registry"). Each alternative T of Element has one specialization
// ElementKind<T> (element_<kind>_internal.h, element_<kind>.cpp) holding all of that kind's
// physics: its name and model-file keys, its validation and s-independent coefficients, its
// steps of the frequency-domain sweeps and its transfer matrix, its leading-order (added-mass)
// piece, its state-space piece and its reader. The generic code (FeedSystem, Network, the
// added mass, the state space, the readers) reaches a kind only through the dispatchers of
// element_registry_internal.h. Not installed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/io/document.h"
#include "lvstab/propulsion/feed_system.h"
#include "reader_internal.h"
#include "state_space_internal.h"
#include "sweep_internal.h"

namespace lvstab::propulsion::detail {

/// One specialization per alternative of Element (the registry: element_registry_internal.h
/// checks that every alternative has a complete one).
template <class T>
struct ElementKind;

/// What the validation of an element needs besides its own fields.
struct PrepareContext {
  double density = 0.0;       ///< rho of the propellant, kg/m^3
  double auto_fmax_hz = 0.0;  ///< `segments: auto` resolves the lines' modes up to this frequency
};

/// What an element's reader needs besides its own map.
struct ReadContext {
  /// Counts the pumps of a one-pump feed line (a second one is a problem); nullptr: no limit.
  int* pumps = nullptr;
  /// The structure's node names (nullptr: not checked).
  const std::vector<std::string>* structure_nodes = nullptr;
  /// What the pump's inlet pressure is made of.
  const Suction& suction;
};

/// The leading-order network (s -> +inf: pressures O(s), flows O(1); added_mass.cpp,
/// network_added_mass.cpp) an element's added-mass piece writes through, at the current
/// station of its chain. Each route (the one-system chain, the network's tree) implements it.
class LeadingOrderBuilder {
 public:
  virtual ~LeadingOrderBuilder() = default;
  /// rho of the chain's propellant.
  [[nodiscard]] virtual double density() const = 0;
  /// An inertance L in series: P -= L Q.
  virtual void seriesInertance(double inertance) = 0;
  /// The inertial pressure rho l xddot of a moving duct (order s: rho l u_column).
  virtual void pressureSource(int column, double rho_l) = 0;
  /// A shunt with inertance L to ground: Q -= P / L.
  virtual void inductiveShunt(double inertance) = 0;
  /// Q *= k (a flow division).
  virtual void flowScale(double k) = 0;
  /// P *= g (a pressure gain).
  virtual void pressureGain(double g) = 0;
  /// P = 0 here (a compliance, a resistive shunt, a matched line): one equation; a fresh
  /// island (one unknown flow) after it.
  virtual void ground() = 0;
  /// The pressure here is the inlet pressure of the current pump (its F3 row).
  virtual void pumpInlet() = 0;
  /// The pump's motion: the seed's injection A_p xdot_pump at its outlet, when in effect.
  virtual void pumpMotion(double inlet_area) = 0;
};

/// The station of a chain in the time-domain descriptor network (state_space.cpp,
/// network_state_space.cpp) an element's state-space piece writes through: the flow q and the
/// pressure p here as expressions in the network's variables. Each route implements pumpInlet.
class StateStation {
 public:
  StateStation(DescriptorNetwork& network, Expr& flow, Expr& pressure, double rho,
               const KinematicsTerms& kinematics_terms)
      : net(network), q(flow), p(pressure), density(rho), terms(kinematics_terms) {}
  StateStation(const StateStation&) = delete;
  StateStation& operator=(const StateStation&) = delete;
  virtual ~StateStation() = default;

  /// p as one variable (a new one when p is not pure).
  void ensurePurePressure(const std::string& name) { detail::ensurePurePressure(net, p, name); }
  /// A series resistance r and inertance l: p -= r q + l q'.
  void series(double r, double l, const std::string& name) {
    seriesImpedance(net, q, p, r, l, name);
  }
  /// A compliance c to ground: q -= c p'.
  void shuntC(double c, const std::string& name) { shuntCompliance(net, q, p, c, name); }
  /// Records the pump's inlet pressure and flow (its F3 row); returns the velocity column of
  /// the pump's node.
  virtual int pumpInlet(const Expr& p_pin, const Expr& q_pin) = 0;

  DescriptorNetwork& net;
  Expr& q;
  Expr& p;
  const double density;
  const KinematicsTerms& terms;
};

/// The defaults a specialization inherits; it redefines what differs for its kind (a static
/// member of the same name hides the default).
struct KindDefaults {
  /// R(s) is not rational in s with this element (e.g. a distributed line).
  static constexpr bool kTranscendental = false;
  /// The element is a table known only on the imaginary axis, inside its band (its transfer
  /// matrix is evaluated before the sweep steps, which read it from SweepElement::measured).
  static constexpr bool kTabulated = false;
  /// The element is a pump: it moves with its own node (`node` is its field, not the chain's
  /// element node) and carries the F3 force row.
  static constexpr bool kIsPump = false;

  /// Inlet area of a duct element (0 for a point element: it takes the area of the duct
  /// before it).
  template <class T>
  static double inletArea(const T& /*element*/) {
    return 0.0;
  }
  /// rho l of the duct (the inertial pressure s rho l xdot_node of an axial duct flowing aft;
  /// per segment for a lumped line), kg/m^2; 0 for a point element.
  template <class T>
  static double inertialMass(const T& /*element*/, double /*rho*/) {
    return 0.0;
  }
  /// The node the element moves with when it names its own (a pump's `node`), else nullptr
  /// (the chain's element node or the default rule).
  template <class T>
  static const std::string* ownNode(const T& /*element*/) {
    return nullptr;
  }
  /// The equal parallel branches the element splits the flow into (1: none).
  template <class T>
  static int branches(const T& /*element*/) {
    return 1;
  }
  /// Appends the element's time scales (checkScaleSpan), named after its field path w.
  template <class T>
  static void timeScales(const T& /*element*/, const std::string& /*w*/,
                         std::vector<TimeScale>& /*out*/) {}

  /// Where a tabulated element's table came from (messages); "" for the other kinds.
  template <class T>
  static std::string tableSource(const T& /*element*/) {
    return "";
  }
  /// At most this many unknown flows of the leading-order network (islands).
  template <class T>
  static Eigen::Index leadingOrderUnknowns(const T& /*element*/) {
    return 1;
  }
  /// At most this many variables (and rows) of the descriptor network.
  template <class T>
  static Eigen::Index stateVariables(const T& /*element*/) {
    return kStateVariablesPerElement;
  }
  static constexpr Eigen::Index kStateVariablesPerElement = 3;
};

}  // namespace lvstab::propulsion::detail
