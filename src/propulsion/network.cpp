// lvstab — the propulsion network: the shorthand (one FeedSystem) and the general form, a
// tree of element chains per system coupled at the chambers (docs/propulsion.md,
// "Propulsion networks").
#include "lvstab/propulsion/network.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <Eigen/LU>

#include "element_registry_internal.h"
#include "lvstab/core/error.h"
#include "network_tree_internal.h"

namespace lvstab::propulsion {

std::string propellantName(Propellant propellant) {
  return propellant == Propellant::kOxidizer ? "oxidizer" : "fuel";
}

NetworkDescription networkDescriptionOf(const FeedSystemDescription& shorthand) {
  NetworkDescription out;
  SystemDescription system;
  system.name = "propellant";
  system.density = shorthand.density;
  system.tank = shorthand.tank;
  Segment trunk;
  trunk.elements = shorthand.feedline;
  trunk.element_nodes = shorthand.element_nodes;
  system.segments.push_back(std::move(trunk));
  out.systems.push_back(std::move(system));
  Engine engine;
  engine.name = "engine";
  engine.chamber = shorthand.chamber;
  engine.count = shorthand.engines;
  engine.feeds.push_back(EngineFeed{Propellant::kOxidizer, "propellant", ""});
  out.engines.push_back(std::move(engine));
  out.kinematics = shorthand.kinematics;
  out.relative_terms = shorthand.relative_terms;
  out.node_order = shorthand.node_order;
  out.auto_segments_fmax_hz = shorthand.auto_segments_fmax_hz;
  return out;
}

namespace {

using namespace detail;  // NOLINT(google-build-using-namespace): this module's own steps

// ---- paths of the fields (the reader maps them to the model file's).
std::string systemPath(std::size_t i) { return fmt::format("systems[{}]", i); }
std::string segmentPath(std::size_t i, std::size_t j) {
  return fmt::format("systems[{}].segments[{}]", i, j);
}
std::string enginePath(std::size_t e) { return fmt::format("engines[{}]", e); }

[[noreturn]] void fail(const std::string& path, const std::string& expected,
                       const std::string& found) {
  throw InputError(fmt::format("{}: expected {}, found {}", path, expected, found));
}

void checkTank(const Tank& tank, const std::string& w) {
  requirePositive(tank.liquid_height, w + ".liquid_height");
  requirePositive(tank.area, w + ".area");
  requirePositive(tank.outlet_area, w + ".outlet_area");
  if (tank.outlet_area > tank.area) {
    fail(w + ".outlet_area", fmt::format("at most the tank area {} m^2", tank.area),
         fmt::format("{} m^2", tank.outlet_area));
  }
}

void checkSystemScalars(const NetworkDescription& d) {
  if (d.systems.empty()) fail("systems", "at least one feed system", "none");
  for (std::size_t i = 0; i < d.systems.size(); ++i) {
    const SystemDescription& sys = d.systems[i];
    const std::string w = systemPath(i);
    if (sys.name.empty()) fail(w + ".name", "a non-empty name", "\"\"");
    for (std::size_t k = 0; k < i; ++k) {
      if (d.systems[k].name == sys.name) {
        fail(w + ".name", "a name not used by another system",
             fmt::format("'{}' (also {})", sys.name, systemPath(k)));
      }
    }
    requirePositive(sys.density, w + ".density");
    checkTank(sys.tank, w + ".tank");
    if (sys.segments.empty()) fail(w + ".segments", "at least one segment (the trunk)", "none");
  }
}

// Children of every segment of one system, checked to form a tree rooted at segment 0, and
// the pre-order (parents before children, children in index order).
struct Topology {
  std::vector<std::vector<int>> children;
  std::vector<int> order;
};

Topology systemTopology(const SystemDescription& sys, std::size_t i) {
  const int n = static_cast<int>(sys.segments.size());
  Topology t;
  t.children.assign(sys.segments.size(), {});
  for (int j = 0; j < n; ++j) {
    const int parent = sys.segments[static_cast<std::size_t>(j)].parent;
    const std::string w = segmentPath(i, static_cast<std::size_t>(j)) + ".parent";
    if (j == 0 && parent != -1)
      fail(w, "-1 (segment 0 is the trunk from the tank)", fmt::format("{}", parent));
    if (j == 0) continue;
    if (parent < 0 || parent >= n || parent == j) {
      fail(w, fmt::format("the index of another segment of the system (0..{})", n - 1),
           fmt::format("{}", parent));
    }
    t.children[static_cast<std::size_t>(parent)].push_back(j);
  }
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    t.order.push_back(j);
    const std::vector<int>& c = t.children[static_cast<std::size_t>(j)];
    for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
  }
  if (static_cast<int>(t.order.size()) != n) {
    for (int j = 1; j < n; ++j) {
      if (std::find(t.order.begin(), t.order.end(), j) == t.order.end()) {
        fail(segmentPath(i, static_cast<std::size_t>(j)) + ".parent",
             "a chain of parents that reaches segment 0 (a tree)",
             fmt::format("{} (a cycle)", sys.segments[static_cast<std::size_t>(j)].parent));
      }
    }
  }
  for (int j = 0; j < n; ++j) {
    const std::size_t kids = t.children[static_cast<std::size_t>(j)].size();
    if (kids == 1) {
      fail(segmentPath(i, static_cast<std::size_t>(j)),
           "no child segment (an outlet) or at least 2 (an explicit junction at its end)",
           "1 child segment");
    }
  }
  return t;
}

// The chamber gains of one engine (per chamber, Pa s/m^3), checked.
struct Gains {
  double oxidizer = 0.0;
  double fuel = 0.0;
};

double givenGain(const std::optional<double>& g, const std::string& w) {
  requireNonNegative(*g, w);
  return *g;
}

// A derived gain must not be negative (a dc*/dMR that steep is refused at its field).
double derivedGain(double value, const std::string& w, const char* formula, double slope) {
  if (!(value >= 0.0)) {
    fail(w + ".cstar_mixture_slope", fmt::format("a slope for which {} >= 0", formula),
         fmt::format("{} ({:.6g})", slope, value));
  }
  return value;
}

// A one-propellant chamber: its propellant's given gain, else rho c* / A_t (seed Z^(7)).
Gains oneFeedGain(const Engine& e, double rho, const std::string& w) {
  const bool ox = e.feeds[0].propellant == Propellant::kOxidizer;
  const std::optional<double>& given = ox ? e.oxidizer_gain : e.fuel_gain;
  if (!given) requirePositive(e.chamber.cstar, w + ".chamber.cstar");
  const double v = given ? givenGain(given, w + (ox ? ".oxidizer_gain" : ".fuel_gain"))
                         : rho * e.chamber.cstar / e.chamber.throat_area;
  Gains g;
  (ox ? g.oxidizer : g.fuel) = v;
  return g;
}

// A two-propellant chamber: G_o = rho_o (c* + (1 + MR) c*') / A_t,
// G_f = rho_f (c* - MR (1 + MR) c*') / A_t, or the given gains (docs/propulsion.md).
Gains twoFeedGains(const Engine& e, double rho_o, double rho_f, const std::string& w) {
  if (!(e.oxidizer_gain && e.fuel_gain)) {
    requirePositive(e.chamber.cstar, w + ".chamber.cstar");
    if (!(e.mixture_ratio > 0.0) || !std::isfinite(e.mixture_ratio)) {
      fail(w + ".mixture_ratio", "a positive number (two-propellant chamber)",
           fmt::format("{}", e.mixture_ratio));
    }
    if (!std::isfinite(e.cstar_mixture_slope)) {
      fail(w + ".cstar_mixture_slope", "a finite number", fmt::format("{}", e.cstar_mixture_slope));
    }
  }
  const double cstar = e.chamber.cstar;
  const double at = e.chamber.throat_area;
  const double mr = e.mixture_ratio;
  const double slope = e.cstar_mixture_slope;
  Gains g;
  g.oxidizer = e.oxidizer_gain ? givenGain(e.oxidizer_gain, w + ".oxidizer_gain")
                               : derivedGain(rho_o * (cstar + (1.0 + mr) * slope) / at, w,
                                             "G_o = rho_o (c* + (1 + MR) dc*/dMR) / A_t", slope);
  g.fuel = e.fuel_gain ? givenGain(e.fuel_gain, w + ".fuel_gain")
                       : derivedGain(rho_f * (cstar - mr * (1.0 + mr) * slope) / at, w,
                                     "G_f = rho_f (c* - MR (1 + MR) dc*/dMR) / A_t", slope);
  return g;
}

Gains engineGains(const Engine& e, const std::vector<double>& feed_density, const std::string& w) {
  if (e.feeds.size() == 1) return oneFeedGain(e, feed_density[0], w);
  const std::size_t io = e.feeds[0].propellant == Propellant::kOxidizer ? 0 : 1;
  return twoFeedGains(e, feed_density[io], feed_density[1 - io], w);
}

/// The general network's prepared form (NetworkTree) and its labels, built and checked from
/// a description (in which `segments: auto` is resolved).
class TreeBuilder {
 public:
  explicit TreeBuilder(NetworkDescription& d) : d_(d) {}

  void build() {
    checkSystemScalars(d_);
    terms_ = d_.kinematics == Kinematics::kSeed ? KinematicsTerms::none() : d_.relative_terms;
    tree_.pump_velocity_term = terms_.pump_momentum ? 0.0 : 1.0;
    checkScaleSpan(timeScales());  // before anything is derived from the scales
    for (std::size_t i = 0; i < d_.systems.size(); ++i) addSystem(i);
    if (!overflow_.empty()) throw InputError(overflow_);
    addEngines();
    numberCouplings();
    assignRowsAndColumns();
    for (std::size_t i = 0; i < d_.systems.size(); ++i) prepareMotion(i);
    markSources();
  }

  NetworkTree tree_;
  std::vector<std::string> force_nodes_;
  std::vector<std::string> force_names_;
  std::vector<std::string> velocity_nodes_;
  bool transcendental_ = false;
  bool measured_ = false;

 private:
  struct PumpRef {
    std::size_t system, segment, element;
  };

  void addSystem(std::size_t i) {
    SystemDescription& sys = d_.systems[i];
    const Topology topo = systemTopology(sys, i);
    const int first = static_cast<int>(tree_.segments.size());
    TreeSystem ts;
    ts.rho = sys.density;
    ts.rho_h = sys.density * sys.tank.liquid_height;
    ts.outlet_area = sys.tank.outlet_area;
    ts.tank_a = ts.rho_h * (terms_.tank_outlet ? 1.0 : 1.0 - sys.tank.outlet_area / sys.tank.area);
    ts.tank_b = ts.rho_h / sys.tank.area;
    ts.f1_area = terms_.tank_outlet ? 0.0 : sys.tank.outlet_area;
    for (int j : topo.order) ts.order.push_back(first + j);
    tree_.systems.push_back(ts);
    for (std::size_t j = 0; j < sys.segments.size(); ++j) {
      TreeSegment seg;
      seg.system = static_cast<int>(i);
      seg.index = static_cast<int>(j);
      seg.parent = j == 0 ? -1 : first + sys.segments[j].parent;
      for (int c : topo.children[j]) seg.children.push_back(first + c);
      seg.prefix = segmentPath(i, j) + ".elements";
      addElements(sys, i, j, seg);
      tree_.segments.push_back(std::move(seg));
    }
    checkOutletNames(i);
  }

  void addElements(SystemDescription& sys, std::size_t i, std::size_t j, TreeSegment& seg) {
    Segment& segment = sys.segments[j];
    if (!segment.element_nodes.empty() && segment.element_nodes.size() != segment.elements.size()) {
      fail(segmentPath(i, j) + ".element_nodes",
           fmt::format("one node per element ({})", segment.elements.size()),
           fmt::format("{}", segment.element_nodes.size()));
    }
    for (std::size_t k = 0; k < segment.elements.size(); ++k) {
      Element& e = segment.elements[k];
      const std::string w = fmt::format("{}[{}]", seg.prefix, k);
      const Coefficients c =
          detail::prepareElement(e, PrepareContext{sys.density, d_.auto_segments_fmax_hz}, w);
      if (overflow_.empty()) overflow_ = overflowProblem(c, w);
      TreeElement te;
      te.kind = static_cast<int>(e.index());
      te.count = c.count;
      te.branches = c.branches;
      std::copy(std::begin(c.c), std::end(c.c), std::begin(te.c));
      te.index = k;
      if (detail::isTranscendental(e)) transcendental_ = true;
      if (isTabulated(e)) measured_ = true;
      if (isPump(e)) {
        te.pump = static_cast<int>(pump_refs_.size());
        pump_refs_.push_back({i, j, k});
      }
      seg.elements.push_back(te);
    }
  }

  // The time scales of every element and chamber (checkScaleSpan); values that are not
  // positive are skipped (their own checks name them).
  [[nodiscard]] std::vector<TimeScale> timeScales() const {
    std::vector<TimeScale> scales;
    for (std::size_t i = 0; i < d_.systems.size(); ++i) {
      for (std::size_t j = 0; j < d_.systems[i].segments.size(); ++j) {
        const std::vector<Element>& elements = d_.systems[i].segments[j].elements;
        for (std::size_t k = 0; k < elements.size(); ++k) {
          collectTimeScales(elements[k], fmt::format("{}.elements[{}]", segmentPath(i, j), k),
                            scales);
        }
      }
    }
    for (std::size_t e = 0; e < d_.engines.size(); ++e) {
      const Chamber& c = d_.engines[e].chamber;
      if (c.time_lag > 0.0 && std::isfinite(c.time_lag))
        scales.push_back({c.time_lag, enginePath(e) + ".chamber.time_lag"});
      if (c.delay > 0.0 && std::isfinite(c.delay))
        scales.push_back({c.delay, enginePath(e) + ".chamber.delay"});
    }
    return scales;
  }

  // Childless segments are outlets: named (unless the system has only one), names unique.
  void checkOutletNames(std::size_t i) {
    const SystemDescription& sys = d_.systems[i];
    std::vector<std::size_t> outlets;
    for (std::size_t j = 0; j < sys.segments.size(); ++j) {
      const TreeSegment& seg = tree_.segments[tree_.segments.size() - sys.segments.size() + j];
      if (seg.children.empty()) outlets.push_back(j);
      for (std::size_t k = 0; k < j; ++k) {
        if (!sys.segments[j].name.empty() && sys.segments[k].name == sys.segments[j].name) {
          fail(segmentPath(i, j) + ".name", "a name not used by another segment of the system",
               fmt::format("'{}' (also segments[{}])", sys.segments[j].name, k));
        }
      }
    }
    if (outlets.size() < 2) return;
    for (std::size_t j : outlets) {
      if (sys.segments[j].name.empty()) {
        fail(segmentPath(i, j) + ".name", "a name (the outlet of a system with several outlets)",
             "\"\"");
      }
    }
  }

  // The global segment index of the outlet a feed names (InputError at the feed's path).
  int findOutlet(const EngineFeed& feed, const std::string& w, std::size_t& system) {
    const auto it = std::find_if(d_.systems.begin(), d_.systems.end(),
                                 [&](const SystemDescription& s) { return s.name == feed.system; });
    if (it == d_.systems.end()) {
      fail(w + ".system", "the name of a system", fmt::format("'{}'", feed.system));
    }
    system = static_cast<std::size_t>(it - d_.systems.begin());
    std::vector<int> outlets;
    for (int g : tree_.systems[system].order) {
      const TreeSegment& seg = tree_.segments[static_cast<std::size_t>(g)];
      if (seg.children.empty()) outlets.push_back(g);
    }
    if (feed.outlet.empty()) {
      if (outlets.size() == 1) return outlets[0];
      fail(w + ".outlet",
           fmt::format("the name of one of the {} outlets of '{}'", outlets.size(), feed.system),
           "\"\"");
    }
    for (int g : outlets) {
      const TreeSegment& seg = tree_.segments[static_cast<std::size_t>(g)];
      if (it->segments[static_cast<std::size_t>(seg.index)].name == feed.outlet) return g;
    }
    fail(w + ".outlet",
         fmt::format("the name of an outlet (a segment without children) of '{}'", feed.system),
         fmt::format("'{}'", feed.outlet));
  }

  // Product of the symmetric junction counts from the tank to the end of segment g (or to
  // element `upto` of it).
  double multiplicity(int g, std::size_t upto) const {
    double m = 1.0;
    bool own = true;
    while (g >= 0) {
      const TreeSegment& seg = tree_.segments[static_cast<std::size_t>(g)];
      const std::size_t end = own ? std::min(upto, seg.elements.size()) : seg.elements.size();
      for (std::size_t k = 0; k < end; ++k) {
        m *= seg.elements[k].branches;
      }
      own = false;
      g = seg.parent;
    }
    return m;
  }

  void addEngines() {
    if (d_.engines.empty()) fail("engines", "at least one engine", "none");
    std::vector<int> fed_by(tree_.segments.size(), -1);
    for (std::size_t e = 0; e < d_.engines.size(); ++e) addEngine(e, fed_by);
    for (std::size_t g = 0; g < tree_.segments.size(); ++g) {
      const TreeSegment& seg = tree_.segments[g];
      if (seg.children.empty() && fed_by[g] < 0) {
        fail(segmentPath(static_cast<std::size_t>(seg.system), static_cast<std::size_t>(seg.index)),
             "an outlet that feeds an engine (engines[].feeds)", "no engine fed by it");
      }
    }
  }

  void checkEngineScalars(const Engine& e, std::size_t index) {
    const std::string w = enginePath(index);
    if (e.name.empty()) fail(w + ".name", "a non-empty name", "\"\"");
    for (std::size_t k = 0; k < index; ++k) {
      if (d_.engines[k].name == e.name) {
        fail(w + ".name", "a name not used by another engine",
             fmt::format("'{}' (also engines[{}])", e.name, k));
      }
    }
    if (e.count < 1) fail(w + ".count", "an integer >= 1", fmt::format("{}", e.count));
    requirePositive(e.chamber.throat_area, w + ".chamber.throat_area");
    requirePositive(e.chamber.thrust_coefficient, w + ".chamber.thrust_coefficient");
    requireNonNegative(e.chamber.time_lag, w + ".chamber.time_lag");
    requireNonNegative(e.chamber.delay, w + ".chamber.delay");
    if (e.feeds.empty() || e.feeds.size() > 2) {
      fail(w + ".feeds", "one feed (one propellant) or two (oxidizer and fuel)",
           fmt::format("{} feeds", e.feeds.size()));
    }
    if (e.feeds.size() == 2 && e.feeds[0].propellant == e.feeds[1].propellant) {
      fail(w + ".feeds[1].propellant",
           fmt::format("the other propellant than feeds[0] ({})",
                       propellantName(e.feeds[0].propellant)),
           propellantName(e.feeds[1].propellant));
    }
  }

  // The outlet feeds[f] of engines[index] names (global segment index), checked: it exists, no
  // other engine takes it, its multiplicity is the engine's count. `density`: its system's.
  int resolveFeed(std::size_t index, std::size_t f, std::vector<int>& fed_by, double& density) {
    const Engine& e = d_.engines[index];
    const EngineFeed& feed = e.feeds[f];
    const std::string wf = fmt::format("{}.feeds[{}]", enginePath(index), f);
    std::size_t system = 0;
    const int g = findOutlet(feed, wf, system);
    int& taken = fed_by[static_cast<std::size_t>(g)];
    if (taken >= 0) {
      fail(wf + ".outlet", "an outlet that no other engine takes",
           fmt::format("'{}/{}' (also fed to engines[{}])", feed.system, feed.outlet, taken));
    }
    taken = static_cast<int>(index);
    const double m = multiplicity(g, std::string::npos);
    if (m != static_cast<double>(e.count)) {
      const std::string name = feed.system + (feed.outlet.empty() ? "" : "/" + feed.outlet);
      fail(enginePath(index) + ".count",
           fmt::format("the multiplicity of its outlet '{}' (the product of the symmetric "
                       "junctions on its path: {:.0f})",
                       name, m),
           fmt::format("{}", e.count));
    }
    density = d_.systems[system].density;
    return g;
  }

  void addEngine(std::size_t index, std::vector<int>& fed_by) {
    const Engine& e = d_.engines[index];
    checkEngineScalars(e, index);
    const std::string w = enginePath(index);
    std::vector<int> outlets(e.feeds.size());
    std::vector<double> density(e.feeds.size());
    for (std::size_t f = 0; f < e.feeds.size(); ++f)
      outlets[f] = resolveFeed(index, f, fed_by, density[f]);
    const Gains gains = engineGains(e, density, w);
    if (!(gains.oxidizer + gains.fuel > 0.0)) {
      fail(w + (e.feeds.size() == 2 ? ".oxidizer_gain" : ".chamber"),
           "chamber pressure gains not all zero", "G_o = G_f = 0");
    }
    TreeEngine te;
    te.thrust = e.count * e.chamber.throat_area * e.chamber.thrust_coefficient;
    te.time_lag = e.chamber.time_lag;
    te.delay = e.chamber.delay;
    if (e.chamber.delay > 0.0) transcendental_ = true;
    te.outlet = static_cast<int>(tree_.outlets.size());
    tree_.engines.push_back(te);
    for (std::size_t f = 0; f < outlets.size(); ++f)
      addOutlet(e.feeds[f], outlets[f], gains, outlets.size() == 2);
    if (outlets.size() == 2) tree_.couplings += 2;
  }

  // The chamber boundary at the end of outlet segment g (of the last engine added).
  void addOutlet(const EngineFeed& feed, int g, const Gains& gains, bool two) {
    TreeOutlet o;
    o.segment = g;
    o.engine = static_cast<int>(tree_.engines.size()) - 1;
    o.oxidizer = feed.propellant == Propellant::kOxidizer;
    o.gain = o.oxidizer ? gains.oxidizer : gains.fuel;
    if (two) {
      o.other_gain = o.oxidizer ? gains.fuel : gains.oxidizer;
      o.coupling = 0;  // numbered by numberCouplings()
    }
    tree_.segments[static_cast<std::size_t>(g)].outlet = static_cast<int>(tree_.outlets.size());
    tree_.outlets.push_back(o);
  }

  // The coupled flows: every oxidizer flow, then every fuel flow (a block of source columns
  // then reaches fewer systems: the oxidizer flows only the fuel systems, and so on).
  void numberCouplings() {
    int next = 0;
    for (const bool ox : {true, false}) {
      for (TreeOutlet& o : tree_.outlets) {
        if (o.coupling >= 0 && o.oxidizer == ox) o.coupling = next++;
      }
    }
    for (const TreeEngine& e : tree_.engines) {
      const std::size_t first = static_cast<std::size_t>(e.outlet);
      if (first + 1 >= tree_.outlets.size() ||
          tree_.outlets[first + 1].engine != tree_.outlets[first].engine)
        continue;
      tree_.outlets[first].other_coupling = tree_.outlets[first + 1].coupling;
      tree_.outlets[first + 1].other_coupling = tree_.outlets[first].coupling;
    }
  }

  // Which source columns enter each system's sweeps: its tank, its pumps, the nodes its
  // elements move with, the other propellant's flow at its outlets.
  void markSources() {
    const std::size_t n =
        static_cast<std::size_t>(tree_.columns) + static_cast<std::size_t>(tree_.couplings);
    for (TreeSystem& ts : tree_.systems) {
      ts.sources.assign(n, 0);
      ts.sources[static_cast<std::size_t>(ts.tank_column)] = 1;
    }
    for (const TreeSegment& seg : tree_.segments) {
      std::vector<char>& mark = tree_.systems[static_cast<std::size_t>(seg.system)].sources;
      for (const TreeElement& te : seg.elements) {
        mark[static_cast<std::size_t>(te.motion.column)] = 1;
        mark[static_cast<std::size_t>(te.motion.joint_from)] = 1;
        if (te.pump >= 0) mark[static_cast<std::size_t>(te.pump_column)] = 1;
      }
      if (seg.outlet < 0) continue;
      const TreeOutlet& o = tree_.outlets[static_cast<std::size_t>(seg.outlet)];
      if (o.other_coupling >= 0)
        mark[static_cast<std::size_t>(tree_.columns) + static_cast<std::size_t>(o.other_coupling)] =
            1;
    }
  }

  int columnOf(const std::string& node) const {
    const auto it = std::find(velocity_nodes_.begin(), velocity_nodes_.end(), node);
    return static_cast<int>(it - velocity_nodes_.begin());
  }
  void addColumn(const std::string& node) {
    if (std::find(velocity_nodes_.begin(), velocity_nodes_.end(), node) == velocity_nodes_.end())
      velocity_nodes_.push_back(node);
  }

  const PumpElement& pumpElement(const PumpRef& p) const {
    return std::get<PumpElement>(d_.systems[p.system].segments[p.segment].elements[p.element]);
  }

  std::string segmentLabel(std::size_t i, std::size_t j) const {
    const SystemDescription& sys = d_.systems[i];
    if (!sys.segments[j].name.empty()) return sys.name + "/" + sys.segments[j].name;
    return j == 0 ? sys.name : fmt::format("{}/segments[{}]", sys.name, j);
  }

  // Rows: F1, F2 per system; F3 per pump (system order, pre-order); F4 per engine. Columns:
  // the tank nodes, the pump nodes, then the other element nodes.
  void assignRowsAndColumns() {
    for (std::size_t i = 0; i < d_.systems.size(); ++i) {
      const SystemDescription& sys = d_.systems[i];
      tree_.systems[i].first_row = static_cast<int>(force_names_.size());
      force_names_.push_back(sys.name + " F1 tank momentum");
      force_names_.push_back(sys.name + " F2 tank pressure");
      force_nodes_.push_back(sys.tank.node);
      force_nodes_.push_back(sys.tank.node);
      addColumn(sys.tank.node);
    }
    std::vector<int> pump_order;  // pump_refs_ indices in row order
    for (const TreeSystem& ts : tree_.systems) {
      for (int g : ts.order) {
        for (const TreeElement& te : tree_.segments[static_cast<std::size_t>(g)].elements) {
          if (te.pump >= 0) pump_order.push_back(te.pump);
        }
      }
    }
    tree_.pumps.assign(pump_refs_.size(), TreePump{});
    for (int p : pump_order) addPumpRow(p);
    for (std::size_t e = 0; e < d_.engines.size(); ++e) {
      tree_.engines[e].row = static_cast<int>(force_names_.size());
      force_names_.push_back(d_.engines[e].name + " F4 thrust");
      force_nodes_.push_back(d_.engines[e].chamber.node);
    }
    tree_.rows = static_cast<int>(force_names_.size());
    if (d_.kinematics != Kinematics::kSeed) addOtherColumns();
    tree_.columns = static_cast<int>(velocity_nodes_.size());
    for (std::size_t p = 0; p < pump_refs_.size(); ++p) {
      tree_.pumps[p].column = columnOf(pumpElement(pump_refs_[p]).node);
    }
    for (std::size_t i = 0; i < d_.systems.size(); ++i) {
      tree_.systems[i].tank_column = columnOf(d_.systems[i].tank.node);
    }
  }

  void addPumpRow(int p) {
    const PumpRef& ref = pump_refs_[static_cast<std::size_t>(p)];
    const PumpElement& pump = pumpElement(ref);
    const SystemDescription& sys = d_.systems[ref.system];
    int in_segment = 0;
    int nth = 0;
    for (std::size_t k = 0; k < sys.segments[ref.segment].elements.size(); ++k) {
      if (isPump(sys.segments[ref.segment].elements[k])) {
        ++in_segment;
        if (k <= ref.element) ++nth;
      }
    }
    TreePump& tp = tree_.pumps[static_cast<std::size_t>(p)];
    tp.row = static_cast<int>(force_names_.size());
    tp.inlet_area = pump.inlet_area;
    tp.steady_flow = pump.steady_flow;
    tp.rho = sys.density;
    tp.system = static_cast<int>(ref.system);
    const int g = globalSegment(ref.system, ref.segment);
    tp.multiplicity = multiplicity(g, ref.element);
    const std::string label = segmentLabel(ref.system, ref.segment) + " F3 pump";
    force_names_.push_back(in_segment > 1 ? fmt::format("{} {}", label, nth) : label);
    force_nodes_.push_back(pump.node);
    addColumn(pump.node);
  }

  int globalSegment(std::size_t system, std::size_t segment) const {
    int first = 0;
    for (std::size_t i = 0; i < system; ++i)
      first += static_cast<int>(d_.systems[i].segments.size());
    return first + static_cast<int>(segment);
  }

  void addOtherColumns() {
    std::vector<std::string> others;
    for (std::size_t i = 0; i < d_.systems.size(); ++i) {
      for (std::size_t j = 0; j < d_.systems[i].segments.size(); ++j) {
        const Segment& seg = d_.systems[i].segments[j];
        for (std::size_t k = 0; k < seg.element_nodes.size(); ++k) {
          const std::string& node = seg.element_nodes[k];
          if (node.empty() || isPump(seg.elements[k])) continue;
          if (!d_.node_order.empty() &&
              std::find(d_.node_order.begin(), d_.node_order.end(), node) == d_.node_order.end()) {
            fail(fmt::format("{}.element_nodes[{}]", segmentPath(i, j), k),
                 "a node of the structure", fmt::format("'{}'", node));
          }
          if (std::find(velocity_nodes_.begin(), velocity_nodes_.end(), node) ==
                  velocity_nodes_.end() &&
              std::find(others.begin(), others.end(), node) == others.end()) {
            others.push_back(node);
          }
        }
      }
    }
    if (!d_.node_order.empty()) {
      const auto rank = [&](const std::string& node) {
        return std::find(d_.node_order.begin(), d_.node_order.end(), node) - d_.node_order.begin();
      };
      std::stable_sort(
          others.begin(), others.end(),
          [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
    }
    velocity_nodes_.insert(velocity_nodes_.end(), others.begin(), others.end());
  }

  // The state carried down a path: the node by the default rule, the current node (joints),
  // the duct area before the next element.
  struct PathState {
    int rule_column;
    int current;
    double duct_area;
  };

  void prepareMotion(std::size_t i) {
    const TreeSystem& ts = tree_.systems[i];
    std::vector<PathState> at_end(tree_.segments.size(), PathState{0, 0, 0.0});
    for (int g : ts.order) {
      TreeSegment& seg = tree_.segments[static_cast<std::size_t>(g)];
      PathState state = seg.parent < 0 ? PathState{ts.tank_column, ts.tank_column, ts.outlet_area}
                                       : at_end[static_cast<std::size_t>(seg.parent)];
      const Segment& source = d_.systems[i].segments[static_cast<std::size_t>(seg.index)];
      for (TreeElement& te : seg.elements) prepareElement(te, source, state, ts.rho);
      at_end[static_cast<std::size_t>(g)] = state;
    }
  }

  void prepareElement(TreeElement& te, const Segment& source, PathState& state, double rho) {
    const Element& e = source.elements[te.index];
    if (te.pump >= 0) {
      const TreePump& tp = tree_.pumps[static_cast<std::size_t>(te.pump)];
      te.pump_column = tp.column;
      te.pump_injection = terms_.node_joints ? 0.0 : tp.inlet_area;
      state.rule_column = tp.column;
    }
    if (!terms_.node_joints && !terms_.inertial_pressure) return;  // the seed's fixed ducts
    const std::string node = source.element_nodes.empty() ? "" : source.element_nodes[te.index];
    DuctMotion& m = te.motion;
    m.column = te.pump >= 0 || node.empty() ? state.rule_column : columnOf(node);
    const double inlet = inletArea(e) > 0.0 ? inletArea(e) : state.duct_area;
    if (m.column != state.current && terms_.node_joints) {
      m.joint_area = inlet;
      m.joint_from = state.current;
      state.current = m.column;
    }
    if (terms_.inertial_pressure) m.inertial_mass = inertialMass(e, rho);
    state.duct_area = inlet;
  }

  NetworkDescription& d_;
  KinematicsTerms terms_;
  std::vector<PumpRef> pump_refs_;
  std::string overflow_;
};

// ---- evaluation: per block of source columns (the velocities, then the coupled chamber flows),
// a backward sweep (children before parents) and a forward sweep (parents before children) per
// system, the forces where they meet, then the small dense solve for the coupled flows.

struct Workspace {
  std::vector<Downstream> down_start;  // per segment: the chain downstream of its inlet
  std::vector<Upstream> up_end;        // per segment: the network upstream of its outlet end
  std::vector<Downstream> down_pin;    // per pump, at its inlet
  std::vector<Upstream> up_pin;
  MatrixXcd extended;  // (rows + couplings) x (columns + couplings)
  MatrixXcd system;
  MatrixXcd solution;
  Eigen::PartialPivLU<MatrixXcd> lu;

  void reserve(const NetworkTree& t) {
    if (down_start.size() < t.segments.size()) down_start.resize(t.segments.size());
    if (up_end.size() < t.segments.size()) up_end.resize(t.segments.size());
    if (down_pin.size() < t.pumps.size()) down_pin.resize(t.pumps.size());
    if (up_pin.size() < t.pumps.size()) up_pin.resize(t.pumps.size());
  }
};

Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

Complex chamberLag(const TreeEngine& e, Complex s) {
  Complex d = 1.0 / (1.0 + e.time_lag * s);
  if (e.delay > 0.0) d *= std::exp(-s * e.delay);
  return d;
}

class Evaluator {
 public:
  Evaluator(const NetworkDescription& d, const NetworkTree& t, Complex s, int base, int width)
      : d_(d), t_(t), s_(s), base_(base), width_(width), ws_(workspace()) {}

  void sweepSystem(const TreeSystem& ts) {
    for (auto it = ts.order.rbegin(); it != ts.order.rend(); ++it) backward(*it);
    for (int g : ts.order) forward(g);
  }

  void forces(const TreeSystem& ts, MatrixXcd& out) const {
    const Downstream& down = ws_.down_start[static_cast<std::size_t>(ts.order.front())];
    const Complex den1 = down.z + s_ * ts.tank_b;
    for (int col = base_; col < end(out); ++col) {
      const double xt = col == ts.tank_column ? 1.0 : 0.0;
      const Complex q1 = (s_ * ts.tank_a * xt - down.g.c[col - base_]) / den1;
      const Complex p1 = s_ * ts.tank_a * xt - s_ * ts.tank_b * q1;
      out(ts.first_row, col) = ts.rho_h * s_ * (q1 + ts.f1_area * xt);  // F1
      out(ts.first_row + 1, col) = ts.outlet_area * p1;                 // F2
    }
  }

  void pumpForces(std::size_t p, MatrixXcd& out) const {
    const TreePump& tp = t_.pumps[p];
    const Downstream& down = ws_.down_pin[p];
    const Upstream& up = ws_.up_pin[p];
    const Complex den = up.zu + down.z;
    for (int col = base_; col < end(out); ++col) {
      const int b = col - base_;
      const double xp = col == tp.column ? 1.0 : 0.0;
      const Complex q = (up.h.c[b] - down.g.c[b]) / den;
      const Complex pin = down.z * q + down.g.c[b];
      out(tp.row, col) =
          ElementKind<PumpElement>::force(tp.multiplicity, tp.inlet_area, tp.rho, tp.steady_flow,
                                          t_.pump_velocity_term, pin, q, xp);  // F3
    }
  }

  void outletForces(const TreeOutlet& o, bool first_of_engine, MatrixXcd& out) const {
    const TreeEngine& e = t_.engines[static_cast<std::size_t>(o.engine)];
    const Downstream end_down = outletBoundary(o);
    const Upstream& up = ws_.up_end[static_cast<std::size_t>(o.segment)];
    const Complex den = up.zu + end_down.z;
    for (int col = base_; col < end(out); ++col) {
      const int b = col - base_;
      const Complex q = (up.h.c[b] - end_down.g.c[b]) / den;
      if (o.coupling >= 0) out(t_.rows + o.coupling, col) = q;
      if (first_of_engine) out(e.row, col) = e.thrust * (end_down.z * q + end_down.g.c[b]);  // F4
    }
  }

 private:
  [[nodiscard]] int end(const MatrixXcd& out) const {
    return std::min(base_ + kSweepBlock, static_cast<int>(out.cols()));
  }

  // The chamber seen from an outlet: p = D G q + D G_other q_other.
  [[nodiscard]] Downstream outletBoundary(const TreeOutlet& o) const {
    const TreeEngine& e = t_.engines[static_cast<std::size_t>(o.engine)];
    const Complex one(1.0, 0.0);
    Complex z = o.gain / (one + e.time_lag * s_);
    if (e.delay > 0.0) z *= std::exp(-s_ * e.delay);
    Downstream w{z, ColumnBlock{base_, width_}};
    if (o.other_coupling >= 0)
      w.g.add(t_.columns + o.other_coupling, chamberLag(e, s_) * o.other_gain);
    return w;
  }

  [[nodiscard]] Matrix2cd measured(const TreeSegment& seg, const TreeElement& te) const {
    if (!isTabulatedKind(te.kind)) return Matrix2cd::Identity();
    const Segment& source = d_.systems[static_cast<std::size_t>(seg.system)]
                                .segments[static_cast<std::size_t>(seg.index)];
    return tabulatedTransfer(source.elements[te.index], s_, seg.prefix, te.index);
  }

  // Parallel children at the end of a segment: p common, flows add.
  [[nodiscard]] Downstream junctionDownstream(const TreeSegment& seg) const {
    Complex admittance(0.0, 0.0);
    ColumnBlock sources{base_, width_};
    for (int c : seg.children) {
      const Downstream& child = ws_.down_start[static_cast<std::size_t>(c)];
      const Complex inv = 1.0 / child.z;
      admittance += inv;
      for (int b = 0; b < width_; ++b) sources.c[b] += child.g.c[b] * inv;
    }
    Downstream w{1.0 / admittance, sources};
    w.g.multiply(w.z);
    return w;
  }

  // The network upstream of child c's inlet: the parent's upstream and c's siblings in parallel.
  [[nodiscard]] Upstream junctionUpstream(const TreeSegment& parent, int c) const {
    const Upstream& up =
        ws_.up_end[static_cast<std::size_t>(t_.segments[static_cast<std::size_t>(c)].parent)];
    Complex admittance(0.0, 0.0);
    ColumnBlock sources{base_, width_};
    for (int sibling : parent.children) {
      if (sibling == c) continue;
      const Downstream& other = ws_.down_start[static_cast<std::size_t>(sibling)];
      const Complex inv = 1.0 / other.z;
      admittance += inv;
      for (int b = 0; b < width_; ++b) sources.c[b] += other.g.c[b] * inv;
    }
    const Complex d = 1.0 + up.zu * admittance;
    Upstream w{up.zu / d, up.h};
    for (int b = 0; b < width_; ++b) w.h.c[b] = (up.h.c[b] + up.zu * sources.c[b]) / d;
    return w;
  }

  void backward(int g) {
    const TreeSegment& seg = t_.segments[static_cast<std::size_t>(g)];
    Downstream w = seg.outlet >= 0
                       ? outletBoundary(t_.outlets[static_cast<std::size_t>(seg.outlet)])
                       : junctionDownstream(seg);
    Downstream unused{};
    for (auto it = seg.elements.rbegin(); it != seg.elements.rend(); ++it) {
      const TreeElement& te = *it;
      const Matrix2cd t = measured(seg, te);
      Downstream& at_pin = te.pump >= 0 ? ws_.down_pin[static_cast<std::size_t>(te.pump)] : unused;
      backwardStep(w, at_pin,
                   {te.kind, te.count, te.c, te.motion, t, te.pump_column, te.pump_injection}, s_);
    }
    ws_.down_start[static_cast<std::size_t>(g)] = w;
  }

  void forward(int g) {
    const TreeSegment& seg = t_.segments[static_cast<std::size_t>(g)];
    Upstream w;
    if (seg.parent < 0) {
      const TreeSystem& ts = t_.systems[static_cast<std::size_t>(seg.system)];
      w = Upstream{s_ * ts.tank_b, ColumnBlock{base_, width_}};
      w.h.add(ts.tank_column, s_ * ts.tank_a);
    } else {
      w = junctionUpstream(t_.segments[static_cast<std::size_t>(seg.parent)], g);
    }
    Upstream unused{};
    for (const TreeElement& te : seg.elements) {
      const Matrix2cd t = measured(seg, te);
      Upstream& at_pin = te.pump >= 0 ? ws_.up_pin[static_cast<std::size_t>(te.pump)] : unused;
      forwardStep(w, at_pin,
                  {te.kind, te.count, te.c, te.motion, t, te.pump_column, te.pump_injection}, s_);
    }
    ws_.up_end[static_cast<std::size_t>(g)] = w;
  }

  const NetworkDescription& d_;
  const NetworkTree& t_;
  Complex s_;
  int base_;
  int width_;  ///< columns in this block (blockWidth)
  Workspace& ws_;
};

// R into r: the sweeps write the forces (and the coupled flows) per unit source column into
// `out` (r itself when no chamber couples two systems).
void evaluateTree(const NetworkDescription& d, const NetworkTree& t, Complex s, MatrixXcd& r) {
  r.resize(t.rows, t.columns);
  Workspace& ws = workspace();
  ws.reserve(t);
  const int nc = t.couplings;
  const int sources = t.columns + nc;
  MatrixXcd& out = nc == 0 ? r : ws.extended;
  if (nc > 0) out.resize(t.rows + nc, sources);
  out.setZero();  // the entries of systems a block of sources does not reach stay 0
  for (int base = 0; base < sources; base += kSweepBlock) {
    Evaluator ev(d, t, s, base, blockWidth(base, sources));
    const auto reached = [&](int system) {
      const std::vector<char>& mark = t.systems[static_cast<std::size_t>(system)].sources;
      const int end = std::min(base + kSweepBlock, sources);
      return std::any_of(mark.begin() + base, mark.begin() + end, [](char c) { return c != 0; });
    };
    for (std::size_t i = 0; i < t.systems.size(); ++i) {
      if (!reached(static_cast<int>(i))) continue;
      ev.sweepSystem(t.systems[i]);
      ev.forces(t.systems[i], out);
    }
    for (std::size_t p = 0; p < t.pumps.size(); ++p) {
      if (reached(t.pumps[p].system)) ev.pumpForces(p, out);
    }
    int engine = -1;
    for (const TreeOutlet& o : t.outlets) {
      if (reached(t.segments[static_cast<std::size_t>(o.segment)].system)) {
        ev.outletForces(o, o.engine != engine, out);
      }
      engine = o.engine;
    }
  }
  if (nc == 0) return;
  // q_c = E_qx x + E_qq q_c: (I - E_qq) S = E_qx, R = E_fx + E_fq S.
  ws.system = -out.bottomRightCorner(nc, nc);
  ws.system.diagonal().array() += 1.0;
  ws.lu.compute(ws.system);
  ws.solution.resize(nc, t.columns);
  ws.solution.noalias() = ws.lu.solve(out.bottomLeftCorner(nc, t.columns));
  r = out.topLeftCorner(t.rows, t.columns);
  r.noalias() += out.topRightCorner(t.rows, nc) * ws.solution;
}

}  // namespace

// What a Network holds: the shorthand's FeedSystem, or the general form's prepared tree.
class Network::Impl {
 public:
  explicit Impl(FeedSystem single)
      : single_(std::move(single)), description_(networkDescriptionOf(single_->description())) {
    force_nodes_ = single_->forceNodes();
    force_names_ = FeedSystem::forceNames();
    velocity_nodes_ = single_->velocityNodes();
    transcendental_ = single_->isTranscendental();
    measured_ = single_->hasMeasuredElements();
  }
  explicit Impl(NetworkDescription description) : description_(std::move(description)) {
    TreeBuilder builder(description_);
    builder.build();
    tree_ = std::move(builder.tree_);
    force_nodes_ = std::move(builder.force_nodes_);
    force_names_ = std::move(builder.force_names_);
    velocity_nodes_ = std::move(builder.velocity_nodes_);
    transcendental_ = builder.transcendental_;
    measured_ = builder.measured_;
  }

  [[nodiscard]] const FeedSystem* single() const { return single_ ? &*single_ : nullptr; }
  [[nodiscard]] const NetworkTree* tree() const { return single_ ? nullptr : &tree_; }
  [[nodiscard]] const NetworkDescription& description() const { return description_; }
  [[nodiscard]] const std::vector<std::string>& forceNodes() const { return force_nodes_; }
  [[nodiscard]] const std::vector<std::string>& forceNames() const { return force_names_; }
  [[nodiscard]] const std::vector<std::string>& velocityNodes() const { return velocity_nodes_; }
  void velocityImpedance(Complex s, MatrixXcd& r) const {
    if (single_) {
      single_->velocityImpedance(s, r);
    } else {
      evaluateTree(description_, tree_, s, r);
    }
  }
  [[nodiscard]] bool isTranscendental() const { return transcendental_; }
  [[nodiscard]] bool hasMeasuredElements() const { return measured_; }

 private:
  std::optional<FeedSystem> single_;
  NetworkDescription description_;
  NetworkTree tree_;
  std::vector<std::string> force_nodes_;
  std::vector<std::string> force_names_;
  std::vector<std::string> velocity_nodes_;
  bool transcendental_ = false;
  bool measured_ = false;
};

Network::Network(NetworkDescription description)
    : impl_(std::make_shared<const Impl>(std::move(description))) {}

Network::Network(FeedSystem single) : impl_(std::make_shared<const Impl>(std::move(single))) {}

Network generalNetwork(const FeedSystemDescription& shorthand) {
  return Network(networkDescriptionOf(shorthand));
}

const FeedSystem* Network::singleSystem() const { return impl_->single(); }
const NetworkDescription& Network::description() const { return impl_->description(); }
int Network::forceRows() const { return static_cast<int>(impl_->forceNodes().size()); }
int Network::velocityColumns() const { return static_cast<int>(impl_->velocityNodes().size()); }
const std::vector<std::string>& Network::forceNodes() const { return impl_->forceNodes(); }
const std::vector<std::string>& Network::forceNames() const { return impl_->forceNames(); }
const std::vector<std::string>& Network::velocityNodes() const { return impl_->velocityNodes(); }

MatrixXcd Network::velocityImpedance(Complex s) const {
  MatrixXcd r(forceRows(), velocityColumns());
  velocityImpedance(s, r);
  return r;
}
void Network::velocityImpedance(Complex s, MatrixXcd& r) const { impl_->velocityImpedance(s, r); }
bool Network::isTranscendental() const { return impl_->isTranscendental(); }
bool Network::hasMeasuredElements() const { return impl_->hasMeasuredElements(); }

namespace detail {
const NetworkTree* networkTree(const Network& network) { return network.impl()->tree(); }
}  // namespace detail

CouplingDofs couplingDofs(const Network& network,
                          const std::function<Eigen::Index(const std::string&)>& dof_of) {
  std::vector<Eigen::Index> rows;
  std::vector<Eigen::Index> columns;
  for (const std::string& node : network.forceNodes()) rows.push_back(dof_of(node));
  for (const std::string& node : network.velocityNodes()) columns.push_back(dof_of(node));
  return CouplingDofs(std::move(rows), std::move(columns));
}

}  // namespace lvstab::propulsion
