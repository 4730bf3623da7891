// lvstab propulsion — internal: the prepared tree of a general propulsion Network (the
// s-independent numbers its R(s) sweeps read; network.cpp). Not installed; src/propulsion
// and the tests only. docs/propulsion.md, "Propulsion networks".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lvstab/propulsion/network.h"
#include "sweep_internal.h"  // Coefficients, DuctMotion

namespace lvstab::propulsion::detail {

/// One element of a segment, ready for the sweep steps (SweepElement).
struct TreeElement {
  int kind = 0;
  int count = 1;
  double c[6] = {};
  int branches = 1;  ///< equal parallel branches downstream (a symmetric junction), else 1
  DuctMotion motion;
  int pump_column = 0;          ///< pumps: the velocity column of the pump node
  double pump_injection = 0.0;  ///< pumps under the seed's joints: A_p (else 0)
  int pump = -1;                ///< pumps: index into NetworkTree::pumps
  std::size_t index = 0;        ///< position in Segment::elements
};

/// One segment (a chain of the system's tree).
struct TreeSegment {
  int system = 0;
  int index = 0;              ///< position in SystemDescription::segments
  int parent = -1;            ///< global index into NetworkTree::segments (-1: the trunk)
  std::vector<int> children;  ///< global indices
  std::vector<TreeElement> elements;
  int outlet = -1;  ///< childless segments: index into NetworkTree::outlets
  /// "systems[i].segments[j].elements" (measured elements' messages).
  std::string prefix;
};

/// One pump: the F3 row at its node.
struct TreePump {
  int row = 0;
  int column = 0;
  double multiplicity = 1.0;  ///< N_p: the symmetric junctions upstream of it
  double inlet_area = 0.0;
  double steady_flow = 0.0;
  double rho = 0.0;  ///< the system's density
  int system = 0;
};

/// One feed system: its tank boundary and F1/F2 rows.
struct TreeSystem {
  double rho = 0.0;
  double rho_h = 0.0;        ///< rho h_T
  double outlet_area = 0.0;  ///< A_1
  double tank_a = 0.0;       ///< rho h_T (1 - A_1/A_T) (seed), rho h_T (relative)
  double tank_b = 0.0;       ///< rho h_T / A_T
  double f1_area = 0.0;      ///< A_1 in F1 (seed), 0 (relative)
  int tank_column = 0;
  int first_row = 0;       ///< F1; F2 is first_row + 1
  std::vector<int> order;  ///< global segment indices, parents before children (pre-order)
  /// Per source column (velocities, then coupled flows): 1 when it enters this system's
  /// sweeps (a block of columns none of which does is not swept for it: its entries are 0).
  std::vector<char> sources;
};

/// One outlet (childless segment) and the chamber boundary at its end:
/// p = D(s) (gain q + other_gain q_other).
struct TreeOutlet {
  int segment = 0;  ///< global index
  int engine = 0;
  double gain = 0.0;        ///< G of this outlet's propellant, Pa s/m^3
  double other_gain = 0.0;  ///< G of the chamber's other propellant (two-propellant only)
  bool oxidizer = true;     ///< the propellant of this feed
  int coupling = -1;        ///< two-propellant chambers: index of this flow among the coupled
  int other_coupling = -1;  ///< ... and of the other propellant's flow
};

struct TreeEngine {
  int row = 0;
  double thrust = 0.0;  ///< count A_t C_f
  double time_lag = 0.0;
  double delay = 0.0;
  int outlet = 0;  ///< the (first) feed's outlet: F4 from its end pressure
};

struct NetworkTree {
  std::vector<TreeSystem> systems;
  std::vector<TreeSegment> segments;
  std::vector<TreePump> pumps;
  std::vector<TreeOutlet> outlets;
  std::vector<TreeEngine> engines;
  int rows = 0;
  int columns = 0;                  ///< velocity columns
  int couplings = 0;                ///< flows of two-propellant chambers (extra source columns)
  double pump_velocity_term = 0.0;  ///< 1: the seed's rho Q_s xdot_pump in F3
};

/// The prepared tree of a general network; nullptr for the shorthand (a FeedSystem).
const NetworkTree* networkTree(const Network& network);

}  // namespace lvstab::propulsion::detail
