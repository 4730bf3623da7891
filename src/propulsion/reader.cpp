// lvstab — reader of the `propulsion` section.
#include "lvstab/propulsion/reader.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "element_registry_internal.h"
#include "lvstab/io/model_keys.h"
#include "reader_internal.h"

namespace lvstab::propulsion {

namespace {

using detail::Suction;
using io::Check;
using io::NodeView;

constexpr long long kMaxEngines = 1000;

}  // namespace

namespace detail {

void checkNode(const NodeView& parent, const std::string& key, const std::string& node,
               const std::vector<std::string>* structure_nodes) {
  if (structure_nodes == nullptr || node.empty()) return;
  if (std::find(structure_nodes->begin(), structure_nodes->end(), node) != structure_nodes->end()) {
    return;
  }
  std::string known;
  const std::size_t shown = std::min<std::size_t>(structure_nodes->size(), 12);
  for (std::size_t i = 0; i < shown; ++i) {
    known += (i ? ", " : "") + (*structure_nodes)[i];
  }
  if (structure_nodes->size() > shown) known += ", ...";
  parent.problemAt(key, fmt::format("node '{}' does not exist in the structure (nodes: {})", node,
                                    known.empty() ? "none" : known));
}

std::optional<Element> readElement(const NodeView& e, int* pumps,
                                   const std::vector<std::string>* structure_nodes,
                                   const Suction& suction) {
  if (!e.isMap()) {
    e.problem("expected a map with a 'type' key, e.g. {type: line, length: 12.0, ...}");
    return std::nullopt;
  }
  const std::string type = e.requiredChoice("type", io::modelChoices("propulsion.element", "type"));
  return readElementOfType(type, e, ReadContext{pumps, structure_nodes, suction});
}

// A feed element's `node` names any structural node: the tank node, the pump node, or
// another node (which adds a velocity column to R(s)).
void checkElementNodes(const std::vector<NodeView>& elements,
                       const std::vector<std::string>* structure_nodes) {
  for (const NodeView& e : elements) {
    const std::string node = e.stringOr("node", "");
    if (node.empty()) {
      e.problemAt("node", "expected the name of a structural node, found an empty name");
      continue;
    }
    checkNode(e, "node", node, structure_nodes);
  }
}

void readTank(const io::NodeView& tank, const std::vector<std::string>* structure_nodes, Tank& out,
              Suction& suction) {
  tank.allowOnlyKeys(io::modelKeys("propulsion.tank"));
  out.node = tank.requiredString("node");
  checkNode(tank, "node", out.node, structure_nodes);
  out.liquid_height = tank.requiredNumber("liquid_height", Check::kPositive);
  out.area = tank.requiredNumber("area", Check::kPositive);
  out.outlet_area = tank.requiredNumber("outlet_area", Check::kPositive);
  suction.ullage_pressure_pa = tank.optionalNumber("ullage_pressure", Check::kPositive);
  if (out.outlet_area > out.area) {
    tank.problemAt("outlet_area",
                   fmt::format("expected at most the tank area ({} m^2), found {} m^2", out.area,
                               out.outlet_area));
  }
}

double lumpingFmaxHz(const io::NodeView& section) {
  // segments: auto meets the lumping check up to this frequency: the key, else the file's
  // pogo.fmax_hz, else 60 Hz (the pogo default band).
  double lumping_default_hz = 60.0;
  if (const std::optional<NodeView> pogo = section.document().root().optionalChild("pogo")) {
    if (pogo->isMap() && pogo->has("fmax_hz")) {
      lumping_default_hz = pogo->numberOr("fmax_hz", 60.0, Check::kPositive);
    }
  }
  return section.numberOr("lumping_fmax_hz", lumping_default_hz, Check::kPositive);
}

Kinematics readKinematics(const io::NodeView& section) {
  return section.choiceOr("kinematics", "relative", io::modelChoices("propulsion", "kinematics")) ==
                 "seed"
             ? Kinematics::kSeed
             : Kinematics::kRelative;
}

}  // namespace detail

std::optional<FeedSystem> readPropulsion(const io::NodeView& section,
                                         const std::vector<std::string>* structure_nodes) {
  io::Diagnostics& diagnostics = section.document().diagnostics();
  const std::size_t problems_before = diagnostics.count();
  section.allowOnlyKeys(io::modelKeys("propulsion.single"));
  if (section.has("engines") && section.child("engines").isSequence()) {
    section.problemAt("engines",
                      "a list of engines is the general network form: it needs "
                      "propulsion.systems (docs/propulsion.md, \"Model file: propulsion "
                      "networks\"); the shorthand's `engines` is the number of engines");
  }

  FeedSystemDescription d;
  d.kinematics = detail::readKinematics(section);
  d.auto_segments_fmax_hz = detail::lumpingFmaxHz(section);
  d.density = section.requiredNumber("density", Check::kPositive);
  if (section.has("engines") && section.child("engines").isSequence()) {
    d.engines = 1;
  } else {
    d.engines = static_cast<int>(section.requiredInteger("engines", 1, kMaxEngines));
  }
  Suction suction;
  suction.collecting = section.document().scheduleMode() == io::ScheduleMode::kCollect;
  suction.density_kg_m3 = d.density;
  suction.axial_acceleration_m_s2 = section.optionalNumber("axial_acceleration", Check::kPositive);

  const NodeView tank = section.child("tank");
  if (!tank.isAbsent()) detail::readTank(tank, structure_nodes, d.tank, suction);

  suction.liquid_height_m = d.tank.liquid_height;
  const NodeView feedline = section.child("feedline");
  int pumps = 0;
  long long branches = 1;
  if (!feedline.isAbsent()) {
    const std::vector<NodeView> elements = feedline.elements();
    if (feedline.isSequence() && elements.empty()) {
      feedline.problem("expected at least one element (the feed line needs a pump)");
    }
    std::vector<NodeView> with_node;
    for (const NodeView& e : elements) {
      std::optional<Element> element = detail::readElement(e, &pumps, structure_nodes, suction);
      if (!element) continue;
      branches *= detail::branchesOf(*element);
      const bool is_pump = detail::ownNode(*element) != nullptr;  // its `node` is its own
      d.feedline.push_back(std::move(*element));
      d.element_nodes.push_back(is_pump ? std::string() : e.stringOr("node", ""));
      if (!is_pump && e.has("node")) with_node.push_back(e);
    }
    detail::checkElementNodes(with_node, structure_nodes);
    if (feedline.isSequence() && !elements.empty() && pumps == 0) {
      feedline.problem(
          "no pump element: exactly one {type: pump, node: ..., ...} is required (the pump "
          "velocity is the second column of R(s))");
    }
    if (d.engines >= 1 && branches != d.engines && section.has("engines") &&
        !section.child("engines").isSequence()) {
      section.problemAt(
          "engines",
          fmt::format("{} engine(s), but the junctions of the feedline split the flow into {} "
                      "branch(es); the product of the junction branches must equal the number "
                      "of engines (add {{type: junction, branches: {}}} before the engine "
                      "branches)",
                      d.engines, branches, d.engines));
    }
  }

  const NodeView chamber = section.child("chamber");
  if (!chamber.isAbsent()) {
    chamber.allowOnlyKeys(io::modelKeys("propulsion.chamber"));
    d.chamber.node = chamber.requiredString("node");
    detail::checkNode(chamber, "node", d.chamber.node, structure_nodes);
    d.chamber.cstar = chamber.requiredNumber("cstar", Check::kPositive);
    d.chamber.throat_area = chamber.requiredNumber("throat_area", Check::kPositive);
    d.chamber.thrust_coefficient = chamber.requiredNumber("thrust_coefficient", Check::kPositive);
    d.chamber.time_lag = chamber.requiredNumber("time_lag", Check::kNonNegative);
    d.chamber.delay = chamber.numberOr("delay", 0.0, Check::kNonNegative);
  }

  if (diagnostics.count() != problems_before) return std::nullopt;
  if (structure_nodes != nullptr) d.node_order = *structure_nodes;  // the column order
  try {
    return FeedSystem(std::move(d));
  } catch (const InputError& error) {
    section.problem(error.what());  // should not happen: every field was checked above
    return std::nullopt;
  }
}

}  // namespace lvstab::propulsion
