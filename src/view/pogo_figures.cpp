#include "lvstab/view/pogo_figures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/LU>

#include "lvstab/core/error.h"

namespace lvstab::view {

using nlohmann::json;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr int kMinGridPoints = 8;
constexpr int kMaxGridPoints = 2000;
constexpr double kMinNearAxisWidth = 0.02;  ///< fine grid: at least this share of the region
constexpr double kNearAxisMargin = 3.0;     ///< ... and this times the largest |Re s| of a
                                            ///< lightly damped band root
constexpr double kLightDampingRatio = 0.1;

std::vector<double> logSpaced(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  const double a = std::log(lo);
  const double b = std::log(hi);
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = std::exp(a + (b - a) * i / (n - 1));
  return v;
}

std::vector<double> linSpaced(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (n - 1);
  return v;
}

/// Phase in degrees, unwrapped along the frequency axis.
std::vector<double> unwrappedPhaseDeg(const std::vector<Complex>& z) {
  std::vector<double> out;
  out.reserve(z.size());
  double previous = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    double p = std::arg(z[i]) * kRadToDeg;
    if (i > 0) p += 360.0 * std::round((previous - p) / 360.0);
    out.push_back(p);
    previous = p;
  }
  return out;
}

json entryLayout(const std::string& entry) {
  return {{"xaxis",
           {{"type", "log"},
            {"exponentformat", "power"},
            {"title", {{"text", "frequency (Hz)"}}},
            {"anchor", "y3"}}},
          {"yaxis",
           {{"type", "log"},
            {"exponentformat", "power"},
            {"domain", json::array({0.56, 1.0})},
            {"title", {{"text", fmt::format("|{}| (N s/m)", entry)}}}}},
          {"yaxis2", {{"domain", json::array({0.28, 0.52})}, {"title", {{"text", "phase (deg)"}}}}},
          {"yaxis3",
           {{"type", "log"},
            {"exponentformat", "power"},
            {"domain", json::array({0.0, 0.24})},
            {"title", {{"text", "fit error"}}}}},
          {"legend", {{"orientation", "h"}, {"y", 1.12}}}};
}

json onAxes(json trace, const char* yaxis) {
  trace["xaxis"] = "x";
  trace["yaxis"] = yaxis;
  return trace;
}

/// Figure per entry of R: |R|, phase and |R_fit - R| / max |R| of that entry.
std::vector<Figure> impedanceFigures(const pogo::CoupledProblem& problem,
                                     const pogo::PogoResult& result,
                                     const PogoFigureOptions& options) {
  std::vector<Figure> figures;
  if (!result.fast) return figures;
  const pogo::Band& band = result.options.band;
  const std::vector<double> f_hz = logSpaced(band.fmin_hz, band.fmax_hz, options.response_points);
  std::vector<MatrixXcd> exact, fitted;
  for (const double f : f_hz) {
    const Complex s(0.0, kTwoPi * f);
    exact.push_back(problem.impedance(s));
    fitted.push_back(result.fast->fit.evaluate(s));
  }
  const Eigen::Index rows = exact.front().rows();
  const Eigen::Index cols = exact.front().cols();
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      std::vector<Complex> e, m;
      double scale = 0.0;
      for (std::size_t k = 0; k < f_hz.size(); ++k) {
        e.push_back(exact[k](i, j));
        m.push_back(fitted[k](i, j));
        scale = std::max(scale, std::abs(exact[k](i, j)));
      }
      if (!(scale > 0.0)) continue;  // an entry that is identically zero
      std::vector<double> mag_e, mag_m, err;
      for (std::size_t k = 0; k < e.size(); ++k) {
        mag_e.push_back(std::abs(e[k]));
        mag_m.push_back(std::abs(m[k]));
        err.push_back(std::max(std::abs(m[k] - e[k]) / scale, 1e-17));
      }
      const std::string entry = fmt::format("R{}{}", i + 1, j + 1);
      Figure fig;
      fig.id = fmt::format("pogo-impedance-{}{}", i + 1, j + 1);
      fig.title = fmt::format("Velocity impedance {}(j omega): exact and fitted", entry);
      const std::string fitted_by =
          result.fast->from_state_space
              ? fmt::format("R from the network's state space, {} poles (no fit)",
                            result.fast->fit_order)
              : fmt::format("rational model s (sum c_k/(s - a_k) + D) of order {}",
                            result.fast->fit_order);
      fig.caption = fmt::format(
          "Entry ({}, {}) of R (force {} per velocity {}); the fit is the fast method's {}. "
          "Error: |R_fit - R| / max over the band of |R|; floored at 1e-17.",
          i + 1, j + 1, i + 1, j + 1, fitted_by);
      fig.traces = json::array({onAxes(lineTrace("exact |R|", f_hz, mag_e), "y"),
                                onAxes(lineTrace("fitted |R|", f_hz, mag_m), "y"),
                                onAxes(lineTrace("exact phase", f_hz, unwrappedPhaseDeg(e)), "y2"),
                                onAxes(lineTrace("fitted phase", f_hz, unwrappedPhaseDeg(m)), "y2"),
                                onAxes(lineTrace("relative error", f_hz, err), "y3")});
      fig.traces[1]["line"] = {{"dash", "dot"}};
      fig.traces[3]["line"] = {{"dash", "dot"}};
      fig.layout = entryLayout(entry);
      figures.push_back(std::move(fig));
    }
  }
  return figures;
}

/// log10 |det T^(s)| at s (T^ the scaled T of the exact method; differs from det T by a
/// constant factor).
double logAbsDet(const pogo::CoupledProblem& problem, Complex s, double omega_ref, MatrixXcd& t) {
  problem.assembleScaled(s, omega_ref, t);
  const Eigen::PartialPivLU<MatrixXcd> lu(t);
  const MatrixXcd& f = lu.matrixLU();
  double sum = 0.0;
  for (Eigen::Index k = 0; k < f.rows(); ++k) sum += std::log10(std::abs(f(k, k)));
  return sum;
}

std::vector<double> reals(const std::vector<Complex>& z) {
  std::vector<double> v;
  for (const Complex& c : z) v.push_back(c.real());
  return v;
}
std::vector<double> imags(const std::vector<Complex>& z) {
  std::vector<double> v;
  for (const Complex& c : z) v.push_back(c.imag());
  return v;
}

std::vector<std::string> rootTexts(const std::vector<Complex>& z) {
  std::vector<std::string> t;
  for (const Complex& c : z) {
    const double f = std::abs(c.imag()) / kTwoPi;
    const double zeta = -c.real() / std::max(std::abs(c), 1e-300);
    t.push_back(fmt::format("s = {:.6g} {:+.6g}j, f = {:.5g} Hz, damping {:.4g}", c.real(),
                            c.imag(), f, zeta));
  }
  return t;
}

std::vector<Complex> rootsOfKind(const pogo::PogoResult& r, pogo::RootKind kind) {
  std::vector<Complex> z;
  for (const pogo::Root& root : r.roots)
    if (root.kind == kind) z.push_back(root.s);
  return z;
}

/// Half-width of the strip along the imaginary axis that holds the lightly damped band roots.
double nearAxisHalfWidth(const pogo::PogoResult& result) {
  const pogo::Completeness& c = result.exact->completeness;
  double near = kMinNearAxisWidth * (c.region_re_max - c.region_re_min);
  for (const pogo::Root& r : result.roots) {
    if (r.kind == pogo::RootKind::kBand && r.dampingRatio() < kLightDampingRatio)
      near = std::max(near, kNearAxisMargin * std::abs(r.s.real()));
  }
  return near;
}

/// Re s of the map: a coarse grid over the whole counting region and a fine one around the
/// lightly damped band roots (narrow peaks close to the imaginary axis).
std::vector<double> mapGridRe(const pogo::PogoResult& result, int points) {
  const pogo::Completeness& c = result.exact->completeness;
  const double near = nearAxisHalfWidth(result);
  const double lo = std::max(c.region_re_min, -near);
  const double hi = std::min(c.region_re_max, near);
  std::vector<double> re = linSpaced(c.region_re_min, c.region_re_max, points / 3);
  const std::vector<double> fine = linSpaced(lo, hi, points - points / 3);
  re.insert(re.end(), fine.begin(), fine.end());
  std::sort(re.begin(), re.end());
  re.erase(std::unique(re.begin(), re.end()), re.end());
  return re;
}

Figure determinantMap(const pogo::CoupledProblem& problem, const pogo::PogoResult& result,
                      const PogoFigureOptions& options) {
  const pogo::Completeness& c = result.exact->completeness;
  const double omega_ref = result.options.band.omegaMax();
  const std::vector<double> re = mapGridRe(result, options.map_points_re);
  const std::vector<double> im = linSpaced(c.region_im_min, c.region_im_max, options.map_points_im);
  MatrixXcd t(problem.size(), problem.size());
  json z = json::array();
  for (const double w : im) {
    std::vector<double> row;
    for (const double sigma : re) {
      const double v = -logAbsDet(problem, Complex(sigma, w), omega_ref, t);
      row.push_back(std::isfinite(v) ? v : 300.0);  // on a root: the colour scale's top
    }
    z.push_back(row);
  }
  Figure fig;
  fig.id = "pogo-det-map";
  fig.title = "|det T(s)|^-1 over the band region of the s-plane";
  fig.caption =
      "log10 |det T(s)|^-1 (of the scaled T of the exact method: a constant offset from the "
      "physical T) over the region where the argument principle counts the roots; the roots "
      "are the peaks. Markers: band roots, the poles of R(s) inside the region, the contour. The "
      "view "
      "opens on the strip that holds the lightly damped roots; zoom out (double-click) for the "
      "whole region and the heavily damped roots.";
  // Colour scale over the strip that the view opens on.
  const double near = nearAxisHalfWidth(result);
  double z_lo = 1e300, z_hi = -1e300;
  for (std::size_t i = 0; i < im.size(); ++i) {
    for (std::size_t k = 0; k < re.size(); ++k) {
      if (std::abs(re[k]) > near) continue;
      z_lo = std::min(z_lo, static_cast<double>(z[i][k]));
      z_hi = std::max(z_hi, static_cast<double>(z[i][k]));
    }
  }
  json heat = {{"type", "heatmap"},
               {"zmin", z_lo},
               {"zmax", z_hi},
               {"name", "log10 |det T|^-1"},
               {"x", re},
               {"y", im},
               {"z", z},
               {"colorscale", "Viridis"},
               {"colorbar", {{"title", {{"text", "log10 |det T|^-1"}}}}}};
  const std::vector<Complex> band = rootsOfKind(result, pogo::RootKind::kBand);
  const std::vector<double> cx = {c.region_re_min, c.region_re_max, c.region_re_max,
                                  c.region_re_min, c.region_re_min};
  const std::vector<double> cy = {c.region_im_min, c.region_im_min, c.region_im_max,
                                  c.region_im_max, c.region_im_min};
  json contour = lineTrace("counting contour", cx, cy);
  contour["line"] = {{"color", "white"}, {"dash", "dash"}};
  json roots = markerTrace("band roots", reals(band), imags(band), rootTexts(band));
  roots["marker"] = {{"color", "red"}, {"size", 9}, {"symbol", "x"}};
  json poles = markerTrace("poles of R(s)", reals(c.poles), imags(c.poles), rootTexts(c.poles));
  poles["marker"] = {{"color", "white"}, {"size", 8}, {"symbol", "circle-open"}};
  fig.traces = json::array({heat, contour, roots, poles});
  fig.layout = {
      {"xaxis", {{"title", {{"text", "Re s (1/s)"}}}, {"range", json::array({-near, near})}}},
      {"yaxis", {{"title", {{"text", "Im s (rad/s)"}}}}},
      {"legend", {{"orientation", "h"}, {"y", 1.12}}}};
  return fig;
}

Figure rootMap(const pogo::PogoResult& result) {
  Figure fig;
  fig.id = "pogo-root-map";
  fig.title = "Roots of det T(s) = 0";
  fig.caption =
      "Every root found (Im s >= 0), by kind. Right of the imaginary axis: growing. The band "
      "roots decide the verdict in the band; every growing root is named in the verdict.";
  fig.traces = json::array();
  for (const pogo::RootKind kind : {pogo::RootKind::kBand, pogo::RootKind::kOutsideBand,
                                    pogo::RootKind::kReal, pogo::RootKind::kRigidBody}) {
    const std::vector<Complex> z = rootsOfKind(result, kind);
    if (z.empty()) continue;
    fig.traces.push_back(markerTrace(pogo::toString(kind), reals(z), imags(z), rootTexts(z)));
  }
  fig.layout = {{"xaxis", {{"title", {{"text", "Re s (1/s)"}}}, {"zeroline", true}}},
                {"yaxis", {{"title", {{"text", "Im s (rad/s)"}}}}}};
  return fig;
}

}  // namespace

void PogoFigureOptions::validate() const {
  for (const int n : {response_points, map_points_re, map_points_im}) {
    if (n < kMinGridPoints || n > kMaxGridPoints) {
      throw InputError(fmt::format("report grid: expected {} to {} points, found {}",
                                   kMinGridPoints, kMaxGridPoints, n));
    }
  }
}

std::vector<Figure> pogoFigures(const pogo::CoupledProblem& problem, const pogo::PogoResult& result,
                                const PogoFigureOptions& options) {
  options.validate();
  std::vector<Figure> figures = impedanceFigures(problem, result, options);
  if (result.exact) figures.push_back(determinantMap(problem, result, options));
  if (!result.roots.empty()) figures.push_back(rootMap(result));
  return figures;
}

}  // namespace lvstab::view
