// lvstab — lumped line against the distributed line: own modes, segments: auto.
#include "lvstab/propulsion/lumping.h"

#include <algorithm>
#include <cmath>

#include "lvstab/core/numeric.h"

namespace lvstab::propulsion {

namespace {

constexpr int kMaxAutoSegments = 10000;      // the reader's cap on `segments`
constexpr int kGridPointsPerMode = 64;       // sign-change scan of T11, T22
constexpr int kBisectionSteps = 60;          // to round-off in omega
constexpr double kScanBeyondLastMode = 1.5;  // scan up to 1.5 x the highest mode compared

// T11 and T22 of n lossless L- or pi-sections at s = j omega (both real).
void diagonal(double l_seg, double c_seg, int n, LineSection section, double omega, double& t11,
              double& t22) {
  const Complex s(0.0, omega);
  const Complex z = s * l_seg;
  const Complex y = s * c_seg;
  Matrix2cd seg;
  if (section == LineSection::kPi) {
    seg << 1.0 + 0.5 * y * z, -z, -y * (1.0 + 0.25 * y * z), 1.0 + 0.5 * y * z;
  } else {
    seg << 1.0, -z, -y, 1.0 + y * z;
  }
  Matrix2cd t = Matrix2cd::Identity();
  Matrix2cd m = seg;
  for (int k = n; k > 0; k >>= 1) {
    if (k & 1) t = (t * m).eval();
    if (k > 1) m = (m * m).eval();
  }
  t11 = t(0, 0).real();
  t22 = t(1, 1).real();
}

// The first `count` zeros (rad/s) of T11 or T22 (which = 0, 1) below omega_top.
std::vector<double> zeros(double l_seg, double c_seg, int n, LineSection section, int which,
                          int count, double omega_top) {
  const auto f = [&](double w) {
    double t11 = 0.0, t22 = 0.0;
    diagonal(l_seg, c_seg, n, section, w, t11, t22);
    return which == 0 ? t11 : t22;
  };
  std::vector<double> out;
  const int points = kGridPointsPerMode * (count + 1);
  double w0 = 0.0, f0 = f(0.0);
  for (int i = 1; i <= points && static_cast<int>(out.size()) < count; ++i) {
    const double w1 = omega_top * i / points;
    const double f1 = f(w1);
    if ((f0 < 0.0) != (f1 < 0.0)) {
      double lo = w0, hi = w1, flo = f0;
      for (int it = 0; it < kBisectionSteps; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double fm = f(mid);
        if ((fm < 0.0) == (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      out.push_back(0.5 * (lo + hi));
    }
    w0 = w1;
    f0 = f1;
  }
  return out;
}

}  // namespace

double lumpedModeDifference(const LineElement& line, int segments, double density, double fmax_hz,
                            int* modes_in_band) {
  const double quarter_hz = line.wave_speed / (4.0 * line.length);
  const int count = static_cast<int>(std::floor((fmax_hz / quarter_hz + 1.0) / 2.0));
  if (modes_in_band) *modes_in_band = count;
  if (count <= 0) return 0.0;
  const double l_seg = density * (line.length / segments) / line.area;
  const double c_seg =
      line.area * (line.length / segments) / (density * line.wave_speed * line.wave_speed);
  const double top = kScanBeyondLastMode * kTwoPi * (2 * count - 1) * quarter_hz;
  double worst = 0.0;
  for (int which = 0; which < 2; ++which) {
    const std::vector<double> found =
        zeros(l_seg, c_seg, segments, line.section, which, count, top);
    for (int k = 0; k < count; ++k) {
      const double exact = kTwoPi * (2 * k + 1) * quarter_hz;
      // A mode the lumped line does not have (too few segments) is a total miss.
      const double d = k < static_cast<int>(found.size()) ? std::abs(found[k] / exact - 1.0) : 1.0;
      worst = std::max(worst, d);
    }
  }
  return worst;
}

int requiredSegments(const LineElement& line, double density, double fmax_hz, double tolerance) {
  const auto meets = [&](int n) {
    return lumpedModeDifference(line, n, density, fmax_hz) <= tolerance;
  };
  if (meets(1)) return 1;
  int hi = 2;
  while (!meets(hi)) {
    if (hi >= kMaxAutoSegments) return kMaxAutoSegments;
    hi = std::min(2 * hi, kMaxAutoSegments);
  }
  int lo = hi / 2;  // fails
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (meets(mid) ? hi : lo) = mid;
  }
  return hi;
}

namespace {

// The lines of one chain; `path` names the chain's feedline ("feedline", "systems[0].feedline").
void checkChain(const std::vector<Element>& chain, double density, double fmax_hz,
                const std::string& path, std::vector<LumpingCheck>& out) {
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const auto* line = std::get_if<LineElement>(&chain[i]);
    if (line == nullptr) continue;
    LumpingCheck c;
    c.index = i;
    c.element = path + "[" + std::to_string(i) + "]";
    c.segments = line->segments;
    c.segments_per_wavelength = line->segments * line->wave_speed / (line->length * fmax_hz);
    c.worst_difference =
        lumpedModeDifference(*line, line->segments, density, fmax_hz, &c.modes_in_band);
    c.required_segments = c.ok() ? line->segments : requiredSegments(*line, density, fmax_hz);
    out.push_back(c);
  }
}

// The model-file path of each segment's feedline: the trunk "systems[i].feedline"; a child
// b of a segment with n elements "<parent>[n].branches[b].feedline" (its explicit junction
// is the parent feedline's last entry).
std::vector<std::string> segmentPaths(const SystemDescription& system, std::size_t index) {
  std::vector<std::string> paths(system.segments.size());
  std::vector<int> children(system.segments.size(), 0);
  for (std::size_t k = 0; k < system.segments.size(); ++k) {
    const Segment& seg = system.segments[k];
    if (seg.parent < 0) {
      paths[k] = "systems[" + std::to_string(index) + "].feedline";
      continue;
    }
    const auto p = static_cast<std::size_t>(seg.parent);
    paths[k] = paths[p] + "[" + std::to_string(system.segments[p].elements.size()) + "].branches[" +
               std::to_string(children[p]++) + "].feedline";
  }
  return paths;
}

}  // namespace

std::vector<LumpingCheck> checkLumping(const FeedSystem& feed, double fmax_hz) {
  std::vector<LumpingCheck> out;
  checkChain(feed.feedline(), feed.density(), fmax_hz, "feedline", out);
  return out;
}

std::vector<LumpingCheck> checkLumping(const Network& network, double fmax_hz) {
  if (const FeedSystem* single = network.singleSystem()) return checkLumping(*single, fmax_hz);
  std::vector<LumpingCheck> out;
  const std::vector<SystemDescription>& systems = network.description().systems;
  for (std::size_t i = 0; i < systems.size(); ++i) {
    const std::vector<std::string> paths = segmentPaths(systems[i], i);
    for (std::size_t k = 0; k < systems[i].segments.size(); ++k) {
      checkChain(systems[i].segments[k].elements, systems[i].density, fmax_hz, paths[k], out);
    }
  }
  return out;
}

}  // namespace lvstab::propulsion
