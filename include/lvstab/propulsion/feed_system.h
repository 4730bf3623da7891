// lvstab — the propellant feed system and its velocity impedance matrix R(s).
//
// One feed line from the tank outlet to the combustion chamber (seed 000, sections 1-2,
// eqs 1-8; DESIGN.md 1.2). At every station of the chain the state is the oscillating
// pressure p (Pa) and volumetric flow q (m^3/s, positive downstream). Each element maps
// its inlet state to its outlet state,
//
//   [p; q]_out = T(s) [p; q]_in  (+ e(s) xdot_pump for the pump, which moves),
//
// the tank outlet gives one boundary condition (seed eq. 1), the chamber the other
// (p_c = Z_c q_c, seed eq. 2 and Z^(7)). Solving the chain (seed eq. 3) gives the forces on
// the structure (seed eqs 4-7) as F = R(s) xdot (seed eq. 8), xdot the velocities of the
// nodes the feed system moves with (velocityNodes(): the tank node, the pump node, then any
// other node an element's `node` names):
//
//   F1 = rho h_T s (q_1 + A_1 xdot_T)                               -> tank node
//   F2 = A_1 p_1                                                    -> tank node
//   F3 = N_p (-A_p p_pin - rho Q_s (2 q_pin / A_p + xdot_pump))     -> pump node
//   F4 = N A_t C_f p_c                                              -> chamber node
//
// Velocities and forces are positive forward (along the vehicle axis, towards the nose).
// N is the number of engines, N_p the number of parallel pumps (the product of the
// junction branches upstream of the pump; N for the seed's topology).
//
// Example:
//   propulsion::FeedSystem feed = ...;                      // e.g. from readPropulsion()
//   MatrixXcd r = feed.velocityImpedance(Complex(0.0, kTwoPi * 12.0));   // at 12 Hz, 4 x cols
//   MatrixXd m_pq = feed.asymptoticAddedMass();                          // lim R(s)/s
#pragma once

#include <functional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "lvstab/core/coupling_dofs.h"
#include "lvstab/core/eigen_types.h"
#include "lvstab/core/error.h"

namespace lvstab::propulsion {

using Matrix2cd = Eigen::Matrix<Complex, 2, 2>;
using Vector2cd = Eigen::Matrix<Complex, 2, 1>;

/// Thrown when R(s) (or anything derived from it) is asked for at a point where the model
/// is not defined: a measured element is known only on the imaginary axis s = j omega and
/// only inside its tabulated frequency band. A method that needs R(s) off the axis (the
/// direct method, contour counting, lim s->inf) cannot use such a model; the fast method
/// (rational fit of R(j omega)) and a refinement on the axis can.
class MeasuredElementError : public InputError {
 public:
  using InputError::InputError;
};

/// Tank outlet (seed eq. 1): p_1 = s rho h_T (1 - A_1/A_T) xdot_T - s rho h_T q_1 / A_T.
struct Tank {
  std::string node;            ///< structural node of the tank bottom (carries the liquid)
  double liquid_height = 0.0;  ///< h_T, m (> 0)
  double area = 0.0;           ///< A_T, m^2 (> 0)
  double outlet_area = 0.0;    ///< A_1, m^2 (0 < A_1 <= A_T)
};

/// How a lumped line's segment is built from its series impedance Z and shunt admittance Y.
enum class LineSection {
  kL,   ///< L-section: Z, then Y at the outlet (first order in 1/n; the default)
  kPi,  ///< pi-section: Y/2, Z, Y/2 (symmetric, second order in 1/n)
};

/// Lumped line: L = rho l / A, C = A l / (rho a^2), Z = R + sL per segment (l/n, R/n);
/// `segments` equal sub-segments in series. L-section: p_out = p_in - Z q_in,
/// q_out = q_in - sC p_out. Pi-section: half the compliance on each side of Z (a chain of n
/// has n + 1 compliances, the inner ones whole).
struct LineElement {
  double length = 0.0;                    ///< l, m (> 0)
  double area = 0.0;                      ///< A, m^2 (> 0)
  double wave_speed = 0.0;                ///< a, m/s (> 0)
  double resistance = 0.0;                ///< R, Pa s/m^3 (total, >= 0)
  int segments = 1;                       ///< n >= 1; 0 = auto (see FeedSystemDescription)
  LineSection section = LineSection::kL;  ///< the segment's form (`section: L | pi`)
};

/// Distributed (transmission) line, transcendental in s. With the totals L = rho l / A,
/// C = A l / (rho a^2) and R (total resistance, uniform along the line):
/// w = sqrt((R + sL) sC) (= s l / a when lossless),
/// T = [[cosh w, -(R + sL) sinh(w)/w], [-sC sinh(w)/w, cosh w]].
struct DistributedLineElement {
  double length = 0.0;
  double area = 0.0;
  double wave_speed = 0.0;
  double resistance = 0.0;  ///< total resistance of the line, Pa s/m^3 (>= 0)
};

/// Compliance: p_out = p_in, q_out = q_in - sC p_in.
struct ComplianceElement {
  double compliance = 0.0;  ///< C, m^3/Pa (> 0)
};

/// Accumulator (side branch): Z_a = R_a + s L_a + 1/(s C_a); p_out = p_in,
/// q_out = q_in - p_in / Z_a.
struct AccumulatorElement {
  double compliance = 0.0;  ///< C_a, m^3/Pa (> 0)
  double inertance = 0.0;   ///< L_a, kg/m^4 (>= 0)
  double resistance = 0.0;  ///< R_a, Pa s/m^3 (>= 0)
};

/// Junction into `branches` equal parallel branches: p_out = p_in, q_out = q_in / N.
struct JunctionElement {
  int branches = 1;
};

/// Pump (moves with a structural node). Z_p = R_p + s L_p;
/// T = [[1 + m + sC_b Z_p, -Z_p], [-sC_b, 1]]; its motion adds e = A_p [-Z_p; 1] xdot_pump
/// at its outlet (seed T^S).
struct PumpElement {
  std::string node;                    ///< structural node of the pump
  double inlet_area = 0.0;             ///< A_p, m^2 (> 0)
  double cavitation_compliance = 0.0;  ///< C_b, m^3/Pa (>= 0)
  double gain = 0.0;                   ///< m, dynamic gain (> -1)
  double resistance = 0.0;             ///< R_p, Pa s/m^3 (>= 0)
  double inertance = 0.0;              ///< L_p, kg/m^4 (>= 0)
  double steady_flow = 0.0;            ///< Q_s, m^3/s per pump (>= 0)
};

/// Element whose transfer matrix is measured: T(j omega) at tabulated frequencies,
/// interpolated linearly in frequency (real and imaginary parts of each entry).
/// T(-j omega) = conj(T(j omega)). Defined only on the imaginary axis and inside the
/// table's band (see MeasuredElementError).
struct MeasuredElement {
  std::string source;                ///< where the table came from (file), for messages
  std::vector<double> frequency_hz;  ///< strictly increasing, >= 0, at least 4 points
  std::vector<Matrix2cd> transfer;   ///< T(j 2 pi f) at each frequency
};

using Element = std::variant<LineElement, DistributedLineElement, ComplianceElement,
                             AccumulatorElement, JunctionElement, PumpElement, MeasuredElement>;

/// "line", "distributed_line", ... (the `type` key of the model file).
std::string elementTypeName(const Element& element);

/// Chamber (end of the chain, at the thrust node): p_c = Z_c q_c with
/// Z_c = rho c* / (A_t (1 + tau s)) exp(-s tau_d) (seed Z^(7)); F4 = N A_t C_f p_c.
struct Chamber {
  std::string node;                 ///< structural node where the thrust acts
  double cstar = 0.0;               ///< c*, m/s (> 0)
  double throat_area = 0.0;         ///< A_t, m^2 (> 0)
  double thrust_coefficient = 0.0;  ///< C_f (> 0)
  double time_lag = 0.0;            ///< tau, s (>= 0)
  double delay = 0.0;               ///< tau_d, s (>= 0)
};

/// How the ducts move (docs/propulsion.md, "Kinematics").
///  * kRelative (default): every element moves with a structural node (its `node`, or the
///    tank node upstream of the pump and the pump node from the pump on); the chain's flow
///    q is the flow relative to the duct wall; friction and inertance act on it; every
///    line (axial, flowing aft) carries the inertial pressure rho l s xdot_node; where the
///    node changes the relative flow changes by A (xdot_new - xdot_old); the pump's
///    momentum term is 2 rho Q_s q_rel / A_p. R(s) [1; 1] = O(s) (Galilean invariance).
///  * kSeed: the seed's equations exactly (ducts fixed in space, absolute flow).
enum class Kinematics { kRelative, kSeed };

/// "relative" / "seed".
std::string kinematicsName(Kinematics kinematics);

/// The terms by which kRelative differs from kSeed, each of which can be switched back to
/// the seed's form alone. For analysis and tests (docs/pogo.md, "How the roots moved, seed ->
/// relative"): no model-file key sets them, and every model gets all of them. All false under
/// kRelative is kSeed exactly. Under kSeed they are ignored.
struct KinematicsTerms {
  /// Tank outlet (seed eq. 1) and F1 (seed eq. 4) on the flow relative to the tank:
  /// rho h_T xdot_T instead of rho h_T (1 - A_1/A_T) xdot_T, F1 without A_1 xdot_T.
  bool tank_outlet = true;
  /// Each line's inertial pressure s rho l xdot_node (absent in the seed).
  bool inertial_pressure = true;
  /// The relative flow gains A (xdot_new - xdot_old) where the node changes (the joint at
  /// the pump inlet by the default rule) instead of the seed's A_p xdot_pump (seed T^S).
  bool node_joints = true;
  /// F3's momentum flux 2 rho Q_s q_rel / A_p instead of rho Q_s (2 q / A_p + xdot_pump).
  bool pump_momentum = true;

  [[nodiscard]] static KinematicsTerms none() { return {false, false, false, false}; }
  friend bool operator==(const KinematicsTerms&, const KinematicsTerms&) = default;
};

/// How one element of the chain moves (kRelative; under kSeed every field is zero).
struct DuctMotion {
  int column = 0;  ///< velocity column of the element's node (index into velocityNodes())
  /// Joint at the element's inlet where the node changes: the relative flow gains
  /// joint_area (xdot[column] - xdot[joint_from]). 0 when the node does not change.
  double joint_area = 0.0;
  int joint_from = 0;
  /// rho l of one segment (line) or of the whole line (distributed line), kg/m^2: the
  /// inertial pressure s rho l xdot[column] of an axial duct flowing aft. 0 otherwise.
  double inertial_mass = 0.0;
};

/// Everything that defines a feed system, as read from a model file.
struct FeedSystemDescription {
  double density = 0.0;  ///< rho, kg/m^3 (> 0)
  int engines = 1;       ///< N (>= 1); must equal the product of the junction branches
  Tank tank;
  std::vector<Element> feedline;  ///< in flow order from the tank outlet; exactly one pump
  Chamber chamber;
  Kinematics kinematics = Kinematics::kRelative;
  /// Which of the relative kinematics' terms are on (kRelative only; all by default).
  KinematicsTerms relative_terms;
  /// `node` of each feedline element (kRelative): "" = the default rule (the tank node
  /// upstream of the pump, the pump node from the pump on); otherwise any structural node
  /// (a node other than the tank and pump nodes adds a velocity column to R). Empty
  /// vector = all by the rule. The pump's entry is ignored (it moves with
  /// PumpElement::node). Under kSeed the entries are not used (R has the two columns).
  std::vector<std::string> element_nodes;
  /// The structure's node names in index order: the velocity columns of the nodes other
  /// than the tank and pump nodes follow this order. Empty: the order in which the
  /// feedline first names them.
  std::vector<std::string> node_order;
  /// `segments: auto` (LineElement::segments == 0) picks the smallest count whose own modes
  /// up to this frequency are within 1 % of the distributed line's (lumping.h).
  double auto_segments_fmax_hz = 60.0;
};

/// Rows of R(s) (forces) and its first two columns (velocities); columns 2.. are the
/// other nodes of FeedSystem::velocityNodes().
enum class ForceRow { kTankMomentum = 0, kTankPressure = 1, kPump = 2, kThrust = 3 };
enum class VelocityColumn { kTank = 0, kPump = 1 };

/// The immutable feed-system model. Cheap to evaluate: velocityImpedance(s, r) allocates
/// nothing once r has its size and uses fixed-size 2 x 2 complex products; s-independent
/// coefficients are computed once in the constructor. Thread-safe (const).
class FeedSystem {
 public:
  /// Validates the description (throws InputError naming the element and field, with the
  /// expected range and the value found) and precomputes the evaluation coefficients.
  explicit FeedSystem(FeedSystemDescription description);
  // Defined in feed_system.cpp, where the prepared elements' type is complete.
  ~FeedSystem();
  FeedSystem(const FeedSystem& other);
  FeedSystem(FeedSystem&& other) noexcept;
  FeedSystem& operator=(const FeedSystem& other);
  FeedSystem& operator=(FeedSystem&& other) noexcept;

  [[nodiscard]] const FeedSystemDescription& description() const { return description_; }
  [[nodiscard]] double density() const { return description_.density; }
  [[nodiscard]] int engines() const { return description_.engines; }
  [[nodiscard]] const Tank& tank() const { return description_.tank; }
  [[nodiscard]] const Chamber& chamber() const { return description_.chamber; }
  [[nodiscard]] const std::vector<Element>& feedline() const { return description_.feedline; }
  [[nodiscard]] Kinematics kinematics() const { return description_.kinematics; }
  /// The terms of the relative kinematics in effect: description().relative_terms under
  /// kRelative, KinematicsTerms::none() under kSeed.
  [[nodiscard]] KinematicsTerms kinematicsTerms() const;
  /// The node feedline()[index] moves with: its `node`, or by the default rule the tank
  /// node upstream of the pump and the pump node from the pump on. Under kSeed only the
  /// pump moves (the result is still the node the rule names).
  [[nodiscard]] const std::string& elementNode(std::size_t index) const;
  /// Motion of feedline()[index] (DuctMotion; all zero under kSeed).
  [[nodiscard]] const DuctMotion& elementMotion(std::size_t index) const {
    return motion_.at(index);
  }

  /// Structural node names. R rows 0,1 act at tankNode(), row 2 at pumpNode(), row 3 at
  /// chamberNode(); column j is the velocity of velocityNodes()[j]: tankNode(), pumpNode(),
  /// then the other nodes named by elements (in FeedSystemDescription::node_order).
  [[nodiscard]] const std::string& tankNode() const { return description_.tank.node; }
  [[nodiscard]] const std::string& pumpNode() const;
  [[nodiscard]] const std::string& chamberNode() const { return description_.chamber.node; }
  /// The node of each velocity column of R (at least the tank and the pump node; the two
  /// may be the same name).
  [[nodiscard]] const std::vector<std::string>& velocityNodes() const { return velocity_nodes_; }
  [[nodiscard]] int velocityColumns() const { return static_cast<int>(velocity_nodes_.size()); }
  /// The node each force row acts on: tank, tank, pump, chamber.
  [[nodiscard]] std::vector<std::string> forceNodes() const;
  /// Names of the force rows: "F1 tank momentum", "F2 tank pressure", "F3 pump", "F4 thrust".
  [[nodiscard]] static const std::vector<std::string>& forceNames();
  /// Index of the pump in feedline().
  [[nodiscard]] std::size_t pumpIndex() const { return pump_index_; }
  /// Number of parallel pumps N_p (product of junction branches upstream of the pump).
  [[nodiscard]] int parallelPumps() const { return parallel_pumps_; }

  /// True when R(s) is not rational: a distributed line or a chamber delay is present.
  [[nodiscard]] bool isTranscendental() const { return transcendental_; }
  /// True when a measured element is present (R(s) defined only on the imaginary axis).
  [[nodiscard]] bool hasMeasuredElements() const { return measured_; }
  /// True when the chain is lumped: no distributed line, no delay, no measured element
  /// (R(s) is rational; the state-space route of state_space.h applies).
  [[nodiscard]] bool isLumped() const { return !transcendental_ && !measured_; }

  /// R(s), 4 x velocityColumns(), F = R(s) xdot (seed eq. 8), for any complex s.
  /// Throws MeasuredElementError when a measured element is present and s is off the
  /// imaginary axis (|Re s| > 1e-9 |s|) or outside its band.
  [[nodiscard]] MatrixXcd velocityImpedance(Complex s) const;
  /// The same into r (resized; no heap allocation when r already has the size).
  void velocityImpedance(Complex s, MatrixXcd& r) const;

  /// M_pq = lim_{s -> +inf} R(s)/s (4 x velocityColumns(), kg): the propulsion "added mass" of seed
  /// eqs 14 and 25. Computed analytically from the leading-order (inductive) network:
  /// compliances, resistive shunts and the chamber hold the order-s pressure at zero,
  /// inertances carry it. A distributed line acts, as s -> +inf along the real axis, like
  /// a matched line (finite input impedance) and so grounds both its ends; the chamber
  /// delay does not change the limit. Row 3 (thrust) is always zero.
  /// Throws MeasuredElementError when a measured element is present.
  [[nodiscard]] MatrixXd asymptoticAddedMass() const;

  /// Transfer matrix of feedline()[index] at s (without the pump-motion term).
  [[nodiscard]] Matrix2cd elementTransferMatrix(std::size_t index, Complex s) const;
  /// T(s) = T_n ... T_1, product of all elements (seed eq. 3, junctions included).
  [[nodiscard]] Matrix2cd chainTransferMatrix(Complex s) const;
  /// The denominator of seed eq. 3 from the transfer-matrix product T = T_n ... T_1:
  /// Delta(s) = Z_c T22 - T12 - s (rho h_T / A_T) (Z_c T21 - T11). The poles of R(s) are
  /// its zeros. For checks at moderate |s| (T's entries grow with frequency).
  [[nodiscard]] Complex characteristicFunction(Complex s) const;
  /// Z_c(s) of the chamber.
  [[nodiscard]] Complex chamberImpedance(Complex s) const;
  /// T^S(s): the pump-motion vector e carried to the chamber by the elements after the
  /// pump (seed eq. 3), per unit xdot_pump.
  [[nodiscard]] Vector2cd pumpMotionVector(Complex s) const;

 private:
  /// s-independent numbers of one element, precomputed for the evaluation loop (defined in
  /// feed_system.cpp: an implementation detail).
  struct Prepared;
  [[nodiscard]] Matrix2cd transfer(const Prepared& element, Complex s) const;
  void prepareColumns();
  void prepareMotion();
  [[nodiscard]] int columnOf(std::size_t index) const;

  FeedSystemDescription description_;
  std::vector<Prepared> prepared_;
  std::vector<DuctMotion> motion_;
  std::vector<std::string> velocity_nodes_;
  std::size_t pump_index_ = 0;
  int parallel_pumps_ = 1;
  bool transcendental_ = false;
  bool measured_ = false;
  double tank_a_ = 0.0;          // rho h_T (1 - A_1/A_T) (seed), rho h_T (relative)
  double f1_area_ = 0.0;         // A_1 in F1 = rho h_T s (q_1 + A_1 xdot_T) (seed), 0 (relative)
  double pump_injection_ = 0.0;  // A_p xdot_pump added at the pump outlet (seed only)
  double pump_velocity_term_ = 0.0;  // 1: seed eq. 6's rho Q_s xdot_pump in F3; 0 (relative)
  double tank_b_ = 0.0;              // rho h_T / A_T
  double chamber_k_ = 0.0;           // rho c* / A_t
};

/// The structural DOFs of R's rows (forceNodes()) and columns (velocityNodes()), each node's
/// DOF given by dof_of (e.g. StructuralModel::dofIndex).
CouplingDofs couplingDofs(const FeedSystem& feed,
                          const std::function<Eigen::Index(const std::string&)>& dof_of);

/// Transfer matrix of one element at s (density rho); the pump's motion term is not
/// included (see PumpElement). Throws MeasuredElementError off the axis / outside the band.
Matrix2cd elementTransferMatrix(const Element& element, double density, Complex s);

}  // namespace lvstab::propulsion
