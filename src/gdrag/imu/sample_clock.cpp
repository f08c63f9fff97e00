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

}  // namespace

SampleClock rebuild_clock(const MetaWearRecord& record, const ClockOptions& options) {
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

  SampleClock clock;
  clock.rate = 1.0 / period;
  const double start = mean_stamp - period * mean_index;
  clock.start_epoch = stamps_ms.front() / 1000.0 + start;

  std::vector<double> offsets(n);
  for (std::size_t i = 0; i < n; ++i) offsets[i] = stamps[i] - (start + period * i);
  if (n >= 2 * kGapWindow) {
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
    const double threshold =
        std::max(options.gap_threshold, kGapSpreads * 1.4826 * median_of(sizes));
    for (std::size_t k = 0; k < steps.size(); ++k)
      if (steps[k] > threshold)
        fail(
            "{}: a gap in the samples near line {}: the time stamps jump {:.1f} ms ahead of "
            "the sample count (about {:.0f} samples missing at {:.0f} Hz); gdrag does not "
            "integrate across missing samples",
            source, record.lines[k + kGapWindow], 1000.0 * steps[k], steps[k] * clock.rate,
            clock.rate);
  }
  for (std::size_t i = 0; i < n; ++i) {
    clock.largest_stamp_offset = std::max(clock.largest_stamp_offset, std::abs(offsets[i]));
    if (std::abs(offsets[i]) > options.stamp_tolerance)
      fail(
          "{}: line {}: the time stamp is {:.1f} ms off the clock rebuilt from the sample count "
          "(tolerance {:.1f} ms): samples missing, or stamps from another clock",
          source, record.lines[i], 1000.0 * offsets[i], 1000.0 * options.stamp_tolerance);
  }
  return clock;
}

}  // namespace gdrag::imu
