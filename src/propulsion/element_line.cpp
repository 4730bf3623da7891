// lvstab — the lumped line (element_line_internal.h).
#include <cmath>

#include <fmt/format.h>

#include "element_line_internal.h"
#include "lvstab/io/document.h"
#include "lvstab/propulsion/lumping.h"

namespace lvstab::propulsion::detail {

namespace {

/// segments: auto resolves every quarter-wave mode of the line below the lumping frequency;
/// beyond this many modes the search (and the lumped model: about 26 segments per mode) would
/// run away, so the reader refuses.
constexpr int kMaxAutoLumpedModes = 100;

void requireFewAutoModes(const LineElement& line, double fmax_hz, const std::string& where) {
  const double quarter_hz = line.wave_speed / (4.0 * line.length);
  const double modes = std::floor((fmax_hz / quarter_hz + 1.0) / 2.0);
  if (modes > kMaxAutoLumpedModes) {
    throw InputError(fmt::format(
        "{}.segments: auto would resolve {:.3g} modes of the line below the lumping frequency "
        "{:.4g} Hz (propulsion.lumping_fmax_hz, else pogo.fmax_hz); at most {} are lumped "
        "automatically. Give a segment count, lower that frequency, or use a distributed_line",
        where, modes, fmax_hz, kMaxAutoLumpedModes));
  }
}

// M^n by repeated squaring (n >= 1).
Matrix2cd power(Matrix2cd m, int n) {
  Matrix2cd result = Matrix2cd::Identity();
  while (n > 0) {
    if (n & 1) result = (result * m).eval();
    n >>= 1;
    if (n > 0) m = (m * m).eval();
  }
  return result;
}

}  // namespace

Coefficients ElementKind<LineElement>::prepare(LineElement& line, const PrepareContext& context,
                                               const std::string& w) {
  requireLineFields(line, w);
  const double rho = context.density;
  if (line.segments == 0) {  // segments: auto
    requirePositive(context.auto_fmax_hz, "propulsion.lumping_fmax_hz");
    requireFewAutoModes(line, context.auto_fmax_hz, w);
    line.segments = requiredSegments(line, rho, context.auto_fmax_hz);
  }
  if (line.segments < 1) {
    throw InputError(
        fmt::format("{}.segments: expected an integer >= 1, found {}", w, line.segments));
  }
  const double n = line.segments;
  const double l = line.length / n;
  Coefficients k;
  k.count = line.segments;
  k.c[0] = line.resistance / n;                                        // R per segment
  k.c[1] = rho * l / line.area;                                        // L per segment
  k.c[2] = line.area * l / (rho * line.wave_speed * line.wave_speed);  // C per segment
  k.c[3] = line.section == LineSection::kPi ? 1.0 : 0.0;
  return k;
}

void ElementKind<LineElement>::timeScales(const LineElement& line, const std::string& w,
                                          std::vector<TimeScale>& out) {
  if (line.length > 0.0 && line.wave_speed > 0.0)
    out.push_back({line.length / line.wave_speed, w + ".length / wave_speed"});
}

Matrix2cd ElementKind<LineElement>::transfer(const SweepElement& e, Complex s) {
  const Complex one(1.0, 0.0);
  const Complex z = e.c[0] + s * e.c[1];
  const Complex y = s * e.c[2];
  const Matrix2cd seg = isPiSection(e) ? makeMatrix(one + 0.5 * y * z, -z,
                                                    -y * (one + 0.25 * y * z), one + 0.5 * y * z)
                                       : makeMatrix(one, -z, -y, one + y * z);
  return e.count == 1 ? seg : power(seg, e.count);
}

// Per segment: the series inertance carries the order-s pressure, the segment's compliance
// grounds it (a pi-section chain: a compliance at the inlet too).
void ElementKind<LineElement>::leadingOrder(LeadingOrderBuilder& b, const LineElement& line,
                                            const DuctMotion& motion) {
  const double l = b.density() * (line.length / line.segments) / line.area;
  if (line.section == LineSection::kPi) b.ground();  // the first half compliance
  for (int k = 0; k < line.segments; ++k) {
    b.seriesInertance(l);
    b.pressureSource(motion.column, motion.inertial_mass);
    b.ground();  // the segment's (outlet) compliance
  }
}

void ElementKind<LineElement>::stateSpace(StateStation& st, const LineElement& line,
                                          const DuctMotion& motion, const std::string& tag) {
  const double rho = st.density;
  const double n = line.segments;
  const double l = rho * (line.length / n) / line.area;
  const double c = line.area * (line.length / n) / (rho * line.wave_speed * line.wave_speed);
  const bool pi = line.section == LineSection::kPi;
  if (pi) st.shuntC(0.5 * c, "at the inlet of " + tag);
  for (int k = 0; k < line.segments; ++k) {
    const std::string seg = line.segments == 1 ? tag : fmt::format("{} segment {}", tag, k + 1);
    st.series(line.resistance / n, l, seg);
    // Inertial pressure of the accelerated duct: + rho (l/n) xddot_node.
    st.p.ud(motion.column) += motion.inertial_mass;
    // pi: the outlet half and the next segment's inlet half, one compliance
    const double outlet_c = pi && k + 1 == line.segments ? 0.5 * c : c;
    st.shuntC(outlet_c, "at the outlet of " + seg);
  }
}

namespace {
constexpr long long kMaxSegments = 10000;
}  // namespace

std::optional<LineElement> ElementKind<LineElement>::read(const io::NodeView& e,
                                                          const ReadContext& /*context*/) {
  LineElement l;
  l.length = e.requiredNumber("length", io::Check::kPositive);
  l.area = e.requiredNumber("area", io::Check::kPositive);
  l.wave_speed = e.requiredNumber("wave_speed", io::Check::kPositive);
  l.resistance = e.numberOr("resistance", 0.0, io::Check::kNonNegative);
  if (e.has("segments") && e.child("segments").isScalar() &&
      e.child("segments").asString() == "auto") {
    l.segments = 0;  // resolved by FeedSystem (lumping_fmax_hz)
  } else {
    l.segments = static_cast<int>(e.integerOr("segments", 1, 1, kMaxSegments));
  }
  l.section = e.choiceOr("section", "L", {"L", "pi"}) == "pi" ? LineSection::kPi : LineSection::kL;
  return l;
}

}  // namespace lvstab::propulsion::detail
