// lvstab — inner steps of the state-space route (private): the descriptor network written
// row by row, its reduction to x' = A x + B u, F = C x + D u + D1 u', and the layout of a
// propulsion network (rows, columns, each element's motion) shared by the network's state
// space and its added mass.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvstab/propulsion/network.h"
#include "lvstab/propulsion/state_space.h"

namespace lvstab::propulsion::detail {

// A linear expression a.w + ad.w' + b.u + bd.u' in the network variables w and the inputs
// u (the velocities of R's columns).
struct Expr {
  Eigen::VectorXd w, wd;
  Eigen::VectorXd u, ud;
  Expr(Eigen::Index n, Eigen::Index inputs)
      : w(Eigen::VectorXd::Zero(n)),
        wd(Eigen::VectorXd::Zero(n)),
        u(Eigen::VectorXd::Zero(inputs)),
        ud(Eigen::VectorXd::Zero(inputs)) {}
  [[nodiscard]] bool pure() const { return wd.isZero(0.0) && ud.isZero(0.0); }
  Expr& operator*=(double k) {
    w *= k;
    wd *= k;
    u *= k;
    ud *= k;
    return *this;
  }
  // this -= k * d/dt(other), other pure.
  void subtractDerivative(double k, const Expr& other) {
    wd -= k * other.w;
    ud -= k * other.u;
  }
  // Replaces the variable v by the pure expression `by` (v' by its rate).
  void substitute(Eigen::Index v, const Expr& by) {
    const double k = w(v), kd = wd(v);
    w(v) = 0.0;
    wd(v) = 0.0;
    w += k * by.w;
    u += k * by.u;
    wd += kd * by.w;
    ud += kd * by.u;
  }
  void subtract(double k, const Expr& other) {
    w -= k * other.w;
    wd -= k * other.wd;
    u -= k * other.u;
    ud -= k * other.ud;
  }
};

// The descriptor system E w' = A w + B u + B1 u', assembled row by row (at most max_vars
// variables and rows).
class DescriptorNetwork {
 public:
  DescriptorNetwork(Eigen::Index max_vars, Eigen::Index inputs);

  Eigen::Index newVariable(std::string name);
  [[nodiscard]] Expr variable(Eigen::Index v) const;
  [[nodiscard]] Expr zero() const { return Expr(n_, inputs_); }
  // The row 0 = expr.
  void addRow(const Expr& x);
  // A new variable v with the row v = x; returns v as an expression.
  Expr materialize(const Expr& x, std::string name);
  // Replaces the variable v by the pure expression `by` in every row so far, then adds the
  // row v = 0 (v leaves the network). For two pressure states that must be equal (the
  // compliances of two feeds ending on one chamber): no loop of capacitive states remains.
  void substitute(Eigen::Index v, const Expr& by);

  Eigen::Index vars_ = 0;
  Eigen::Index rows_ = 0;
  Eigen::Index n_;
  Eigen::Index inputs_;
  Eigen::MatrixXd e_, a_, b_, b1_;
  std::vector<std::string> names_;
};

// The station helpers of a chain written into the network (q, p at the current station).
// p as one variable (a new one, named "pressure <name>", when p is not pure).
void ensurePurePressure(DescriptorNetwork& net, Expr& p, const std::string& name);
// A series resistance r and inertance l: p -= r q + l q' (q made pure first).
void seriesImpedance(DescriptorNetwork& net, Expr& q, Expr& p, double r, double l,
                     const std::string& name);
// A compliance c to ground: q -= c p' (p made pure first).
void shuntCompliance(DescriptorNetwork& net, Expr& q, Expr& p, double c, const std::string& name);

// Outputs F = Cw w + Cd w' + Du u + Dd u'.
struct Outputs {
  Outputs(Eigen::Index rows, Eigen::Index vars, Eigen::Index inputs);
  // Row `row` += k x.
  void add(Eigen::Index row, double k, const Expr& x);
  Eigen::MatrixXd cw, cd;
  Eigen::MatrixXd du, dd;
};

// The reduction of an assembled network (rows == variables) with its outputs to the
// ordinary state space; a status and a message when it cannot be reduced.
StateSpaceResult reduceDescriptor(const DescriptorNetwork& net, const Outputs& outputs);

StateSpaceResult failedStateSpace(StateSpaceStatus status, std::string message);

// The propulsion-only modes of a state-space result (balanced eigenvalues of A).
ModesSummary modesOf(const StateSpaceResult& ss);

// ---- the layout of a propulsion network (network.h: rows, columns, element motion).

// One segment of a system's tree, placed.
struct SegmentLayout {
  std::vector<DuctMotion> motion;  // per element
  std::vector<int> children;       // child segments, in index order
  // The last element is the explicit junction into the children (not a flow division).
  bool ends_in_junction = false;
  int multiplicity_at_end = 1;  // product of the symmetric junctions from the tank
  int engine = -1;              // leaves: the engine the outlet feeds, and which of its feeds
  int feed = -1;
};

struct SystemLayout {
  int tank_column = 0;
  std::vector<SegmentLayout> segments;
  std::vector<int> depth_first;  // segment indices, depth-first in flow order
};

// One pump's force row.
struct PumpRow {
  int system = 0;
  int segment = 0;
  std::size_t element = 0;
  int column = 0;
  int multiplicity = 1;
};

struct EngineLayout {
  std::vector<double> gains;  // G_k per feed (Pa s/m^3), in the order of Engine::feeds
  std::vector<int> systems;   // per feed: system and leaf segment
  std::vector<int> segments;
  double thrust_factor = 0.0;  // count A_t C_f
};

struct NetworkLayout {
  NetworkDescription description;  // with `segments: auto` resolved
  KinematicsTerms terms;           // in effect (none() under kSeed)
  std::vector<SystemLayout> systems;
  std::vector<PumpRow> pumps;  // in row order
  std::vector<EngineLayout> engines;
  std::vector<std::string> force_nodes;
  std::vector<std::string> velocity_nodes;

  [[nodiscard]] Eigen::Index rows() const { return static_cast<Eigen::Index>(force_nodes.size()); }
  [[nodiscard]] Eigen::Index columns() const {
    return static_cast<Eigen::Index>(velocity_nodes.size());
  }
  [[nodiscard]] Eigen::Index tankMomentumRow(int system) const {
    return 2 * static_cast<Eigen::Index>(system);
  }
  [[nodiscard]] Eigen::Index tankPressureRow(int system) const {
    return 2 * static_cast<Eigen::Index>(system) + 1;
  }
  [[nodiscard]] Eigen::Index pumpRow(std::size_t k) const {
    return static_cast<Eigen::Index>(2 * systems.size() + k);
  }
  [[nodiscard]] Eigen::Index thrustRow(std::size_t engine) const {
    return static_cast<Eigen::Index>(2 * systems.size() + pumps.size() + engine);
  }
};

// Places the network (throws InputError naming the system, segment, element or engine and
// the field for a description it cannot place).
NetworkLayout networkLayout(const NetworkDescription& description);

// Field path of an element: "propulsion.systems[0].segments[1].elements[2] (line)".
std::string elementPath(const NetworkDescription& d, int system, int segment, std::size_t element);

}  // namespace lvstab::propulsion::detail
