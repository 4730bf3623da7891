// The dispersion of a report (uncertainty/dispersion.h): the probability of a growing root
// with its 95 % Clopper–Pearson interval as text, the damping percentiles per nominal band
// root as a table, and histograms of the damping ratio of each nominal band root (matched in
// each sample by nearest frequency) and of the least damping ratio of each sample.
#pragma once

#include <vector>

#include "lvstab/pogo/root.h"
#include "lvstab/uncertainty/dispersion.h"
#include "lvstab/view/report.h"

namespace lvstab::view {

/// Histogram bins: ceil(2 cbrt(n)) (Rice's rule) within these limits.
inline constexpr int kMinHistogramBins = 5;
inline constexpr int kMaxHistogramBins = 40;

/// Equal-width bins over [min, max] of the finite values; the last bin holds max.
struct Histogram {
  std::vector<double> edges;  ///< bins + 1
  std::vector<long> counts;   ///< bins; they sum to the number of finite values
};
Histogram histogram(const std::vector<double>& values);

/// The samples' counts: all, failed (not analysed), growing among the analysed.
struct DispersionCounts {
  long samples = 0, failed = 0, growing = 0;
  [[nodiscard]] long analysed() const { return samples - failed; }
};
DispersionCounts countSamples(const std::vector<uncertainty::SampleResult>& samples);

/// "P(growing root) = p  95% Clopper-Pearson [lo, hi]  (k of n)" (as `lvstab dispersion`
/// prints it), or a sentence saying that no sample was analysed.
std::string probabilityText(const DispersionCounts& counts);

/// The section: text (counts, the probability), the table of percentiles, the histograms
/// ("dispersion-damping-K" for nominal band root K from 1, "dispersion-min-damping"), and
/// when the samples have margins (DispersionOptions::margins band) "dispersion-gain-margin-K"
/// (log10 g* of the samples where it was found; only for roots with at least one) with the
/// count of each outcome in the text.
Section dispersionSection(const std::vector<pogo::Root>& nominal_band_roots,
                          const std::vector<uncertainty::SampleResult>& samples,
                          const uncertainty::DispersionOptions& options);

}  // namespace lvstab::view
