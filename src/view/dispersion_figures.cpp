#include "lvstab/view/dispersion_figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

namespace lvstab::view {

using nlohmann::json;

namespace {

constexpr std::array<double, 5> kPercentiles = {0.0, 5.0, 50.0, 95.0, 100.0};
/// Half-width of the single bin of values that are all equal: this share of |value| (or 1e-6).
constexpr double kDegenerateBinShare = 1e-3;
constexpr double kDegenerateBinFloor = 1e-6;

std::vector<double> finite(const std::vector<double>& values) {
  std::vector<double> v;
  for (const double x : values)
    if (std::isfinite(x)) v.push_back(x);
  return v;
}

/// The damping ratio of nominal root k in every analysed sample (NaN: no root matched).
std::vector<double> rootDamping(const std::vector<uncertainty::SampleResult>& samples,
                                std::size_t k) {
  std::vector<double> z;
  for (const uncertainty::SampleResult& s : samples) {
    if (s.status == uncertainty::SampleStatus::kOk && k < s.damping_ratio.size())
      z.push_back(s.damping_ratio[k]);
  }
  return z;
}

std::vector<double> leastDamping(const std::vector<uncertainty::SampleResult>& samples) {
  std::vector<double> z;
  for (const uncertainty::SampleResult& s : samples)
    if (s.status == uncertainty::SampleStatus::kOk) z.push_back(s.min_damping_ratio);
  return z;
}

/// A vertical dashed line on a histogram.
struct Mark {
  double value = 0.0;
  std::string name;
  std::string colour;
};

/// log10 of the gain margin g* of nominal root k in every analysed sample where it was found
/// (NaN elsewhere).
std::vector<double> rootLogGainMargin(const std::vector<uncertainty::SampleResult>& samples,
                                      std::size_t k) {
  std::vector<double> g;
  for (const uncertainty::SampleResult& s : samples) {
    if (s.status != uncertainty::SampleStatus::kOk || k >= s.margins.size()) continue;
    const uncertainty::SampleMargin& m = s.margins[k][0];
    g.push_back(m.outcome == uncertainty::MarginOutcome::kFound
                    ? std::log10(m.value)
                    : std::numeric_limits<double>::quiet_NaN());
  }
  return g;
}

/// "g* found in a of n analysed samples (beyond: b, not converged: c, none: d)".
std::string gainOutcomeText(const std::vector<uncertainty::SampleResult>& samples, std::size_t k) {
  std::array<long, 4> n{};
  long analysed = 0;
  for (const uncertainty::SampleResult& s : samples) {
    if (s.status != uncertainty::SampleStatus::kOk || k >= s.margins.size()) continue;
    ++analysed;
    ++n[static_cast<std::size_t>(s.margins[k][0].outcome)];
  }
  return fmt::format(
      "g* found in {} of {} analysed samples (beyond the walk's range: {}, not converged: {}, "
      "none: {})",
      n[0], analysed, n[2], n[3], n[1]);
}

/// The histogram as a bar trace (x: bin centres, y: counts, width: the bin width) and a
/// vertical line at the mark (the nominal value, or zeta = 0); `x_label` names the value.
Figure histogramFigure(const std::string& id, const std::string& title, const std::string& caption,
                       const std::vector<double>& values, const Mark& mark,
                       const std::string& x_label = "damping ratio") {
  const Histogram h = histogram(values);
  std::vector<double> centres;
  std::vector<std::string> text;
  long top = 0;
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    centres.push_back(0.5 * (h.edges[b] + h.edges[b + 1]));
    text.push_back(fmt::format("{} in [{:.5g}, {:.5g}{}: {} samples", x_label, h.edges[b],
                               h.edges[b + 1], b + 1 == h.counts.size() ? "]" : ")", h.counts[b]));
    top = std::max(top, h.counts[b]);
  }
  const double width = h.edges.size() > 1 ? h.edges[1] - h.edges[0] : 0.0;
  json bars = {{"type", "bar"},
               {"name", "samples per bin"},
               {"x", centres},
               {"y", h.counts},
               {"width", width},
               {"text", text},
               {"hoverinfo", "text"},
               {"textposition", "none"},
               {"marker", {{"color", "#1f77b4"}, {"line", {{"color", "white"}, {"width", 1}}}}}};
  Figure fig;
  fig.id = id;
  fig.title = title;
  fig.caption = caption;
  fig.traces = json::array({bars});
  json line = lineTrace(mark.name, {mark.value, mark.value}, {0.0, static_cast<double>(top)});
  line["line"] = {{"color", mark.colour}, {"dash", "dash"}};
  fig.traces.push_back(line);
  fig.layout = {{"xaxis", {{"title", {{"text", x_label}}}}},
                {"yaxis", {{"title", {{"text", "samples"}}}}},
                {"bargap", 0.0},
                {"legend", {{"orientation", "h"}, {"y", 1.12}}}};
  return fig;
}

Table percentileTable(const std::vector<pogo::Root>& nominal,
                      const std::vector<uncertainty::SampleResult>& samples) {
  Table t{{"root", "f0 (Hz)", "zeta0", "samples matched", "min", "p5", "p50", "p95", "max"}, {}};
  for (std::size_t k = 0; k < nominal.size(); ++k) {
    const std::vector<double> z = rootDamping(samples, k);
    std::vector<std::string> row = {
        std::to_string(k + 1), fmt::format("{:.3f}", nominal[k].frequencyHz()),
        fmt::format("{:.5f}", nominal[k].dampingRatio()), std::to_string(finite(z).size())};
    for (const double q : kPercentiles)
      row.push_back(fmt::format("{:.5f}", uncertainty::percentile(z, q)));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

Histogram histogram(const std::vector<double>& values) {
  const std::vector<double> v = finite(values);
  Histogram h;
  if (v.empty()) return h;
  const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
  double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) {
    const double half = std::max(kDegenerateBinFloor, kDegenerateBinShare * std::abs(lo));
    lo -= half;
    hi += half;
  }
  const int bins =
      std::clamp(static_cast<int>(std::ceil(2.0 * std::cbrt(static_cast<double>(v.size())))),
                 kMinHistogramBins, kMaxHistogramBins);
  const double width = (hi - lo) / bins;
  for (int b = 0; b <= bins; ++b) h.edges.push_back(b == bins ? hi : lo + b * width);
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (const double x : v) {
    const int b = std::clamp(static_cast<int>(std::floor((x - lo) / width)), 0, bins - 1);
    ++h.counts[static_cast<std::size_t>(b)];
  }
  return h;
}

DispersionCounts countSamples(const std::vector<uncertainty::SampleResult>& samples) {
  DispersionCounts c;
  c.samples = static_cast<long>(samples.size());
  for (const uncertainty::SampleResult& s : samples) {
    if (s.status != uncertainty::SampleStatus::kOk) {
      ++c.failed;
    } else if (s.growing) {
      ++c.growing;
    }
  }
  return c;
}

std::string probabilityText(const DispersionCounts& c) {
  if (c.analysed() <= 0) return "P(growing root): no sample could be analysed";
  const uncertainty::Interval ci = uncertainty::clopperPearson(c.growing, c.analysed());
  const double p = static_cast<double>(c.growing) / static_cast<double>(c.analysed());
  return fmt::format("P(growing root) = {:.5f}  95% Clopper-Pearson [{:.5f}, {:.5f}]  ({} of {})",
                     p, ci.lower, ci.upper, c.growing, c.analysed());
}

Section dispersionSection(const std::vector<pogo::Root>& nominal,
                          const std::vector<uncertainty::SampleResult>& samples,
                          const uncertainty::DispersionOptions& options) {
  const DispersionCounts c = countSamples(samples);
  Section s;
  s.title = fmt::format("Dispersion: {} samples ({}), seed {}", c.samples,
                        options.latin_hypercube ? "Latin hypercube" : "Monte Carlo", options.seed);
  s.text = fmt::format("{} samples ({}), seed {}: {} analysed, {} failed (left out)\n{}\n",
                       c.samples, options.latin_hypercube ? "Latin hypercube" : "Monte Carlo",
                       options.seed, c.analysed(), c.failed, probabilityText(c));
  const bool margins = !samples.empty() && !samples.front().margins.empty();
  if (margins) {
    s.text +=
        "The gain margin g* of each nominal band root is computed per sample (as `lvstab "
        "dispersion --margins band`); its histograms are of log10 g*:\n";
    for (std::size_t k = 0; k < nominal.size(); ++k)
      s.text += fmt::format("  root {} ({:.3f} Hz): {}\n", k + 1, nominal[k].frequencyHz(),
                            gainOutcomeText(samples, k));
  } else {
    s.text +=
        "The margins g*, phi*, c* are not computed per sample (the dispersion analyses the "
        "roots only).\n";
  }
  s.tables.push_back(percentileTable(nominal, samples));
  for (std::size_t k = 0; k < nominal.size(); ++k) {
    const pogo::Root& r = nominal[k];
    const std::string name =
        fmt::format("{:.3f} Hz (nominal damping {:.4f})", r.frequencyHz(), r.dampingRatio());
    s.figures.push_back(histogramFigure(
        fmt::format("dispersion-damping-{}", k + 1),
        fmt::format("Damping ratio of band root {}: {}", k + 1, name),
        "Damping ratio of the band root of each analysed sample nearest in frequency to the "
        "nominal root (samples with no band root left out). Dashed: the nominal value.",
        rootDamping(samples, k), {r.dampingRatio(), "nominal", "black"}));
  }
  for (std::size_t k = 0; margins && k < nominal.size(); ++k) {
    const std::vector<double> g = rootLogGainMargin(samples, k);
    if (finite(g).empty()) continue;  // no sample has a gain margin (the text says why)
    s.figures.push_back(histogramFigure(
        fmt::format("dispersion-gain-margin-{}", k + 1),
        fmt::format("Gain margin of band root {}: {:.3f} Hz", k + 1, nominal[k].frequencyHz()),
        "log10 of the gain margin g* (the factor on the propulsion coupling at which the root "
        "reaches the imaginary axis) of the band root of each analysed sample matched to the "
        "nominal root; samples where it was not found are left out (" +
            gainOutcomeText(samples, k) +
            "). Red dashed: g* = 1 (log10 g* = 0), below which the root grows.",
        g, {0.0, "stability boundary (g* = 1)", "red"}, "log10 g*"));
  }
  s.figures.push_back(histogramFigure(
      "dispersion-min-damping", "Least damping ratio of each sample",
      "The least damping ratio over the band roots of each analysed sample; left of the red "
      "stability boundary (zeta = 0) a band root grows. A sample counts as growing when any "
      "root grows, in the band or out of it, so P(growing) can exceed the share left of "
      "zeta = 0. " +
          probabilityText(c),
      leastDamping(samples), {0.0, "stability boundary (zeta = 0)", "red"}));
  return s;
}

}  // namespace lvstab::view
