#include "gdrag/imu/sample_clock.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/signal.hpp"

namespace gdrag::imu {
namespace {

// Samples on each side of a point when looking for a step in the stamp offsets: long enough to
// average the logger tick and packet batching out, short against a record.
constexpr std::size_t kGapWindow = 32;
// A gap's step must also exceed this many robust spreads of all the steps (assumed).
constexpr double kGapSpreads = 10.0;

double median_of(std::vector<double> values) {
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The least-squares line through (index, stamp) and every stamp's offset from it.
struct ClockFit {
  SampleClock clock;
  std::vector<double> offsets;  // s, stamp − clock
};

ClockFit fit_clock(const MetaWearRecord& record) {
  const std::vector<double>& stamps_ms = record.epoch_ms;
  const std::size_t n = stamps_ms.size();
  const std::string source = record.source.string();
  for (std::size_t i = 1; i < n; ++i)
    if (stamps_ms[i] < stamps_ms[i - 1])
      fail("{}: line {}: the time stamp {} ms goes back from {} ms", source, record.lines[i],
           stamps_ms[i], stamps_ms[i - 1]);
  if (!(stamps_ms.back() > stamps_ms.front()))
    fail("{}: all {} samples carry the same time stamp; cannot measure the rate", source, n);

  // Least squares in stamps relative to the first, in seconds (keeps the sums well conditioned).
  std::vector<double> stamps(n);
  for (std::size_t i = 0; i < n; ++i) stamps[i] = (stamps_ms[i] - stamps_ms.front()) / 1000.0;
  const double mean_index = 0.5 * static_cast<double>(n - 1);
  const double mean_stamp = mean_and_spread(stamps, 0, n).mean;
  double covariance = 0.0, index_variance = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double di = static_cast<double>(i) - mean_index;
    covariance += di * (stamps[i] - mean_stamp);
    index_variance += di * di;
  }
  const double period = covariance / index_variance;
  if (!(period > 0.0)) fail("{}: the time stamps do not advance with the samples", source);

  ClockFit fit;
  fit.clock.rate = 1.0 / period;
  const double start = mean_stamp - period * mean_index;
  fit.clock.start_epoch = stamps_ms.front() / 1000.0 + start;
  fit.offsets.resize(n);
  for (std::size_t i = 0; i < n; ++i) fit.offsets[i] = stamps[i] - (start + period * i);
  for (std::size_t i = 1, run = 1; i < n; ++i) {
    run = stamps_ms[i] == stamps_ms[i - 1] ? run + 1 : 1;
    fit.clock.samples_per_stamp = std::max(fit.clock.samples_per_stamp, run);
  }
  return fit;
}

struct Gap {
  std::size_t index = 0;    // the first sample after the gap
  double seconds = 0.0;     // how far the stamps jump ahead of the sample count
  std::size_t missing = 0;  // samples missing
};

// The first gap: a step in the offsets' running median that stands out of their noise, placed
// at the largest stamp increment near it.
std::optional<Gap> find_gap(const MetaWearRecord& record, const ClockFit& fit,
                            const ClockOptions& options) {
  const std::vector<double>& offsets = fit.offsets;
  const std::size_t n = offsets.size();
  if (n < 2 * kGapWindow) return std::nullopt;
  const auto median_over = [&](std::size_t from, std::size_t to) {
    return median_of(std::vector<double>(offsets.begin() + static_cast<std::ptrdiff_t>(from),
                                         offsets.begin() + static_cast<std::ptrdiff_t>(to)));
  };
  std::vector<double> steps, sizes;
  for (std::size_t i = kGapWindow; i + kGapWindow <= n; ++i) {
    steps.push_back(median_over(i, i + kGapWindow) - median_over(i - kGapWindow, i));
    sizes.push_back(std::abs(steps.back()));
  }
  // Jittery stamps (streamed packets) make the steps noisy: a gap must stand out of that.
  const double threshold = std::max(options.gap_threshold, kGapSpreads * 1.4826 * median_of(sizes));
  std::size_t k = 0;
  while (k < steps.size() && !(steps[k] > threshold)) ++k;
  if (k == steps.size()) return std::nullopt;
  // The steps stay above the threshold while the windows straddle the gap; the largest is its
  // size, the largest stamp increment among those samples its place.
  Gap gap;
  std::size_t end = k;
  while (end < steps.size() && steps[end] > threshold) ++end;
  gap.seconds = *std::max_element(steps.begin() + static_cast<std::ptrdiff_t>(k),
                                  steps.begin() + static_cast<std::ptrdiff_t>(end));
  double largest = -INFINITY;
  for (std::size_t i = std::max<std::size_t>(k, 1); i < std::min(n, end + 2 * kGapWindow); ++i) {
    const double increment = record.epoch_ms[i] - record.epoch_ms[i - 1];
    if (increment > largest) {
      largest = increment;
      gap.index = i;
    }
  }
  gap.missing = static_cast<std::size_t>(std::max(1.0, std::round(gap.seconds * fit.clock.rate)));
  return gap;
}

}  // namespace

SampleClock rebuild_clock(const MetaWearRecord& record, const ClockOptions& options) {
  const ClockFit fit = fit_clock(record);
  const std::string source = record.source.string();
  SampleClock clock = fit.clock;
  if (const auto gap = find_gap(record, fit, options))
    fail(
        "{}: a gap in the samples at line {}: the time stamps jump {:.1f} ms ahead of the sample "
        "count (about {} samples missing at {:.0f} Hz); gdrag does not integrate across missing "
        "samples unless told to bridge them (--fill-gaps SECONDS)",
        source, record.lines[gap->index], 1000.0 * gap->seconds, gap->missing, clock.rate);
  // Samples stamped together stray from the clock by up to the run's length.
  const double tolerance =
      options.stamp_tolerance + static_cast<double>(clock.samples_per_stamp - 1) / clock.rate;
  for (std::size_t i = 0; i < fit.offsets.size(); ++i) {
    clock.largest_stamp_offset = std::max(clock.largest_stamp_offset, std::abs(fit.offsets[i]));
    if (std::abs(fit.offsets[i]) > tolerance)
      fail(
          "{}: line {}: the time stamp is {:.1f} ms off the clock rebuilt from the sample count "
          "(tolerance {:.1f} ms): samples missing, or stamps from another clock",
          source, record.lines[i], 1000.0 * fit.offsets[i], 1000.0 * tolerance);
  }
  return clock;
}

std::size_t bridge_gaps(MetaWearRecord& record, const ClockOptions& options) {
  if (record.bridged.size() != record.values.size())
    record.bridged.assign(record.values.size(), false);
  std::size_t bridged = 0;
  // Each pass bridges the first gap and refits; a record has fewer gaps than samples.
  for (std::size_t pass = 0; pass < record.values.size(); ++pass) {
    const ClockFit fit = fit_clock(record);
    const auto gap = find_gap(record, fit, options);
    if (!gap) return bridged;
    const double rate = fit.clock.rate;
    if (gap->seconds > options.fill_gaps)
      fail(
          "{}: a gap in the samples at line {}: {:.1f} ms (about {} samples at {:.0f} Hz), longer "
          "than --fill-gaps allows ({:.1f} ms)",
          record.source.string(), record.lines[gap->index], 1000.0 * gap->seconds, gap->missing,
          rate, 1000.0 * options.fill_gaps);
    // Values are interpolated; stamps continue the pattern before the gap (P samples per stamp
    // at the fitted period) so that the next search sees no step where the gap was.
    const std::size_t after = gap->index;
    const std::size_t m = gap->missing;
    const std::size_t per_stamp = fit.clock.samples_per_stamp;
    const Vec3 value_before = record.values[after - 1], value_after = record.values[after];
    const auto at = static_cast<std::ptrdiff_t>(after);
    record.epoch_ms.insert(record.epoch_ms.begin() + at, m, 0.0);
    record.values.insert(record.values.begin() + at, m, Vec3::Zero());
    record.lines.insert(record.lines.begin() + at, m, record.lines[after]);
    record.bridged.insert(record.bridged.begin() + at, m, true);
    const double stamp_after = record.epoch_ms[after + m];
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t q = after + j;
      const std::size_t back = std::min(per_stamp, q);
      record.epoch_ms[q] = std::min(
          stamp_after, record.epoch_ms[q - back] + 1000.0 * static_cast<double>(back) / rate);
      const double s = static_cast<double>(j + 1) / static_cast<double>(m + 1);
      record.values[q] = value_before + s * (value_after - value_before);
    }
    ++bridged;
  }
  return bridged;
}

}  // namespace gdrag::imu
