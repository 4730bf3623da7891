// lvstab pogo — the POGO analysis along the flight: the exact method at every time of a sweep,
// with the coupled modes tracked from time to time.
//
// At each time t_k the problem of that time is analysed as pogo::analyze does (the fit of
// R(s)/s, the fast eigenvalues, Newton on the exact det T, the argument-principle count in
// the band region, the margins), but warm-started from t_{k-1}: the fit's order search starts
// from the poles fitted at t_{k-1} (it then needs one or two relocations), and the roots of
// t_{k-1} are the first starts of the search when the count finds roots missing. The roots are
// therefore those of a one-time analysis of the problem at t_k.
//
// Tracking. Every complex root (Im s > 0, not the rigid-body motion) of t_k is matched with a
// tracked mode of t_{k-1} by continuation in time: the mode's root is predicted by linear
// extrapolation from its last two times, and a pair (mode, root) is accepted in increasing
// order of  |s - s_pred| / |s_pred| + (1 - MAC)  where MAC = |x_a^H M x_b|^2 /
// ((x_a^H M x_a)(x_b^H M x_b)) compares the null vectors of T (structural DOFs) at the two
// times, only when MAC >= min_mac and the distance <= max_relative_jump. Not by sorting on
// frequency: when a feed mode crosses a structural mode, each keeps its root. A root left over
// starts a new mode; a mode left over ends. The names (continuation to zero coupling,
// margins.h) are computed once per mode, when it first appears in the band, and travel along.
//
// Per mode: frequency and damping against time, the minimum damping and when, the first time
// it grows. Coalescence: a feed mode (feed origin) within coalescence_share of the frequency
// of a structure mode, both uncoupled (each named mode's origin followed in time among the
// uncoupled modes of its kind); an event is the run of consecutive times where it holds,
// reported with the time of the closest approach and the coupled roots' separation there.
//
//   pogo::SweepOptions so;
//   so.times_s = pogo::sweepTimes(0.0, 1.0, 150.0);
//   const pogo::SweepResult r = pogo::sweep(
//       [&](double t) { return pogo::coupledProblem(schedule.at(t)); }, options, so);
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/coupled_problem.h"

namespace lvstab::pogo {

/// The coupled problem at a flight time (s).
using ProblemAtTime = std::function<CoupledProblem(double time_s)>;

/// T0, T0 + DT, ..., up to T1 (T1 included when it falls on the grid within 1e-9 DT).
/// Throws InputError unless T0, DT, T1 are finite, DT > 0, T1 >= T0 and the count is at most
/// kMaxSweepTimes.
std::vector<double> sweepTimes(double t0_s, double dt_s, double t1_s);
inline constexpr int kMaxSweepTimes = 100000;

struct SweepOptions {
  std::vector<double> times_s;               ///< strictly increasing, at least one
  bool warm_start = true;                    ///< reuse the previous fitted poles and roots
  MarginScope margins = MarginScope::kBand;  ///< margins at every time (PogoOptions::margins)
  double min_mac = 0.5;                      ///< tracking: least eigenvector correlation accepted
  double max_relative_jump = 0.3;            ///< tracking: largest |s - s_pred| / |s_pred| accepted
  double coalescence_share = 0.05;           ///< |f_feed - f_structure| <= this x f_structure
  /// R(s) is the same function at every time (the caller knows it: no field of the
  /// propulsion or pogo section is scheduled). Then a time after one whose count was complete
  /// continues from it: the fast method is not run again (FastOptions::continued: the fit of
  /// the first time, Newton from the previous time's roots), the completeness count decides,
  /// and a time whose count does not match is analysed afresh. With a moving R the previous
  /// fit's poles would be stale and the count could miss a feed pole and its root together.
  bool constant_impedance = false;
  /// Called after each time: (times done, times in all, the time).
  std::function<void(int, int, double)> progress;
  /// Throws InputError naming the option.
  void validate() const;
};

/// One tracked mode at one time.
struct TrackPoint {
  int step = 0;                ///< index into SweepResult::steps
  std::size_t root_index = 0;  ///< index into that step's result.roots
  double time_s = 0.0;
  Root root;
  std::optional<RootMargins> margins;
  /// MAC of its null vector with the mode's previous point (1 at its first point).
  double mac_with_previous = 1.0;
  /// The mode's uncoupled root at this time (g -> 0: a damped mode of the structure alone or
  /// a pole of R), followed in time from the mode's origin by nearest neighbour among that
  /// time's uncoupled modes of the same kind; nullopt before the mode is named.
  std::optional<Complex> uncoupled_s;
};

struct TrackedMode {
  int id = 0;        ///< 1, 2, ... in order of appearance
  std::string name;  ///< the root's origin (Root::origin) when first named; "" if never
  bool feed_origin = false;
  Complex origin_s{0.0, 0.0};
  std::vector<TrackPoint> points;  ///< consecutive times
  double min_damping_ratio = 0.0;
  double min_damping_time_s = 0.0;
  std::optional<double> first_growth_time_s;  ///< first time with Re s > 0
  double min_mac = 1.0;                       ///< least mac_with_previous along the track
  [[nodiscard]] bool named() const { return !name.empty(); }
};

/// A feed mode within coalescence_share of a structural mode, on their uncoupled frequencies
/// (TrackPoint::uncoupled_s: the modes of the structure alone and of the feed system alone,
/// as the issue words it); the coupled roots may stay farther apart (they veer).
struct Coalescence {
  int feed_mode = 0, structure_mode = 0;  ///< TrackedMode ids
  double start_time_s = 0.0, end_time_s = 0.0;
  double closest_time_s = 0.0;  ///< time of the smallest uncoupled frequency separation
  double closest_share = 0.0;   ///< |f_feed - f_structure| / f_structure there (uncoupled)
  double frequency_hz = 0.0;    ///< the structure mode's uncoupled frequency there
  double coupled_share = 0.0;   ///< the coupled roots' separation at the closest time
};

struct SweepStep {
  double time_s = 0.0;
  PogoResult result;              ///< as pogo::analyze (names: those of the tracked modes)
  std::vector<int> mode_of_root;  ///< per root of result.roots: tracked mode id, 0: none
  int fit_iterations = 0;         ///< pole relocations of the fit at this time
  double seconds = 0.0;
};

struct SweepResult {
  std::vector<SweepStep> steps;
  std::vector<TrackedMode> modes;
  std::vector<Coalescence> coalescences;
  std::optional<double> first_growth_time_s;  ///< first time any root grows
  /// The worst status over the times (kOk < kNotConverged < kIncomplete < kFailed), and the
  /// first time it occurred.
  PogoStatus status = PogoStatus::kOk;
  std::optional<double> status_time_s;
  int total_fit_iterations = 0;
  /// Times continued from the previous one (SweepOptions::constant_impedance), and of those
  /// the times whose count did not match and were analysed afresh.
  int continued_steps = 0;
  int continuation_fallbacks = 0;
  double seconds = 0.0;

  [[nodiscard]] double meanFitIterations() const;
  [[nodiscard]] const TrackedMode* mode(int id) const;
  [[nodiscard]] std::string briefReport() const;
};

/// The sweep (options validated first). `problem_at` is called once per time.
SweepResult sweep(const ProblemAtTime& problem_at, const PogoOptions& options,
                  const SweepOptions& sweep_options);

}  // namespace lvstab::pogo
