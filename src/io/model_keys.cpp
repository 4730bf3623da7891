// lvstab — the shape table of the model file (see lvstab/io/model_keys.h).
#include "lvstab/io/model_keys.h"

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "model_keys_internal.h"

namespace lvstab::io {

namespace {

constexpr bool kRequired = true;
constexpr bool kOptional = false;

KeySpec integer(std::string_view name, bool required) {
  return {name, KeyKind::kInteger, required};
}
KeySpec schedule(std::string_view name, bool required) {
  return {name, KeyKind::kSchedule, required};
}
KeySpec id(std::string_view name, bool required, std::string_view description) {
  return {name, KeyKind::kId, required, {}, description};
}
KeySpec text(std::string_view name, std::string_view description) {
  return {name, KeyKind::kText, kOptional, {}, description};
}
KeySpec choice(std::string_view name, bool required, std::string_view choices,
               std::string_view description) {
  return {name, KeyKind::kChoice, required, choices, description};
}
KeySpec object(std::string_view name, bool required, std::string_view ref) {
  return {name, KeyKind::kObject, required, ref};
}
KeySpec objectList(std::string_view name, bool required, std::string_view ref, int min_items = 0) {
  return {name, KeyKind::kObjectList, required, ref, {}, min_items};
}
KeySpec file(std::string_view name, bool required, std::string_view description) {
  return {name, KeyKind::kFile, required, {}, description};
}

// The `type` key of a feed-line element and its shapes; the junction's shape differs between
// the shorthand (`branches: N`) and a network system (`branches: N` or a list of branches).
KeySpec elementType() {
  return choice("type", kRequired,
                "line|distributed_line|compliance|accumulator|junction|pump|measured",
                "kind of feed element");
}
std::vector<VariantSpec> elementVariants(const char* junction_spec) {
  return {{"type", "line", "propulsion.line"},
          {"type", "distributed_line", "propulsion.distributed_line"},
          {"type", "compliance", "propulsion.compliance"},
          {"type", "accumulator", "propulsion.accumulator"},
          {"type", "junction", junction_spec},
          {"type", "pump", "propulsion.pump"},
          {"type", "measured", "propulsion.measured"}};
}

/// `node` of a feed element: the structural node the element moves with.
KeySpec feedNode() {
  return id("node", kOptional,
            "structural node the element moves with: any node of the structure (a node other "
            "than the tank and pump nodes adds a velocity column to R)");
}

/// `type` of the feed element variant `name`.
KeySpec feedType(std::string_view name) {
  return choice("type", kRequired, name, "kind of feed element");
}

std::vector<ObjectSpec> topAndStructure() {
  return {
      {"model",
       "",
       "An lvstab vehicle model file (docs/*.md).",
       {text("name", "name of the vehicle, used in reports"),
        text("description", "free text"),
        {"allow_implausible",
         KeyKind::kBool,
         kOptional,
         {},
         "accept numbers outside their plausible range (still inside the valid range)"},
        object("structure", kOptional, "structure"),
        object("propulsion", kOptional, "propulsion"),
        object("pogo", kOptional, "pogo"),
        object("flight", kOptional, "flight"),
        {"dispersions",
         KeyKind::kOpaque,
         kOptional,
         {},
         "parameter dispersions read by `lvstab dispersion` (docs/uncertainty.md)"}},
       {{RuleKind::kAtLeastOne, {"structure", "propulsion", "flight"}}}},
      {"structure",
       "structure",
       "Longitudinal structural model (docs/structure.md): nodes, springs and bars, or matrices.",
       {objectList("nodes", kOptional, "structure.node"),
        objectList("springs", kOptional, "structure.spring"),
        object("bars", kOptional, "structure.bars"),
        object("matrices", kOptional, "structure.matrices"),
        object("damping", kOptional, "structure.damping")},
       {{RuleKind::kExactlyOne, {"nodes|springs|bars", "matrices"}}}},
      {"structure.node",
       "structure.nodes[]",
       "A lumped mass (one axial DOF).",
       {id("id", kRequired, "node id, unique in the structure"), schedule("mass", kRequired)}},
      {"structure.spring",
       "structure.springs[]",
       "An axial spring between two nodes.",
       {{"between", KeyKind::kIdList, kRequired, {}, "the ids of the two nodes", 2, 2},
        schedule("stiffness", kRequired)}},
      {"structure.bars",
       "structure.bars",
       "A chain of axial bar elements through stations, aft to forward.",
       {choice("mass", kOptional, "consistent|lumped", "element mass matrices"),
        objectList("stations", kRequired, "structure.station", 2)}},
      {"structure.station",
       "structure.bars.stations[]",
       "A station of the bar chain; mass_per_length and EA are required on every station but "
       "the last, which must not have them (nor elements).",
       {id("id", kRequired, "node id of the station"), schedule("position", kRequired),
        schedule("mass_per_length", kOptional), schedule("EA", kOptional),
        integer("elements", kOptional), schedule("mass", kOptional)}},
      {"structure.matrices",
       "structure.matrices",
       "Mass, stiffness (and damping) matrices in Matrix Market files.",
       {{"time",
         KeyKind::kNumberList,
         kOptional,
         {},
         "flight times of a structure given per time (then mass, stiffness, damping: one file "
         "each or a list with one file per time)",
         1},
        {"mass", KeyKind::kFileOrList, kRequired, {}, "Matrix Market file of the mass matrix"},
        {"stiffness",
         KeyKind::kFileOrList,
         kRequired,
         {},
         "Matrix Market file of the stiffness matrix"},
        {"damping",
         KeyKind::kFileOrList,
         kOptional,
         {},
         "Matrix Market file of the damping matrix"},
        {"dofs", KeyKind::kIdList, kRequired, {}, "one label per row of the matrices"}}},
      {"structure.damping",
       "structure.damping",
       "Structural damping: modal ratios or Rayleigh coefficients.",
       {{"modal",
         KeyKind::kNumberOrList,
         kOptional,
         {},
         "one ratio for every elastic mode, or a list with one per elastic mode"},
        object("rayleigh", kOptional, "structure.rayleigh")},
       {{RuleKind::kExactlyOne, {"modal", "rayleigh"}}}},
      {"structure.rayleigh",
       "structure.damping.rayleigh",
       "C = alpha M + beta K.",
       {schedule("alpha", kOptional), schedule("beta", kOptional)},
       {{RuleKind::kAtLeastOne, {"alpha", "beta"}}}},
  };
}

std::vector<ObjectSpec> propulsionAndPogo() {
  return {
      {"propulsion",
       "propulsion",
       "Propulsion (docs/propulsion.md): one feed system (the shorthand: density, engines, tank, "
       "feedline, chamber) or a network of feed systems and engines (systems, engines).",
       {choice("kinematics", kOptional, "relative|seed",
               "which velocities drive the feed line (docs/propulsion.md)"),
        schedule("lumping_fmax_hz", kOptional), schedule("axial_acceleration", kOptional)},
       {},
       {{"systems", "", "propulsion.network"}, {"", "", "propulsion.single", true}}},
      {"propulsion.single",
       "propulsion",
       "Propellant feed system, the one-system shorthand (docs/propulsion.md): tank, feed line "
       "elements, chamber.",
       {schedule("density", kRequired), integer("engines", kRequired),
        choice("kinematics", kOptional, "relative|seed",
               "which velocities drive the feed line (docs/propulsion.md)"),
        schedule("lumping_fmax_hz", kOptional), schedule("axial_acceleration", kOptional),
        object("tank", kRequired, "propulsion.tank"),
        objectList("feedline", kRequired, "propulsion.element", 1),
        object("chamber", kRequired, "propulsion.chamber")}},
      {"propulsion.network",
       "propulsion",
       "A propulsion network (docs/propulsion.md, \"Model file: propulsion networks\"): feed "
       "systems, each a tank and a tree of element chains, and the engines they feed.",
       {choice("kinematics", kOptional, "relative|seed",
               "which velocities drive the feed lines (docs/propulsion.md)"),
        schedule("lumping_fmax_hz", kOptional), schedule("axial_acceleration", kOptional),
        objectList("systems", kRequired, "propulsion.system", 1),
        objectList("engines", kRequired, "propulsion.engine", 1)}},
      {"propulsion.system",
       "propulsion.systems[]",
       "One feed system: a propellant, its tank and its feed line from the tank outlet (a tree: "
       "an explicit junction ends a chain and lists its branches).",
       {id("name", kRequired,
           "name of the system, unique; engines refer to its outlets as <name> or "
           "<name>/<branch>"),
        schedule("density", kRequired), object("tank", kRequired, "propulsion.tank"),
        objectList("feedline", kRequired, "propulsion.network_element", 1)}},
      {"propulsion.network_element",
       "propulsion.systems[].feedline[]",
       "A feed line element of a system, in flow order; a junction may list its branches.",
       {elementType()},
       {},
       elementVariants("propulsion.network_junction")},
      {"propulsion.network_junction",
       "propulsion.systems[].feedline[]",
       "A junction: `branches: N` splits the flow into N identical branches downstream (the "
       "symmetric shorthand); `branches: [{name, feedline}, ...]` lists them, each its own chain "
       "(it must be the last element of its feed line and has no node).",
       {feedType("junction"),
        feedNode(),
        {"branches", KeyKind::kIntegerOrObjectList, kRequired, "propulsion.branch",
         "the number of identical branches, or the list of the branches", 1}}},
      {"propulsion.branch",
       "propulsion.systems[].feedline[].branches[]",
       "A branch of an explicit junction: its outlet name and its chain of elements.",
       {id("name", kRequired,
           "name of the branch, unique in its system; a branch without an explicit junction of "
           "its own is the outlet <system>/<name>"),
        objectList("feedline", kRequired, "propulsion.network_element", 1)}},
      {"propulsion.engine",
       "propulsion.engines[]",
       "An engine (or `count` identical engines behind symmetric junctions): its thrust node, "
       "its chamber and the outlets that feed it.",
       {id("name", kRequired, "name of the engine, unique"),
        id("node", kRequired, "structural node where the thrust acts"), integer("count", kOptional),
        object("chamber", kRequired, "propulsion.network_chamber"),
        object("feeds", kRequired, "propulsion.feeds")}},
      {"propulsion.network_chamber",
       "propulsion.engines[].chamber",
       "The engine's combustion chamber; fed by two propellants it needs mixture_ratio (with "
       "cstar_mixture_slope) or pressure_gains.",
       {schedule("cstar", kRequired), schedule("throat_area", kRequired),
        schedule("thrust_coefficient", kRequired), schedule("time_lag", kRequired),
        schedule("delay", kOptional), schedule("mixture_ratio", kOptional),
        schedule("cstar_mixture_slope", kOptional),
        object("pressure_gains", kOptional, "propulsion.pressure_gains")},
       {{RuleKind::kAtMostOne, {"mixture_ratio|cstar_mixture_slope", "pressure_gains"}}}},
      {"propulsion.pressure_gains",
       "propulsion.engines[].chamber.pressure_gains",
       "The chamber pressure per volumetric flow of each propellant into one chamber, "
       "G_o and G_f (they replace the gains from c*, mixture_ratio and cstar_mixture_slope).",
       {schedule("oxidizer", kRequired), schedule("fuel", kRequired)}},
      {"propulsion.feeds",
       "propulsion.engines[].feeds",
       "The outlets feeding the chamber: one (a one-propellant chamber) or both.",
       {id("oxidizer", kOptional, "the oxidizer outlet: <system> or <system>/<branch>"),
        id("fuel", kOptional, "the fuel outlet: <system> or <system>/<branch>")},
       {{RuleKind::kAtLeastOne, {"oxidizer", "fuel"}}}},
      {"propulsion.tank",
       "propulsion.tank",
       "The tank outlet.",
       {id("node", kRequired, "structural node of the tank bottom (carries the liquid column)"),
        schedule("liquid_height", kRequired), schedule("area", kRequired),
        schedule("outlet_area", kRequired), schedule("ullage_pressure", kOptional)}},
      {"propulsion.element",
       "propulsion.feedline[]",
       "A feed line element, tank to engine; exactly one is a pump.",
       {elementType()},
       {},
       elementVariants("propulsion.junction")},
      {"propulsion.line",
       "propulsion.feedline[]",
       "A lumped line.",
       {feedType("line"),
        feedNode(),
        schedule("length", kRequired),
        schedule("area", kRequired),
        schedule("wave_speed", kRequired),
        schedule("resistance", kOptional),
        {"segments",
         KeyKind::kIntegerOrAuto,
         kOptional,
         {},
         "lumped segments, or auto (enough for propulsion.lumping_fmax_hz)"},
        choice("section", kOptional, "L|pi",
               "segment form: L (Z, then the compliance; first order in 1/segments, the "
               "default) or pi (half the compliance, Z, half the compliance; second order)")}},
      {"propulsion.distributed_line",
       "propulsion.feedline[]",
       "A distributed (wave) line.",
       {feedType("distributed_line"), feedNode(), schedule("length", kRequired),
        schedule("area", kRequired), schedule("wave_speed", kRequired),
        schedule("resistance", kOptional)}},
      {"propulsion.compliance",
       "propulsion.feedline[]",
       "A compliance element.",
       {feedType("compliance"), feedNode(), schedule("compliance", kRequired)}},
      {"propulsion.accumulator",
       "propulsion.feedline[]",
       "An accumulator.",
       {feedType("accumulator"), feedNode(), schedule("compliance", kRequired),
        schedule("inertance", kOptional), schedule("resistance", kOptional)}},
      {"propulsion.junction",
       "propulsion.feedline[]",
       "A junction splitting the flow into equal branches.",
       {feedType("junction"), feedNode(), integer("branches", kRequired)}},
      {"propulsion.pump",
       "propulsion.feedline[]",
       "The pump (exactly one per feed line).",
       {feedType("pump"), id("node", kRequired, "structural node the pump is mounted on"),
        schedule("inlet_area", kRequired), schedule("cavitation_compliance", kOptional),
        schedule("gain", kOptional), schedule("resistance", kOptional),
        schedule("inertance", kOptional), schedule("steady_flow", kRequired),
        object("inlet_pressure", kOptional, "propulsion.inlet_pressure")}},
      {"propulsion.inlet_pressure",
       "propulsion.feedline[].inlet_pressure",
       "Cavitation compliance and gain of the pump from its inlet pressure p_in = p_u + rho a_x "
       "(h_T + dz) - dp_loss (docs/propulsion.md); cavitation_compliance and gain each given "
       "here or on the pump, not both.",
       {schedule("line_height", kOptional),
        schedule("line_loss", kOptional),
        schedule("vapor_pressure", kOptional),
        {"pressure", KeyKind::kNumberList, kOptional, {}, "inlet pressures of the table, Pa", 2},
        {"npsh",
         KeyKind::kNumberList,
         kOptional,
         {},
         "net positive suction heads of the table, m",
         2},
        {"cavitation_compliance",
         KeyKind::kNumberList,
         kOptional,
         {},
         "C_b at each table point, m^3/Pa",
         2},
        {"gain", KeyKind::kNumberList, kOptional, {}, "m at each table point", 2}},
       {{RuleKind::kExactlyOne, {"pressure", "npsh"}}}},
      {"propulsion.measured",
       "propulsion.feedline[]",
       "A measured transfer matrix (CSV: frequency_hz, re_T11, im_T11, ...).",
       {feedType("measured"), feedNode(),
        file("file", kRequired, "CSV file of the measured transfer matrix")}},
      {"propulsion.chamber",
       "propulsion.chamber",
       "The combustion chamber.",
       {id("node", kRequired, "structural node of the chamber"), schedule("cstar", kRequired),
        schedule("throat_area", kRequired), schedule("thrust_coefficient", kRequired),
        schedule("time_lag", kRequired), schedule("delay", kOptional)}},
      {"pogo",
       "pogo",
       "POGO analysis settings (docs/pogo.md); command-line options override them.",
       {choice("method", kOptional, "direct|fast|exact|all", "eigenvalue method"),
        schedule("fmin_hz", kOptional),
        schedule("fmax_hz", kOptional),
        schedule("decay_limit_rad_s", kOptional),
        integer("fit_order", kOptional),
        integer("max_fit_order", kOptional),
        schedule("fit_tolerance", kOptional),
        schedule("fit_fmin_hz", kOptional),
        schedule("fit_fmax_hz", kOptional),
        integer("fit_samples", kOptional),
        integer("max_fit_samples", kOptional),
        schedule("refine_tolerance", kOptional),
        integer("refine_max_iterations", kOptional),
        schedule("direct_grid_hz", kOptional),
        {"reduction_cutoff_hz",
         KeyKind::kNumberOrAuto,
         kOptional,
         {},
         "Craig-Bampton cut-off, Hz: auto (3 x fmax), a number > 0, or 0 for none"}},
       {},
       {},
       true},
  };
}

/// `omega` and `frequency_hz` of a frequency given either way.
std::vector<KeySpec> frequencyKeys(bool required_damping) {
  return {schedule("omega", kOptional), schedule("frequency_hz", kOptional),
          schedule("damping", required_damping)};
}

const KeyRule kOneFrequency{RuleKind::kExactlyOne, {"omega", "frequency_hz"}};

std::vector<ObjectSpec> flightPlanes() {
  return {
      {"flight",
       "flight",
       "Short-period flight model (docs/flight.md): one plane, or `pitch:` and/or `yaw:`.",
       {},
       {},
       {{"pitch|yaw", "", "flight.planes"}, {"", "", "flight.plane", true}}},
      {"flight.planes",
       "flight",
       "The pitch and yaw planes; with `coupled: true` the three-axis form (both planes, "
       "`roll`, `couplings`).",
       {object("pitch", kOptional, "flight.plane"),
        object("yaw", kOptional, "flight.plane"),
        {"coupled",
         KeyKind::kBool,
         kOptional,
         {},
         "the coupled three-axis form (docs/flight.md \"Coupled equations\"); needs both "
         "planes in the physical form and `roll`"},
        object("roll", kOptional, "flight.roll"),
        object("couplings", kOptional, "flight.couplings"),
        objectList("engines", kOptional, "flight.tvc_engine"),
        choice("tvc_mixing", kOptional, "standard|explicit",
               "which engine deflects for the pitch, yaw and roll commands: the standard rule, or "
               "each engine's `mixing` (docs/flight.md \"Engines and TVC mixing\")")}},
      {"flight.roll",
       "flight.roll",
       "The roll channel of the coupled form: rigid roll axis, autopilot, actuator "
       "(`control_moment` is required unless `flight.engines` gives it).",
       {schedule("inertia", kRequired), schedule("damping", kOptional),
        schedule("control_moment", kOptional),
        object("autopilot", kRequired, "flight.roll_autopilot"),
        object("actuator", kRequired, "flight.roll_actuator")}},
      {"flight.roll_autopilot",
       "flight.roll.autopilot",
       "Roll autopilot delta_r,c = -(k_phi phi + k_phi_dot phidot).",
       {schedule("k_phi", kRequired), schedule("k_phi_dot", kRequired)}},
      {"flight.roll_actuator",
       "flight.roll.actuator",
       "Second-order roll actuator (no delay).",
       frequencyKeys(kRequired),
       {kOneFrequency}},
      {"flight.couplings",
       "flight.couplings",
       "Couplings of the coupled form: products of inertia, lateral CG offset, bending local "
       "angle of attack, gravity (axis angle from the vertical; all 0 / off by default).",
       {schedule("i_xy", kOptional),
        schedule("i_xz", kOptional),
        schedule("i_yz", kOptional),
        schedule("cg_offset_y", kOptional),
        schedule("cg_offset_z", kOptional),
        {"bending_local_alpha",
         KeyKind::kBool,
         kOptional,
         {},
         "the angle of attack at the centre of pressure includes the local bending slope and "
         "velocity"},
        schedule("axis_angle_from_vertical_deg", kOptional),
        schedule("gravity", kOptional)}},
      {"flight.plane",
       "flight",
       "One plane: physical quantities, or the coefficients of the equations.",
       {choice("form", kOptional, "physical|coefficients", "how the plane is given")},
       {},
       {{"form", "coefficients", "flight.plane_coefficients"},
        {"form", "physical", "flight.plane_physical", true}}},
      {"flight.plane_physical",
       "flight",
       "A plane in physical form.",
       {choice("form", kOptional, "physical", "how the plane is given"),
        object("vehicle", kRequired, "flight.vehicle"),
        object("aero", kOptional, "flight.aero"),
        object("propulsion", kRequired, "flight.propulsion"),
        objectList("engines", kOptional, "flight.tvc_engine"),
        choice("tvc_mixing", kOptional, "standard|explicit",
               "which engine deflects for the pitch, yaw and roll commands: the standard rule, or "
               "each engine's `mixing` (docs/flight.md \"Engines and TVC mixing\")"),
        objectList("bending", kOptional, "flight.bending_physical"),
        objectList("slosh", kOptional, "flight.slosh"),
        {"slosh_bending_coupling",
         KeyKind::kBool,
         kOptional,
         {},
         "the slosh masses' share of the bending motion, m_j phi_i(x_j) qddot_i in the rigid "
         "equations (default true; docs/flight.md)"},
        object("actuator", kRequired, "flight.actuator"),
        object("sensors", kRequired, "flight.sensors"),
        object("autopilot", kRequired, "flight.autopilot"),
        object("wind", kOptional, "flight.wind")}},
      {"flight.plane_coefficients",
       "flight",
       "A plane in coefficient form.",
       {choice("form", kRequired, "coefficients", "how the plane is given"),
        object("coefficients", kRequired, "flight.coefficients"),
        objectList("bending", kOptional, "flight.bending_coefficients"),
        object("actuator", kRequired, "flight.actuator"),
        object("autopilot", kRequired, "flight.autopilot"),
        object("wind", kOptional, "flight.wind")}},
      {"flight.vehicle",
       "flight.vehicle",
       "Rigid-body mass properties.",
       {schedule("mass", kRequired), schedule("inertia", kRequired),
        schedule("cg_station", kRequired), schedule("cg_offset", kOptional)}},
      {"flight.aero",
       "flight.aero",
       "Aerodynamics: centre of pressure or mu_alpha.",
       {schedule("velocity", kRequired), schedule("dynamic_pressure", kOptional),
        schedule("normal_force_slope", kRequired), schedule("center_of_pressure", kOptional),
        schedule("mu_alpha", kOptional), schedule("drag", kOptional)},
       {{RuleKind::kExactlyOne, {"center_of_pressure", "mu_alpha"}}}},
      {"flight.propulsion",
       "flight.propulsion",
       "Thrust and the gimballed engine (`gimballed_thrust` is required unless `flight.engines` "
       "gives the engines).",
       {schedule("gimballed_thrust", kOptional), schedule("fixed_thrust", kOptional),
        schedule("gimbal_station", kRequired), object("engine", kOptional, "flight.engine")}},
      {"flight.tvc_engine",
       "flight.engines[]",
       "One engine of a multi-engine TVC: thrust, place in the cross-section from the vehicle "
       "axis, gimbal axes, mass properties, mixing.",
       {id("name", kRequired, "name of the engine"),
        schedule("thrust", kRequired),
        {"y", KeyKind::kNumber, kOptional, {}, "position along body y (right) from the axis, m"},
        {"z", KeyKind::kNumber, kOptional, {}, "position along body z (down) from the axis, m"},
        choice("gimbal", kRequired, "pitch|yaw|both", "the gimbal axes of the engine"),
        schedule("mass", kOptional),
        schedule("cg_from_gimbal", kOptional),
        schedule("inertia_about_gimbal", kOptional),
        object("mixing", kOptional, "flight.tvc_engine_mixing")}},
      {"flight.tvc_engine_mixing",
       "flight.engines[].mixing",
       "The engine's [pitch-gimbal, yaw-gimbal] deflection per rad of each command "
       "(`tvc_mixing: explicit`).",
       {{"pitch", KeyKind::kNumberList, kOptional, {}, "deflection per rad of pitch command", 2, 2},
        {"yaw", KeyKind::kNumberList, kOptional, {}, "deflection per rad of yaw command", 2, 2},
        {"roll", KeyKind::kNumberList, kOptional, {}, "deflection per rad of roll command", 2, 2}}},
      {"flight.engine",
       "flight.propulsion.engine",
       "Mass properties of the gimballed engine.",
       {schedule("mass", kRequired), schedule("cg_from_gimbal", kRequired),
        schedule("inertia_about_gimbal", kRequired)}},
      {"flight.coefficients",
       "flight.coefficients",
       "The coefficients of the rigid-body equations.",
       {schedule("velocity", kRequired), schedule("dynamic_pressure", kOptional),
        schedule("mu_alpha", kRequired), schedule("mu_c", kRequired), schedule("a1", kRequired),
        schedule("a3", kRequired), schedule("a4", kRequired),
        schedule("gimballed_thrust", kRequired)}},
  };
}

std::vector<ObjectSpec> flightParts() {
  std::vector<KeySpec> slosh{id("name", kRequired, "name of the slosh mass (a station name)"),
                             schedule("mass", kRequired), schedule("station", kRequired),
                             schedule("pendulum_length", kOptional),
                             object("tank", kOptional, "flight.slosh_tank")};
  for (const KeySpec& k : frequencyKeys(kRequired)) slosh.push_back(k);
  std::vector<KeySpec> actuator = frequencyKeys(kRequired);
  actuator.push_back(schedule("delay", kOptional));
  actuator.push_back(integer("pade_order", kOptional));
  const KeySpec at{"at", KeyKind::kObjectMap, kRequired, "flight.mode_station",
                   "mode shape and slope at each station the model uses (gimbal, "
                   "center_of_pressure, attitude, rate, drift, slosh names)"};
  std::vector<KeySpec> bending_physical{text("name", "name of the mode (default mode1, ...)")};
  std::vector<KeySpec> bending_coefficients = bending_physical;
  for (const KeySpec& k : frequencyKeys(kRequired)) {
    bending_physical.push_back(k);
    bending_coefficients.push_back(k);
  }
  bending_physical.push_back(schedule("generalized_mass", kRequired));
  bending_physical.push_back(at);
  bending_coefficients.push_back(schedule("phi_gimbal_per_mass", kRequired));
  bending_coefficients.push_back(at);
  return {
      {"flight.slosh",
       "flight.slosh[]",
       "A slosh mass (pendulum analogue); its frequency as omega/frequency_hz, "
       "pendulum_length or tank.",
       slosh,
       {{RuleKind::kExactlyOne, {"omega|frequency_hz", "pendulum_length", "tank"}},
        {RuleKind::kAtMostOne, {"omega", "frequency_hz"}}}},
      {"flight.slosh_tank",
       "flight.slosh[].tank",
       "Cylindrical tank: the frequency of the first slosh mode.",
       {schedule("radius", kRequired), schedule("fill_depth", kRequired)}},
      {"flight.sensors",
       "flight.sensors",
       "Sensor stations.",
       {object("attitude", kRequired, "flight.sensor"), object("rate", kRequired, "flight.sensor"),
        object("drift", kOptional, "flight.sensor")}},
      {"flight.sensor", "flight.sensors.*", "A sensor.", {schedule("station", kRequired)}},
      {"flight.autopilot",
       "flight.autopilot",
       "Autopilot gains and filter sections; sample_time > 0 makes it a flight computer.",
       {schedule("k_theta", kRequired),
        schedule("k_theta_dot", kRequired),
        schedule("k_z", kOptional),
        schedule("k_z_dot", kOptional),
        objectList("filter", kOptional, "flight.filter_section"),
        {"sample_time",
         KeyKind::kNumber,
         kOptional,
         {},
         "sample time of the flight computer (absent or 0: continuous autopilot)"},
        integer("computation_delay_samples", kOptional),
        objectList("digital_filter", kOptional, "flight.digital_section")}},
      {"flight.digital_section",
       "flight.autopilot.digital_filter[]",
       "(b0 + b1 z^-1 + b2 z^-2) / (a0 + a1 z^-1 + a2 z^-2), in powers of z^-1.",
       {{"numerator", KeyKind::kNumberList, kRequired, {}, "[b0, b1, b2] (1 to 3 items)", 1, 3},
        {"denominator", KeyKind::kNumberList, kRequired, {}, "[a0, a1, a2] (1 to 3 items)", 1, 3}}},
      {"flight.filter_section",
       "flight.autopilot.filter[]",
       "A second-order filter section: coefficients, or a zero and a pole.",
       {},
       {},
       {{"numerator|denominator", "", "flight.filter_coefficients"},
        {"", "", "flight.filter_zero_pole", true}}},
      {"flight.filter_coefficients",
       "flight.autopilot.filter[]",
       "(b2 s^2 + b1 s + b0) / (a2 s^2 + a1 s + a0), highest power first.",
       {{"numerator", KeyKind::kNumberList, kRequired, {}, "[b2, b1, b0] (1 to 3 items)", 1, 3},
        {"denominator", KeyKind::kNumberList, kRequired, {}, "[a2, a1, a0] (1 to 3 items)", 1, 3}}},
      {"flight.filter_zero_pole",
       "flight.autopilot.filter[]",
       "(s^2 + 2 zeta_z omega_z s + omega_z^2) / (s^2 + 2 zeta_p omega_p s + omega_p^2).",
       {object("zero", kRequired, "flight.filter_factor"),
        object("pole", kRequired, "flight.filter_factor")}},
      {"flight.filter_factor",
       "flight.autopilot.filter[].*",
       "A zero or a pole pair.",
       frequencyKeys(kRequired),
       {kOneFrequency}},
      {"flight.bending_physical",
       "flight.bending[]",
       "A bending mode (physical form).",
       bending_physical,
       {kOneFrequency}},
      {"flight.bending_coefficients",
       "flight.bending[]",
       "A bending mode (coefficient form).",
       bending_coefficients,
       {kOneFrequency}},
      {"flight.mode_station",
       "flight.bending[].at.*",
       "Mode shape phi and slope sigma at a station.",
       {schedule("phi", kOptional), schedule("sigma", kOptional)}},
      {"flight.actuator",
       "flight.actuator",
       "Second-order actuator with a loop delay.",
       actuator,
       {kOneFrequency}},
      {"flight.wind",
       "flight.wind",
       "Wind inputs of the time response.",
       {object("gust", kOptional, "flight.gust"), object("shear", kOptional, "flight.shear")}},
      {"flight.gust",
       "flight.wind.gust",
       "A 1 - cos gust.",
       {schedule("amplitude", kRequired), schedule("duration", kRequired)}},
      {"flight.shear",
       "flight.wind.shear",
       "A wind-shear ramp.",
       {schedule("amplitude", kRequired), schedule("rise_time", kRequired)}},
  };
}

std::vector<ObjectSpec> buildTable() {
  std::vector<ObjectSpec> out = topAndStructure();
  for (auto part : {propulsionAndPogo(), flightPlanes(), flightParts()}) {
    for (ObjectSpec& o : part) out.push_back(std::move(o));
  }
  return out;
}

}  // namespace

const std::vector<ObjectSpec>& modelObjects() {
  static const std::vector<ObjectSpec> table = buildTable();
  return table;
}

const ObjectSpec& modelObject(std::string_view object_id) {
  for (const ObjectSpec& o : modelObjects()) {
    if (o.id == object_id) return o;
  }
  throw InternalError(fmt::format("model_keys: no object '{}' in the table", object_id));
}

std::vector<std::string> modelKeys(std::string_view object_id) {
  std::vector<std::string> out;
  for (const KeySpec& k : modelObject(object_id).keys) out.emplace_back(k.name);
  return out;
}

std::vector<std::string> modelChoices(std::string_view object_id, std::string_view key) {
  for (const KeySpec& k : modelObject(object_id).keys) {
    if (k.name != key) continue;
    if (k.kind != KeyKind::kChoice) break;
    std::vector<std::string> out;
    for (std::string_view c : splitChoices(k.ref)) out.emplace_back(c);
    return out;
  }
  throw InternalError(
      fmt::format("model_keys: '{}' of object '{}' is not a choice", key, object_id));
}

std::vector<std::string_view> splitChoices(std::string_view list) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t bar = list.find('|', start);
    const std::size_t end = bar == std::string_view::npos ? list.size() : bar;
    if (end > start) out.push_back(list.substr(start, end - start));
    if (bar == std::string_view::npos) break;
    start = bar + 1;
  }
  return out;
}

}  // namespace lvstab::io
