// lvstab dispersion MODEL --samples N — probability of POGO from the model's dispersions,
// on oneTBB threads and (built with LVSTAB_MPI, run under mpirun) across MPI ranks.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#ifdef LVSTAB_HAVE_MPI
#include <mpi.h>
#endif

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/io/atomic_file.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/report/dispersion_json.h"
#include "lvstab/report/json.h"
#include "lvstab/uncertainty/dispersion.h"

namespace {

namespace u = lvstab::uncertainty;

struct Args {
  std::string model, dispersions, csv, json, worst_dir;
  long samples = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  bool lhs = false;
  int worst = 0;
  bool fail_on_unstable = false;
  /// Requirement on P(growing): the 95 % Clopper-Pearson upper bound must not exceed it
  /// (nullopt: no sample may grow).
  std::optional<double> max_probability;
  std::optional<double> time_s;  ///< flight time of the flight loop
  std::string plane;
};

/// The verdict of a dispersion: unstable when a sample grows (or, with --max-probability P,
/// when the 95 % upper bound of P(growing) exceeds P). With --fail-on-unstable a failed sample
/// counts as growing: what was not analysed is not cleared.
lvstab::cli::CommandResult dispersionOutcome(const Args& a, long growing, long failed) {
  const long counted = growing + (a.fail_on_unstable ? failed : 0);
  std::string reason;
  if (a.max_probability) {
    const u::Interval ci = u::clopperPearson(counted, a.samples);
    if (ci.upper > *a.max_probability) {
      reason = fmt::format(
          "P(growing) 95% upper bound {:.5f} exceeds --max-probability {} ({} growing{} of {})",
          ci.upper, *a.max_probability, growing,
          failed > 0 ? fmt::format(" + {} failed", failed) : "", a.samples);
    }
  } else if (counted > 0) {
    reason = fmt::format("{} of {} samples grow{}", growing, a.samples,
                         failed > 0 ? fmt::format(" ({} failed, counted as growing)", failed) : "");
  }
  lvstab::Status status;
  if (failed > 0) {
    status = {
        lvstab::StatusCode::kWarning, "failed samples",
        fmt::format("{} of {} samples could not be analysed (see the CSV)", failed, a.samples)};
  }
  lvstab::cli::CommandResult result = lvstab::cli::finished(
      status, reason.empty() ? lvstab::cli::Verdict::kStable : lvstab::cli::Verdict::kUnstable,
      reason);
  result.gate_on_verdict = a.fail_on_unstable;
  return result;
}

/// Which ranks this process is (1 process without MPI or outside mpirun).
struct Ranks {
  int rank = 0, size = 1;
};

[[maybe_unused]] bool underMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
}

/// Fixed-width packing of a sample (for MPI_Gatherv): status, growing, min damping, values,
/// frequencies, damping ratios.
[[maybe_unused]] std::vector<double> pack(const std::vector<u::SampleResult>& rs) {
  std::vector<double> out;
  for (const u::SampleResult& r : rs) {
    out.push_back(r.status == u::SampleStatus::kOk ? 0.0 : 1.0);
    out.push_back(r.growing ? 1.0 : 0.0);
    out.push_back(r.min_damping_ratio);
    out.insert(out.end(), r.values.begin(), r.values.end());
    out.insert(out.end(), r.frequency_hz.begin(), r.frequency_hz.end());
    out.insert(out.end(), r.damping_ratio.begin(), r.damping_ratio.end());
    out.push_back(r.flight_unstable ? 1.0 : 0.0);
    out.insert(out.end(), r.flight_margins.begin(), r.flight_margins.end());
  }
  return out;
}

std::vector<u::SampleResult> runAll(const Args& a, const u::ModelDocument& doc,
                                    const u::Sampler& sampler,
                                    const u::NominalAnalysis& nominal_analysis,
                                    std::size_t flight_margins, const Ranks& ranks) {
  const long begin = a.samples * ranks.rank / ranks.size;
  const long end = a.samples * (ranks.rank + 1) / ranks.size;
  std::vector<u::SampleResult> mine =
      u::runSamples(doc, sampler, nominal_analysis, begin, end, a.threads);
  if (ranks.size == 1) return mine;
  const std::vector<lvstab::pogo::Root>& nominal = nominal_analysis.band_roots;
#ifdef LVSTAB_HAVE_MPI
  const std::size_t width = 4 + sampler.spec().entries.size() + 2 * nominal.size() + flight_margins;
  const std::vector<double> local = pack(mine);
  std::vector<int> counts(static_cast<std::size_t>(ranks.size)), offsets(counts.size());
  for (int r = 0; r < ranks.size; ++r) {
    const long b = a.samples * r / ranks.size, e = a.samples * (r + 1) / ranks.size;
    counts[static_cast<std::size_t>(r)] = static_cast<int>((e - b) * static_cast<long>(width));
    offsets[static_cast<std::size_t>(r)] = static_cast<int>(b * static_cast<long>(width));
  }
  std::vector<double> all(static_cast<std::size_t>(a.samples) * width);
  MPI_Gatherv(local.data(), static_cast<int>(local.size()), MPI_DOUBLE, all.data(), counts.data(),
              offsets.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (ranks.rank != 0) return {};
  std::vector<u::SampleResult> out(static_cast<std::size_t>(a.samples));
  const std::size_t nv = sampler.spec().entries.size(), nr = nominal.size();
  for (long i = 0; i < a.samples; ++i) {
    const double* p = all.data() + static_cast<std::size_t>(i) * width;
    u::SampleResult& r = out[static_cast<std::size_t>(i)];
    r.index = i;
    r.status = p[0] == 0.0 ? u::SampleStatus::kOk : u::SampleStatus::kFailed;
    r.growing = p[1] != 0.0;
    r.min_damping_ratio = p[2];
    r.values.assign(p + 3, p + 3 + nv);
    r.frequency_hz.assign(p + 3 + nv, p + 3 + nv + nr);
    r.damping_ratio.assign(p + 3 + nv + nr, p + 3 + nv + 2 * nr);
    r.flight_unstable = p[3 + nv + 2 * nr] != 0.0;
    r.flight_margins.assign(p + 4 + nv + 2 * nr, p + 4 + nv + 2 * nr + flight_margins);
    // The message of a failed sample: the sample is deterministic, re-run it here.
    if (r.status == u::SampleStatus::kFailed)
      r.message = u::runSample(doc, sampler, i, nominal_analysis).message;
  }
  return out;
#else
  return mine;
#endif
}

void printFlightMargins(const u::DispersionSummary& summary) {
  if (summary.flight_margins.empty()) return;
  fmt::print("flight loop: {} of {} analysed samples unstable; margins:\n", summary.flight_unstable,
             summary.analysed());
  fmt::print("  {:<36} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}\n", "margin", "nominal", "min",
             "p5", "p50", "p95", "max");
  for (const u::MarginSummary& m : summary.flight_margins) {
    std::string line = fmt::format("  {:<36} {:>10.4f}", m.name, m.nominal);
    for (double v : m.percentiles) line += fmt::format(" {:>10.4f}", v);
    fmt::print("{}\n", line);
  }
}

lvstab::cli::CommandResult report(const Args& a, const u::ModelDocument& doc,
                                  const u::DispersionSpec& spec,
                                  const std::vector<lvstab::pogo::Root>& nominal,
                                  const std::vector<u::NamedMarginValue>& nominal_flight,
                                  const u::DispersionOptions& options,
                                  const std::vector<u::SampleResult>& rs) {
  const u::DispersionSummary summary = u::summarize(rs, nominal, options, nominal_flight);
  fmt::print("{} samples ({}), seed {}: {} analysed, {} failed (counted, see the CSV)\n", a.samples,
             a.lhs ? "Latin hypercube" : "Monte Carlo", a.seed, summary.analysed(), summary.failed);
  if (summary.probability_growing) {
    fmt::print("P(growing root) = {:.5f}  95% Clopper-Pearson [{:.5f}, {:.5f}]  ({} of {})\n",
               *summary.probability_growing, summary.clopper_pearson_95.lower,
               summary.clopper_pearson_95.upper, summary.growing, summary.analysed());
  }
  fmt::print("damping ratio of each nominal band root (matched by nearest frequency):\n");
  fmt::print("  {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}\n", "f0 [Hz]", "zeta0", "min",
             "p5", "p50", "p95", "max");
  for (const u::TrackedRootSummary& root : summary.roots) {
    std::string line =
        fmt::format("  {:>10.3f} {:>10.5f}", root.nominal_frequency_hz, root.nominal_damping_ratio);
    for (double v : root.damping_percentiles) line += fmt::format(" {:>10.5f}", v);
    fmt::print("{}\n", line);
  }
  printFlightMargins(summary);
  if (!a.csv.empty()) {
    std::vector<std::string> names;
    for (const u::NamedMarginValue& m : nominal_flight) names.push_back(m.name);
    lvstab::io::writeFileAtomically(a.csv, lvstab::report::dispersionCsv(spec, nominal, rs, names));
  }
  std::vector<lvstab::report::WorstSampleFile> worst;
  if (a.worst > 0) {
    std::filesystem::create_directories(a.worst_dir);
    for (std::size_t i : u::worstSamples(rs, static_cast<std::size_t>(a.worst))) {
      const u::SampleResult& r = rs[i];
      std::vector<u::Assignment> as;
      for (std::size_t e = 0; e < spec.entries.size(); ++e) {
        as.push_back({spec.entries[e].path, r.values[e]});
      }
      const std::size_t w = worst.size() + 1;
      const std::string file =
          (std::filesystem::path(a.worst_dir) / fmt::format("worst_{}_sample_{}.yaml", w, r.index))
              .string();
      lvstab::io::writeFileAtomically(
          file, fmt::format("# {} sample {} (seed {}): least damping ratio {}\n", a.model, r.index,
                            a.seed, r.min_damping_ratio) +
                    doc.textWith(as));
      worst.push_back({r.index, file, r.min_damping_ratio});
      fmt::print("worst {}: sample {} (least damping ratio {:.5f}) -> {}\n", w, r.index,
                 r.min_damping_ratio, file);
    }
  }
  if (!a.json.empty()) {
    lvstab::io::writeFileAtomically(
        a.json, lvstab::report::jsonText(lvstab::report::dispersionJson(summary, worst)) + "\n");
  }
  return dispersionOutcome(a, summary.growing, summary.failed);
}

lvstab::cli::CommandResult run(const Args& a) {
  Ranks ranks;
#ifdef LVSTAB_HAVE_MPI
  const bool mpi = underMpirun();
  if (mpi) {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &ranks.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks.size);
  }
  struct Finalize {
    bool on;
    ~Finalize() {
      if (on) MPI_Finalize();
    }
  } finalize{mpi};
#endif
  if (a.worst > 0 && a.worst_dir.empty()) {
    throw lvstab::InputError("--worst: expected --worst-dir DIR as well, found none");
  }
  const u::ModelDocument doc = u::ModelDocument::load(a.model);
  std::string text = doc.dispersionsText();
  std::string where = a.model;
  if (!a.dispersions.empty()) {
    std::ifstream in(a.dispersions);
    if (!in) throw lvstab::InputError(fmt::format("{}: cannot read the file", a.dispersions));
    std::ostringstream b;
    b << in.rdbuf();
    text = b.str();
    where = a.dispersions;
  }
  if (text.empty()) {
    throw lvstab::InputError(
        fmt::format("{}: dispersions: expected a section (or "
                    "--dispersions FILE), found none",
                    a.model));
  }
  const u::DispersionSpec spec = u::parseDispersions(text, where, doc);
  u::DispersionOptions options;
  options.samples = a.samples;
  options.seed = a.seed;
  options.latin_hypercube = a.lhs;
  options.threads = a.threads;
  options.flight_time_s = a.time_s;
  options.flight_plane = a.plane;
  const u::Sampler sampler(spec, options);
  const lvstab::model::Vehicle vehicle = doc.vehicleWith({});
  if (!(vehicle.structure && vehicle.propulsion) && !vehicle.flight) {
    throw lvstab::InputError(fmt::format(
        "{}: expected structure and propulsion sections (POGO) or a flight section, found "
        "neither",
        a.model));
  }
  const u::NominalAnalysis nominal = u::nominalAnalysis(doc, options);
  const std::vector<u::SampleResult> rs =
      runAll(a, doc, sampler, nominal, nominal.flight_margins.size(), ranks);
  if (ranks.rank != 0) return lvstab::cli::done();
  return report(a, doc, spec, nominal.band_roots, nominal.flight_margins, options, rs);
}

const bool kRegistered = lvstab::cli::registerCommand(
    {"dispersion", 46, [](CLI::App& app) -> lvstab::cli::CommandRunner {
       CLI::App* command = app.add_subcommand(
           "dispersion",
           "Monte Carlo / Latin hypercube dispersion of the exact POGO analysis: probability of "
           "a growing root (Clopper-Pearson), damping percentiles, worst samples (threads; MPI "
           "under mpirun)");
       auto a = std::make_shared<Args>();
       lvstab::cli::addModelArgument(*command, a->model);
       command->add_option("--samples", a->samples, "number of samples")->required();
       command->add_option("--seed", a->seed, "seed of the per-sample random streams");
       command->add_option("--threads", a->threads, "threads per process (0: all cores)");
       command->add_flag("--lhs", a->lhs, "Latin hypercube instead of plain Monte Carlo");
       command
           ->add_option("--dispersions", a->dispersions,
                        "file with the dispersions: section (default: the model's)")
           ->check(CLI::ExistingFile);
       command->add_option("--csv", a->csv, "write every sample as CSV");
       command->add_option("--json", a->json, "write the summary as JSON");
       command->add_option("--worst", a->worst, "write the K least-damped samples as models");
       command->add_option("--worst-dir", a->worst_dir, "directory of the --worst models");
       command
           ->add_option("--max-probability", a->max_probability,
                        "requirement: the 95% upper bound of P(growing) must not exceed this "
                        "(default: no sample may grow); judged with --fail-on-unstable")
           ->check(CLI::Range(0.0, 1.0));
       command->add_option("--time", a->time_s,
                           "flight time (s) of the flight loop (models with a flight section)");
       command->add_option("--plane", a->plane, "flight plane: pitch or yaw (default: the first)");
       lvstab::cli::addFailOnUnstable(*command, a->fail_on_unstable);
       return [a]() { return run(*a); };
     }});

}  // namespace
