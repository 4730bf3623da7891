// lvstab — the layout of a propulsion network (network.h): its force rows, its velocity
// columns and the motion of every element of every system's tree, from the description.
// Shared by the network's state space (network_state_space.cpp) and its added mass
// (network_added_mass.cpp), independent of the frequency-domain Network.
#include <algorithm>
#include <cmath>
#include <functional>
#include <type_traits>

#include <fmt/format.h>

#include "element_registry_internal.h"
#include "lvstab/core/error.h"
#include "state_space_internal.h"

namespace lvstab::propulsion::detail {

namespace {

std::string systemPath(const NetworkDescription& d, int system) {
  return fmt::format("propulsion.systems[{}] ({})", system,
                     d.systems[static_cast<std::size_t>(system)].name);
}

std::string segmentPath(const NetworkDescription& d, int system, int segment) {
  return fmt::format("{}.segments[{}]", systemPath(d, system), segment);
}

std::string enginePath(const NetworkDescription& d, std::size_t engine) {
  return fmt::format("propulsion.engines[{}] ({})", engine, d.engines[engine].name);
}

// The tree of one system: children lists and the depth-first order (throws on a segment
// not reachable from the trunk).
void placeTree(const NetworkDescription& d, int s, SystemLayout& out) {
  const SystemDescription& sys = d.systems[static_cast<std::size_t>(s)];
  const int n = static_cast<int>(sys.segments.size());
  if (n == 0) throw InputError(systemPath(d, s) + ".segments: expected at least the trunk");
  out.segments.assign(static_cast<std::size_t>(n), SegmentLayout{});
  for (int g = 0; g < n; ++g) {
    const int parent = sys.segments[static_cast<std::size_t>(g)].parent;
    const bool ok = g == 0 ? parent == -1 : parent >= 0 && parent < n && parent != g;
    if (!ok) {
      throw InputError(fmt::format("{}.parent: expected {}, found {}", segmentPath(d, s, g),
                                   g == 0 ? "-1 (the trunk)" : "another segment's index", parent));
    }
    if (g > 0) out.segments[static_cast<std::size_t>(parent)].children.push_back(g);
  }
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  const std::function<void(int)> visit = [&](int g) {
    if (seen[static_cast<std::size_t>(g)]) return;
    seen[static_cast<std::size_t>(g)] = true;
    out.depth_first.push_back(g);
    for (int c : out.segments[static_cast<std::size_t>(g)].children) visit(c);
  };
  visit(0);
  for (int g = 0; g < n; ++g) {
    if (!seen[static_cast<std::size_t>(g)]) {
      throw InputError(fmt::format("{}: not reachable from the trunk (a cycle of parents?)",
                                   segmentPath(d, s, g)));
    }
  }
}

void checkSystem(NetworkDescription& d, int s) {
  SystemDescription& sys = d.systems[static_cast<std::size_t>(s)];
  const std::string w = systemPath(d, s);
  requirePositive(sys.density, w + ".density");
  requirePositive(sys.tank.liquid_height, w + ".tank.liquid_height");
  requirePositive(sys.tank.area, w + ".tank.area");
  requirePositive(sys.tank.outlet_area, w + ".tank.outlet_area");
  for (std::size_t g = 0; g < sys.segments.size(); ++g) {
    Segment& seg = sys.segments[g];
    if (!seg.element_nodes.empty() && seg.element_nodes.size() != seg.elements.size()) {
      throw InputError(fmt::format("{}: {} element nodes for {} elements",
                                   segmentPath(d, s, static_cast<int>(g)), seg.element_nodes.size(),
                                   seg.elements.size()));
    }
    for (std::size_t i = 0; i < seg.elements.size(); ++i) {
      // Its ElementKind's validation (and `segments: auto` resolved), as Network's.
      (void)prepareElement(seg.elements[i], PrepareContext{sys.density, d.auto_segments_fmax_hz},
                           elementPath(d, s, static_cast<int>(g), i));
    }
  }
}

// The pump of a pump row.
const PumpElement& pumpOf(const NetworkDescription& d, const PumpRow& row) {
  const Segment& seg = d.systems[static_cast<std::size_t>(row.system)]
                           .segments[static_cast<std::size_t>(row.segment)];
  const auto* pump = std::get_if<PumpElement>(&seg.elements[row.element]);
  if (pump == nullptr) throw InternalError("network layout: a pump row without a pump");
  return *pump;
}

// Appends node to list unless it is there.
void addDistinct(std::vector<std::string>& list, const std::string& node) {
  if (std::find(list.begin(), list.end(), node) == list.end()) list.push_back(node);
}

int columnOf(const NetworkLayout& layout, const std::string& node) {
  const auto it = std::find(layout.velocity_nodes.begin(), layout.velocity_nodes.end(), node);
  if (it == layout.velocity_nodes.end())
    throw InternalError("network layout: unknown node " + node);
  return static_cast<int>(it - layout.velocity_nodes.begin());
}

// The named element nodes other than tank and pump nodes, depth-first, sorted by node_order.
std::vector<std::string> otherNodes(const NetworkLayout& layout) {
  const NetworkDescription& d = layout.description;
  std::vector<std::string> others;
  for (std::size_t s = 0; s < d.systems.size(); ++s) {
    for (int g : layout.systems[s].depth_first) {
      const Segment& seg = d.systems[s].segments[static_cast<std::size_t>(g)];
      for (std::size_t i = 0; i < seg.element_nodes.size(); ++i) {
        const std::string& node = seg.element_nodes[i];
        if (node.empty() || isPump(seg.elements[i])) continue;
        const auto& known = layout.velocity_nodes;
        if (std::find(known.begin(), known.end(), node) == known.end()) addDistinct(others, node);
      }
    }
  }
  if (d.node_order.empty()) return others;
  const auto rank = [&](const std::string& node) {
    const auto it = std::find(d.node_order.begin(), d.node_order.end(), node);
    if (it == d.node_order.end()) {
      throw InputError(
          fmt::format("propulsion.systems: node '{}' is not a node of the structure", node));
    }
    return it - d.node_order.begin();
  };
  for (const std::string& node : others) (void)rank(node);
  std::stable_sort(others.begin(), others.end(),
                   [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  return others;
}

// Tank nodes, then pump nodes (row order), then the other element nodes (kRelative only).
void placeColumns(NetworkLayout& layout) {
  const NetworkDescription& d = layout.description;
  for (std::size_t s = 0; s < d.systems.size(); ++s) {
    addDistinct(layout.velocity_nodes, d.systems[s].tank.node);
  }
  for (const PumpRow& pump : layout.pumps) {
    addDistinct(layout.velocity_nodes, pumpOf(d, pump).node);
  }
  if (d.kinematics == Kinematics::kRelative) {
    for (const std::string& node : otherNodes(layout)) layout.velocity_nodes.push_back(node);
  }
  for (std::size_t s = 0; s < d.systems.size(); ++s) {
    layout.systems[s].tank_column = columnOf(layout, d.systems[s].tank.node);
  }
  for (PumpRow& pump : layout.pumps) {
    pump.column = columnOf(layout, pumpOf(d, pump).node);
  }
}

// The pumps in row order and the multiplicities (symmetric junctions from the tank).
void placePumpsAndMultiplicity(NetworkLayout& layout, int s) {
  const SystemDescription& sys = layout.description.systems[static_cast<std::size_t>(s)];
  SystemLayout& out = layout.systems[static_cast<std::size_t>(s)];
  for (int g : out.depth_first) {
    const Segment& seg = sys.segments[static_cast<std::size_t>(g)];
    SegmentLayout& place = out.segments[static_cast<std::size_t>(g)];
    int multiplicity =
        seg.parent < 0 ? 1 : out.segments[static_cast<std::size_t>(seg.parent)].multiplicity_at_end;
    // Explicit branching is the children's parent link only (network.h): a JunctionElement
    // is a symmetric junction wherever it stands, as for Network's validation and R(s).
    place.ends_in_junction = false;
    for (std::size_t i = 0; i < seg.elements.size(); ++i) {
      const bool explicit_junction = place.ends_in_junction && i + 1 == seg.elements.size();
      const Element& e = seg.elements[i];
      if (isPump(e)) {
        layout.pumps.push_back(PumpRow{s, g, i, 0, multiplicity});
      } else if (!explicit_junction) {
        multiplicity *= branchesOf(e);
      }
    }
    place.multiplicity_at_end = multiplicity;
  }
}

// Where a path's motion stands: the current column, the duct area, the last pump's column.
struct PathState {
  int column = 0;
  double duct_area = 0.0;
  int pump_column = -1;
};

// The motion of each element (FeedSystem::prepareMotion along every path of the tree).
void placeMotion(NetworkLayout& layout, int s) {
  const NetworkDescription& d = layout.description;
  const SystemDescription& sys = d.systems[static_cast<std::size_t>(s)];
  SystemLayout& out = layout.systems[static_cast<std::size_t>(s)];
  const KinematicsTerms& terms = layout.terms;
  const bool moving = terms.node_joints || terms.inertial_pressure;
  const std::function<void(int, PathState)> walk = [&](int g, PathState at) {
    const Segment& seg = sys.segments[static_cast<std::size_t>(g)];
    SegmentLayout& place = out.segments[static_cast<std::size_t>(g)];
    place.motion.assign(seg.elements.size(), DuctMotion{});
    for (std::size_t i = 0; i < seg.elements.size() && moving; ++i) {
      const Element& e = seg.elements[i];
      DuctMotion& m = place.motion[i];
      const int by_rule = at.pump_column >= 0 ? at.pump_column : out.tank_column;
      const std::string node = seg.element_nodes.empty() ? "" : seg.element_nodes[i];
      if (const std::string* own = ownNode(e)) {  // a pump moves with its own node
        m.column = columnOf(layout, *own);
        at.pump_column = m.column;
      } else {
        m.column = node.empty() ? by_rule : columnOf(layout, node);
      }
      const double inlet = inletArea(e) > 0.0 ? inletArea(e) : at.duct_area;
      if (m.column != at.column && terms.node_joints) {
        m.joint_area = inlet;
        m.joint_from = at.column;
        at.column = m.column;
      }
      if (terms.inertial_pressure) m.inertial_mass = inertialMass(e, sys.density);  // else seed
      at.duct_area = inlet;  // a duct's own area, else the area before a point element
    }
    for (int c : place.children) walk(c, at);
  };
  walk(0, PathState{out.tank_column, sys.tank.outlet_area, -1});
}

// The leaf segment an engine feed names.
int outletSegment(const NetworkLayout& layout, const EngineFeed& feed, int& system,
                  const std::string& w) {
  const NetworkDescription& d = layout.description;
  system = -1;
  for (std::size_t s = 0; s < d.systems.size(); ++s) {
    if (d.systems[s].name == feed.system) system = static_cast<int>(s);
  }
  if (system < 0) {
    throw InputError(fmt::format("{}: expected the name of a system, found '{}'", w, feed.system));
  }
  const SystemLayout& out = layout.systems[static_cast<std::size_t>(system)];
  const SystemDescription& sys = d.systems[static_cast<std::size_t>(system)];
  std::vector<int> leaves;
  for (int g : out.depth_first) {
    if (out.segments[static_cast<std::size_t>(g)].children.empty()) leaves.push_back(g);
  }
  if (feed.outlet.empty()) {
    if (leaves.size() == 1) return leaves.front();
    throw InputError(fmt::format("{}: system '{}' has {} outlets; name one ('{}/<branch>')", w,
                                 feed.system, leaves.size(), feed.system));
  }
  for (int g : leaves) {
    if (sys.segments[static_cast<std::size_t>(g)].name == feed.outlet) return g;
  }
  throw InputError(fmt::format("{}: expected an outlet of system '{}', found '{}/{}'", w,
                               feed.system, feed.system, feed.outlet));
}

// G_k of each feed: rho c*/A_t for one propellant; the mixture-ratio linearization or the
// given gains for two.
std::vector<double> chamberGains(const NetworkLayout& layout, const Engine& engine,
                                 const std::vector<int>& systems, const std::string& w) {
  const NetworkDescription& d = layout.description;
  const Chamber& c = engine.chamber;
  const auto rho = [&](std::size_t k) {
    return d.systems[static_cast<std::size_t>(systems[k])].density;
  };
  if (engine.feeds.size() == 1) return {rho(0) * c.cstar / c.throat_area};
  if (engine.feeds[0].propellant == engine.feeds[1].propellant) {
    throw InputError(fmt::format("{}.feeds: expected one oxidizer and one fuel feed, found two {}",
                                 w, propellantName(engine.feeds[0].propellant)));
  }
  const double mr = engine.mixture_ratio;
  const double slope = engine.cstar_mixture_slope;
  const bool computed = !engine.oxidizer_gain || !engine.fuel_gain;
  if (computed) requirePositive(mr, w + ".chamber.mixture_ratio");
  std::vector<double> gains(2);
  for (std::size_t k = 0; k < 2; ++k) {
    const bool oxidizer = engine.feeds[k].propellant == Propellant::kOxidizer;
    const std::optional<double>& given = oxidizer ? engine.oxidizer_gain : engine.fuel_gain;
    const double per_mass =
        oxidizer ? c.cstar + (1.0 + mr) * slope : c.cstar - mr * (1.0 + mr) * slope;
    gains[k] = given ? *given : rho(k) * per_mass / c.throat_area;
  }
  return gains;
}

void placeEngines(NetworkLayout& layout) {
  const NetworkDescription& d = layout.description;
  if (d.engines.empty()) throw InputError("propulsion.engines: expected at least one engine");
  for (std::size_t e = 0; e < d.engines.size(); ++e) {
    const Engine& engine = d.engines[e];
    const std::string w = enginePath(d, e);
    requirePositive(engine.chamber.throat_area, w + ".chamber.throat_area");
    if (engine.feeds.empty() || engine.feeds.size() > 2) {
      throw InputError(
          fmt::format("{}.feeds: expected one or two feeds, found {}", w, engine.feeds.size()));
    }
    EngineLayout place;
    for (std::size_t k = 0; k < engine.feeds.size(); ++k) {
      int system = 0;
      const int g = outletSegment(layout, engine.feeds[k], system, w + ".feeds");
      SegmentLayout& leaf =
          layout.systems[static_cast<std::size_t>(system)].segments[static_cast<std::size_t>(g)];
      if (leaf.engine >= 0) {
        throw InputError(
            fmt::format("{}.feeds: outlet '{}' already feeds engine '{}'", w,
                        engine.feeds[k].system +
                            (engine.feeds[k].outlet.empty() ? "" : "/" + engine.feeds[k].outlet),
                        d.engines[static_cast<std::size_t>(leaf.engine)].name));
      }
      if (leaf.multiplicity_at_end != engine.count) {
        throw InputError(fmt::format(
            "{}.count: expected {} (the symmetric junctions upstream of its outlet), found {}", w,
            leaf.multiplicity_at_end, engine.count));
      }
      leaf.engine = static_cast<int>(e);
      leaf.feed = static_cast<int>(k);
      place.systems.push_back(system);
      place.segments.push_back(g);
    }
    place.gains = chamberGains(layout, engine, place.systems, w);
    place.thrust_factor =
        engine.count * engine.chamber.throat_area * engine.chamber.thrust_coefficient;
    layout.engines.push_back(std::move(place));
  }
}

void checkEveryOutletFed(const NetworkLayout& layout) {
  const NetworkDescription& d = layout.description;
  for (std::size_t s = 0; s < layout.systems.size(); ++s) {
    for (int g : layout.systems[s].depth_first) {
      const SegmentLayout& place = layout.systems[s].segments[static_cast<std::size_t>(g)];
      if (place.children.empty() && place.engine < 0) {
        throw InputError(
            fmt::format("{}: its outlet feeds no engine", segmentPath(d, static_cast<int>(s), g)));
      }
    }
  }
}

}  // namespace

std::string elementPath(const NetworkDescription& d, int system, int segment, std::size_t element) {
  const Segment& seg =
      d.systems[static_cast<std::size_t>(system)].segments[static_cast<std::size_t>(segment)];
  return fmt::format("{}.elements[{}] ({})", segmentPath(d, system, segment), element,
                     elementTypeName(seg.elements[element]));
}

NetworkLayout networkLayout(const NetworkDescription& description) {
  NetworkLayout layout;
  layout.description = description;
  NetworkDescription& d = layout.description;
  if (d.systems.empty()) throw InputError("propulsion.systems: expected at least one system");
  layout.terms = d.kinematics == Kinematics::kSeed ? KinematicsTerms::none() : d.relative_terms;
  layout.systems.resize(d.systems.size());
  for (std::size_t s = 0; s < d.systems.size(); ++s) {
    const int si = static_cast<int>(s);
    checkSystem(d, si);
    placeTree(d, si, layout.systems[s]);
    placePumpsAndMultiplicity(layout, si);
  }
  placeColumns(layout);
  for (std::size_t s = 0; s < d.systems.size(); ++s) placeMotion(layout, static_cast<int>(s));
  placeEngines(layout);
  checkEveryOutletFed(layout);
  for (const SystemDescription& sys : d.systems) {
    layout.force_nodes.push_back(sys.tank.node);
    layout.force_nodes.push_back(sys.tank.node);
  }
  for (const PumpRow& pump : layout.pumps) {
    layout.force_nodes.push_back(pumpOf(d, pump).node);
  }
  for (const Engine& engine : d.engines) layout.force_nodes.push_back(engine.chamber.node);
  return layout;
}

}  // namespace lvstab::propulsion::detail
