// lvstab — reader of the general form of the `propulsion` section: a propulsion network
// (lvstab/propulsion/network.h; docs/propulsion.md, "Model file: propulsion networks").
#include <algorithm>
#include <map>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "element_registry_internal.h"
#include "lvstab/io/model_keys.h"
#include "lvstab/propulsion/reader.h"
#include "reader_internal.h"

namespace lvstab::propulsion {

namespace {

using detail::Suction;
using io::Check;
using io::NodeView;

constexpr long long kMaxEngineCount = 1000;
constexpr std::size_t kMaxExplicitBranches = 1000;
/// How many names a message lists before "...".
constexpr std::size_t kNamesShown = 12;

/// The shorthand's own keys, which the general form does not accept.
constexpr std::string_view kShorthandKeys[] = {"density", "tank", "feedline", "chamber"};

/// Where one segment of a system came from, and what the checks learn about it.
struct SegmentSource {
  NodeView at;                 ///< the branch's `name` (the system's `name` for the trunk)
  std::string outlet;          ///< "lox/e1", or "lox" for the trunk
  long long multiplicity = 1;  ///< product of the symmetric junctions from the tank to its end
  bool has_children = false;   ///< ends in an explicit junction (not an outlet)
  int engine = -1;             ///< the engine its outlet feeds (-1: none yet)
  std::string fed_at;          ///< field path of that feed
};

struct SystemSource {
  NodeView at;  ///< the system's map
  std::vector<SegmentSource> segments;
  std::map<std::string, int> segment_of;  ///< branch name -> segment (the first of a name)
};

/// Names seen so far and the path of the map that has each (uniqueness in n log n).
using NameTable = std::map<std::string, std::string>;

/// What every part of the reading needs.
struct Context {
  const std::vector<std::string>* structure_nodes = nullptr;
  Suction suction;
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t shown = std::min(names.size(), kNamesShown);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > shown) out += ", ...";
  return out.empty() ? std::string("none") : out;
}

bool isExplicitJunction(const NodeView& e) {
  return e.isMap() && e.has("type") && e.child("type").isScalar() &&
         e.child("type").asString() == "junction" && e.has("branches") &&
         e.child("branches").isSequence();
}

/// A name engines refer to: non-empty (requiredString says so), without '/'.
void checkNameText(const NodeView& parent, const std::string& name) {
  if (name.find('/') != std::string::npos) {
    parent.problemAt("name", fmt::format("expected a name without '/' (outlets are named "
                                         "<system>/<branch>), found '{}'",
                                         name));
  }
}

/// Records a problem at the second of two maps with the same `name` in `seen` (name -> path).
void checkUnique(const NodeView& parent, const std::string& name, const char* what,
                 NameTable& seen) {
  if (name.empty()) return;
  const auto [at, inserted] = seen.emplace(name, parent.path());
  if (!inserted) {
    parent.problemAt("name",
                     fmt::format("duplicate {} name '{}' (also at {})", what, name, at->second));
  }
}

void readSegment(const NodeView& feedline, int index, SystemDescription& system,
                 SystemSource& source, const Context& context, NameTable& names);

/// The branches of an explicit junction that ends segment `parent`: one child segment each.
void readBranches(const NodeView& junction, int parent, SystemDescription& system,
                  SystemSource& source, const Context& context, NameTable& names) {
  junction.allowOnlyKeys(io::modelKeys("propulsion.network_junction"));
  if (junction.has("node")) {
    junction.problemAt("node",
                       "an explicit junction (a list of branches) has no duct of its own: give "
                       "the node on the elements of its branches");
  }
  const std::vector<NodeView> branches = junction.child("branches").elements();
  if (branches.empty()) {
    junction.problemAt("branches", "expected at least one branch {name: ..., feedline: [...]}");
    return;
  }
  if (branches.size() > kMaxExplicitBranches) {
    junction.problemAt("branches", fmt::format("expected at most {} branches, found {}",
                                               kMaxExplicitBranches, branches.size()));
    return;
  }
  source.segments[static_cast<std::size_t>(parent)].has_children = true;
  const long long multiplicity = source.segments[static_cast<std::size_t>(parent)].multiplicity;
  for (const NodeView& b : branches) {
    if (!b.isMap()) {
      b.problem("expected a branch {name: ..., feedline: [...]}, found " + b.describe());
      continue;
    }
    b.allowOnlyKeys(io::modelKeys("propulsion.branch"));
    Segment segment;
    segment.name = b.requiredString("name");
    segment.parent = parent;
    checkNameText(b, segment.name);
    checkUnique(b, segment.name, "branch", names);
    const int index = static_cast<int>(system.segments.size());
    source.segment_of.emplace(segment.name, index);
    source.segments.push_back(SegmentSource{b.has("name") ? b.child("name") : b,
                                            system.name + "/" + segment.name, multiplicity, false,
                                            -1, ""});
    system.segments.push_back(std::move(segment));
    const NodeView feedline = b.child("feedline");
    if (!feedline.isAbsent()) readSegment(feedline, index, system, source, context, names);
  }
}

/// Reads the chain `feedline` into segment `index` of `system`; an explicit junction at its end
/// adds the child segments.
void readSegment(const NodeView& feedline, int index, SystemDescription& system,
                 SystemSource& source, const Context& context, NameTable& names) {
  const std::vector<NodeView> elements = feedline.elements();
  if (feedline.isSequence() && elements.empty()) {
    feedline.problem("expected at least one element");
  }
  const auto at = static_cast<std::size_t>(index);
  std::vector<NodeView> with_node;
  std::optional<NodeView> split;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const NodeView& e = elements[i];
    if (isExplicitJunction(e)) {
      if (i + 1 == elements.size()) {
        split = e;
      } else {
        e.problemAt("branches",
                    fmt::format("an explicit junction (a list of branches) must be the last "
                                "element of its feed line; found {} element(s) after it (move "
                                "them into the branches)",
                                elements.size() - 1 - i));
      }
      continue;
    }
    std::optional<Element> element =
        detail::readElement(e, nullptr, context.structure_nodes, context.suction);
    if (!element) continue;
    source.segments[at].multiplicity *= detail::branchesOf(*element);
    const bool is_pump = detail::ownNode(*element) != nullptr;  // its `node` is its own
    system.segments[at].elements.push_back(std::move(*element));
    system.segments[at].element_nodes.push_back(is_pump ? std::string() : e.stringOr("node", ""));
    if (!is_pump && e.has("node")) with_node.push_back(e);
  }
  detail::checkElementNodes(with_node, context.structure_nodes);
  if (split) readBranches(*split, index, system, source, context, names);
}

void readSystem(const NodeView& s, const Context& base, NetworkDescription& d,
                std::vector<SystemSource>& sources) {
  if (!s.isMap()) {
    s.problem("expected a feed system {name, density, tank, feedline}, found " + s.describe());
    return;
  }
  s.allowOnlyKeys(io::modelKeys("propulsion.system"));
  SystemDescription system;
  system.name = s.requiredString("name");
  checkNameText(s, system.name);
  system.density = s.requiredNumber("density", Check::kPositive);
  Context context = base;
  context.suction.density_kg_m3 = system.density;
  context.suction.tank_path = s.path() + ".tank";
  const NodeView tank = s.child("tank");
  if (!tank.isAbsent()) {
    detail::readTank(tank, context.structure_nodes, system.tank, context.suction);
  }
  context.suction.liquid_height_m = system.tank.liquid_height;
  system.segments.emplace_back();  // the trunk, from the tank outlet
  SystemSource source{
      s, {SegmentSource{s.has("name") ? s.child("name") : s, system.name, 1, false, -1, ""}}, {}};
  NameTable names;
  const NodeView feedline = s.child("feedline");
  if (!feedline.isAbsent()) readSegment(feedline, 0, system, source, context, names);
  d.systems.push_back(std::move(system));
  sources.push_back(std::move(source));
}

/// One feed `<system>` or `<system>/<branch>`.
EngineFeed parseFeed(Propellant propellant, const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return EngineFeed{propellant, text, ""};
  return EngineFeed{propellant, text.substr(0, slash), text.substr(slash + 1)};
}

void readFeeds(const NodeView& feeds, Engine& engine) {
  if (!feeds.allowOnlyKeys(io::modelKeys("propulsion.feeds"))) return;
  for (const Propellant p : {Propellant::kOxidizer, Propellant::kFuel}) {
    const std::string key = propellantName(p);
    if (!feeds.has(key)) continue;
    const std::string text = feeds.requiredString(key);
    if (!text.empty()) engine.feeds.push_back(parseFeed(p, text));
  }
  if (!feeds.has("oxidizer") && !feeds.has("fuel")) {
    feeds.problem(
        "expected `oxidizer`, `fuel` or both: the outlets (<system> or <system>/<branch>) that "
        "feed the chamber, found an empty map");
  }
}

/// The keys of a two-propellant chamber: one of mixture_ratio (with cstar_mixture_slope) and
/// pressure_gains when fed by both propellants, none of them otherwise.
void readMixture(const NodeView& chamber, bool two_propellants, Engine& engine) {
  const bool mixture = chamber.has("mixture_ratio") || chamber.has("cstar_mixture_slope");
  const bool gains = chamber.has("pressure_gains");
  if (!two_propellants) {
    for (const char* key : {"mixture_ratio", "cstar_mixture_slope", "pressure_gains"}) {
      if (chamber.has(key)) {
        chamber.problemAt(key,
                          "is used only by a chamber fed by two propellants (feeds: "
                          "{oxidizer: ..., fuel: ...}); this one is fed by one");
      }
    }
    return;
  }
  if (mixture && gains) {
    chamber.problemAt("pressure_gains",
                      "expected either mixture_ratio (with cstar_mixture_slope) or "
                      "pressure_gains, found both");
    return;
  }
  if (!mixture && !gains) {
    chamber.problemAt(
        "mixture_ratio",
        "a chamber fed by oxidizer and fuel needs mixture_ratio (MR = mdot_o / mdot_f, with "
        "cstar_mixture_slope dc*/dMR in m/s, default 0) or pressure_gains: {oxidizer, fuel} "
        "(Pa s/m^3), found neither");
    return;
  }
  if (gains) {
    const NodeView g = chamber.child("pressure_gains");
    g.allowOnlyKeys(io::modelKeys("propulsion.pressure_gains"));
    engine.oxidizer_gain = g.requiredNumber("oxidizer", Check::kNonNegative);
    engine.fuel_gain = g.requiredNumber("fuel", Check::kNonNegative);
    return;
  }
  if (!chamber.has("mixture_ratio")) {
    chamber.problemAt("mixture_ratio",
                      "cstar_mixture_slope (dc*/dMR) needs mixture_ratio, the operating MR = "
                      "mdot_o / mdot_f, found none");
    return;
  }
  engine.mixture_ratio = chamber.requiredNumber("mixture_ratio", Check::kPositive);
  engine.cstar_mixture_slope = chamber.numberOr("cstar_mixture_slope", 0.0);
}

void readChamber(const NodeView& chamber, Engine& engine) {
  chamber.allowOnlyKeys(io::modelKeys("propulsion.network_chamber"));
  engine.chamber.cstar = chamber.requiredNumber("cstar", Check::kPositive);
  engine.chamber.throat_area = chamber.requiredNumber("throat_area", Check::kPositive);
  engine.chamber.thrust_coefficient =
      chamber.requiredNumber("thrust_coefficient", Check::kPositive);
  engine.chamber.time_lag = chamber.requiredNumber("time_lag", Check::kNonNegative);
  engine.chamber.delay = chamber.numberOr("delay", 0.0, Check::kNonNegative);
  readMixture(chamber, engine.feeds.size() == 2, engine);
}

void readEngine(const NodeView& e, const std::vector<std::string>* structure_nodes,
                NetworkDescription& d, std::vector<NodeView>& engine_views) {
  if (!e.isMap()) {
    e.problem("expected an engine {name, node, chamber, feeds}, found " + e.describe());
    return;
  }
  e.allowOnlyKeys(io::modelKeys("propulsion.engine"));
  Engine engine;
  engine.name = e.requiredString("name");
  engine.chamber.node = e.requiredString("node");
  detail::checkNode(e, "node", engine.chamber.node, structure_nodes);
  engine.count = static_cast<int>(e.integerOr("count", 1, 1, kMaxEngineCount));
  const NodeView feeds = e.child("feeds");
  if (!feeds.isAbsent()) readFeeds(feeds, engine);
  const NodeView chamber = e.child("chamber");
  if (!chamber.isAbsent()) readChamber(chamber, engine);
  d.engines.push_back(std::move(engine));
  engine_views.push_back(e);
}

std::vector<std::string> outletsOf(const SystemSource& system) {
  std::vector<std::string> out;
  for (const SegmentSource& s : system.segments) {
    if (!s.has_children) out.push_back(s.outlet);
  }
  return out;
}

/// The segment a feed names, or -1 (a problem recorded at `at`).
int feedSegment(const EngineFeed& feed, const SystemSource& system, const NodeView& at) {
  const std::string text = feed.outlet.empty() ? feed.system : feed.system + "/" + feed.outlet;
  if (feed.outlet.empty()) {
    if (!system.segments.front().has_children) return 0;
    at.problem(fmt::format("system '{}' has several outlets ({}): name one as {}/<branch>",
                           feed.system, joined(outletsOf(system)), feed.system));
    return -1;
  }
  if (const auto found = system.segment_of.find(feed.outlet); found != system.segment_of.end()) {
    if (system.segments[static_cast<std::size_t>(found->second)].has_children) {
      at.problem(fmt::format("'{}' is not an outlet: it splits into branches (outlets of '{}': {})",
                             text, feed.system, joined(outletsOf(system))));
      return -1;
    }
    return found->second;
  }
  at.problem(fmt::format("unknown outlet '{}' (outlets of '{}': {})", text, feed.system,
                         joined(outletsOf(system))));
  return -1;
}

/// Resolves every engine's feeds: known systems and outlets, each outlet fed once, the engine
/// count equal to the outlets' multiplicity; then every outlet fed.
/// Returns false when a feed names no outlet (the outlets left unfed are then not reported).
bool checkFeeds(const NetworkDescription& d, const std::vector<NodeView>& engine_views,
                std::vector<SystemSource>& sources) {
  bool resolved = true;
  std::vector<std::string> system_names;
  std::map<std::string, std::size_t> system_index;  // the first system of each name
  for (const SystemDescription& s : d.systems) {
    system_index.emplace(s.name, system_names.size());
    system_names.push_back(s.name);
  }
  for (std::size_t i = 0; i < d.engines.size(); ++i) {
    const Engine& engine = d.engines[i];
    const NodeView feeds = engine_views[i].child("feeds");
    bool count_reported = false;
    for (const EngineFeed& feed : engine.feeds) {
      const NodeView at = feeds.child(propellantName(feed.propellant));
      const auto system = system_index.find(feed.system);
      if (system == system_index.end()) {
        at.problem(
            fmt::format("unknown system '{}' (systems: {})", feed.system, joined(system_names)));
        resolved = false;
        continue;
      }
      const std::size_t s = system->second;
      const int k = feedSegment(feed, sources[s], at);
      if (k < 0) {
        resolved = false;
        continue;
      }
      SegmentSource& segment = sources[s].segments[static_cast<std::size_t>(k)];
      if (segment.engine >= 0) {
        at.problem(
            fmt::format("outlet '{}' already feeds engine '{}' ({}); an outlet feeds "
                        "exactly one engine",
                        segment.outlet, d.engines[static_cast<std::size_t>(segment.engine)].name,
                        segment.fed_at));
        continue;
      }
      segment.engine = static_cast<int>(i);
      segment.fed_at = at.path();
      if (segment.multiplicity != engine.count && !count_reported) {
        count_reported = true;
        engine_views[i].problemAt(
            "count", fmt::format("expected count {} (the multiplicity of outlet '{}': the product "
                                 "of the symmetric junctions on its path from the tank), found {}",
                                 segment.multiplicity, segment.outlet, engine.count));
      }
    }
    if (engine.feeds.size() == 2 && engine.feeds[0].system == engine.feeds[1].system) {
      feeds.problemAt("fuel", fmt::format("the oxidizer and the fuel come from the same system "
                                          "'{}'; expected two systems",
                                          engine.feeds[1].system));
    }
  }
  return resolved;
}

void checkEveryOutletFed(const std::vector<SystemSource>& sources) {
  for (const SystemSource& system : sources) {
    for (const SegmentSource& s : system.segments) {
      if (s.has_children || s.engine >= 0) continue;
      s.at.problem(
          fmt::format("outlet '{}' feeds no engine: name it in the `feeds` of one "
                      "engine (for an engine out, remove its branches)",
                      s.outlet));
    }
  }
}

void reportMixedForms(const NodeView& section) {
  std::vector<std::string> found;
  for (std::string_view key : kShorthandKeys) {
    if (section.has(key)) found.emplace_back(key);
  }
  const bool engines_number = section.has("engines") && section.child("engines").isScalar();
  if (engines_number) found.emplace_back("engines (a number)");
  if (found.empty()) return;
  std::string keys;
  for (std::size_t i = 0; i < found.size(); ++i) {
    keys += fmt::format("{}`{}`", i ? ", " : "", found[i]);
  }
  section.problemAt(engines_number && found.size() == 1 ? std::string_view("engines")
                                                        : std::string_view(found.front()),
                    fmt::format("mixes the two forms of the propulsion section: the general "
                                "form's `systems` with the shorthand's {} (give either `systems` "
                                "and a list of `engines`, or density, engines, tank, feedline "
                                "and chamber)",
                                keys));
}

/// The keys the section may have: the general form's, and the shorthand's (reported as mixing).
std::vector<std::string> sectionKeys() {
  std::vector<std::string> keys = io::modelKeys("propulsion.network");
  for (std::string_view key : kShorthandKeys) keys.emplace_back(key);
  return keys;
}

template <class Read>
void forEachItem(const NodeView& section, const char* key, const char* what, Read read) {
  const NodeView list = section.child(key);
  if (list.isAbsent() || (list.isScalar() && std::string_view(key) == "engines")) return;
  const std::vector<NodeView> items = list.elements();
  if (list.isSequence() && items.empty())
    list.problem(fmt::format("expected at least one {}", what));
  for (const NodeView& item : items) read(item);
}

void checkUniqueNames(const std::vector<NodeView>& views, const char* what) {
  NameTable seen;
  for (const NodeView& v : views) {
    if (v.isMap() && v.has("name") && v.child("name").isScalar()) {
      checkUnique(v, v.child("name").asString(), what, seen);
    }
  }
}

/// The quoted name after `prefix` in `message` ("engine 'e1'" -> "e1"), or "".
std::string quotedAfter(std::string_view message, std::string_view prefix) {
  const std::size_t at = message.find(prefix);
  if (at == std::string_view::npos) return {};
  const std::size_t start = at + prefix.size();
  const std::size_t end = message.find('\'', start);
  if (end == std::string_view::npos) return {};
  return std::string(message.substr(start, end - start));
}

/// The map (in the list `key` of `parent`) whose `name` is `name`.
std::optional<NodeView> namedItem(const NodeView& parent, const char* key,
                                  const std::string& name) {
  if (name.empty() || !parent.isMap() || !parent.has(key)) return std::nullopt;
  const NodeView list = parent.child(key);
  if (!list.isSequence()) return std::nullopt;
  for (const NodeView& item : list.elements()) {
    if (item.isMap() && item.has("name") && item.child("name").isScalar() &&
        item.child("name").asString() == name) {
      return item;
    }
  }
  return std::nullopt;
}

/// The branch named `name` anywhere in the tree below `feedline`.
std::optional<NodeView> namedBranch(const NodeView& feedline, const std::string& name) {
  if (!feedline.isSequence()) return std::nullopt;
  for (const NodeView& e : feedline.elements()) {
    if (!isExplicitJunction(e)) continue;
    for (const NodeView& b : e.child("branches").elements()) {
      if (!b.isMap()) continue;
      if (b.has("name") && b.child("name").isScalar() && b.child("name").asString() == name) {
        return b;
      }
      if (b.has("feedline")) {
        if (std::optional<NodeView> found = namedBranch(b.child("feedline"), name)) return found;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

namespace detail {

NodeView constructionProblemNode(const NodeView& section, const std::string& message) {
  if (std::optional<NodeView> engine =
          namedItem(section, "engines", quotedAfter(message, "engine '"))) {
    return *engine;
  }
  std::string system_name = quotedAfter(message, "system '");
  std::string branch_name = quotedAfter(message, "segment '");
  if (branch_name.empty()) branch_name = quotedAfter(message, "branch '");
  const std::string outlet = quotedAfter(message, "outlet '");
  if (const std::size_t slash = outlet.find('/'); slash != std::string::npos) {
    system_name = outlet.substr(0, slash);
    branch_name = outlet.substr(slash + 1);
  }
  const std::optional<NodeView> system = namedItem(section, "systems", system_name);
  if (!system) return section;
  if (!branch_name.empty() && system->has("feedline")) {
    if (std::optional<NodeView> b = namedBranch(system->child("feedline"), branch_name)) return *b;
  }
  return *system;
}

}  // namespace detail

bool isNetworkForm(const io::NodeView& section) {
  return section.isMap() && section.has("systems");
}

std::optional<NetworkDescription> readNetworkDescription(
    const io::NodeView& section, const std::vector<std::string>* structure_nodes) {
  io::Diagnostics& diagnostics = section.document().diagnostics();
  const std::size_t problems_before = diagnostics.count();
  section.allowOnlyKeys(sectionKeys());  // "expected a map" when it is not one
  if (!section.isMap()) return std::nullopt;
  reportMixedForms(section);

  NetworkDescription d;
  d.kinematics = detail::readKinematics(section);
  d.auto_segments_fmax_hz = detail::lumpingFmaxHz(section);
  Context context;
  context.structure_nodes = structure_nodes;
  context.suction.collecting = section.document().scheduleMode() == io::ScheduleMode::kCollect;
  context.suction.axial_acceleration_m_s2 =
      section.optionalNumber("axial_acceleration", Check::kPositive);

  std::vector<SystemSource> sources;
  std::vector<NodeView> system_views;
  forEachItem(section, "systems", "feed system", [&](const NodeView& s) {
    system_views.push_back(s);
    readSystem(s, context, d, sources);
  });
  checkUniqueNames(system_views, "system");
  std::vector<NodeView> engine_views;
  forEachItem(section, "engines", "engine",
              [&](const NodeView& e) { readEngine(e, structure_nodes, d, engine_views); });
  checkUniqueNames(engine_views, "engine");
  if (checkFeeds(d, engine_views, sources)) checkEveryOutletFed(sources);

  if (diagnostics.count() != problems_before) return std::nullopt;
  if (structure_nodes != nullptr) d.node_order = *structure_nodes;  // the column order
  return d;
}

std::optional<Network> readPropulsionNetwork(const io::NodeView& section,
                                             const std::vector<std::string>* structure_nodes) {
  if (!isNetworkForm(section)) {
    std::optional<FeedSystem> single = readPropulsion(section, structure_nodes);
    if (!single) return std::nullopt;
    return Network(std::move(*single));
  }
  std::optional<NetworkDescription> d = readNetworkDescription(section, structure_nodes);
  if (!d) return std::nullopt;
  try {
    return Network(std::move(*d));
  } catch (const InputError& error) {
    detail::constructionProblemNode(section, error.what()).problem(error.what());
    return std::nullopt;
  }
}

}  // namespace lvstab::propulsion
