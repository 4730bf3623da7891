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

#include "lvstab/propulsion/feed_system.h"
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
  /// The equal parallel branches the element splits the flow into (1: none).
  template <class T>
  static int branches(const T& /*element*/) {
    return 1;
  }
  /// Appends the element's time scales (checkScaleSpan), named after its field path w.
  template <class T>
  static void timeScales(const T& /*element*/, const std::string& /*w*/,
                         std::vector<TimeScale>& /*out*/) {}
};

}  // namespace lvstab::propulsion::detail
