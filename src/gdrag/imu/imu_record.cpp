#include "gdrag/imu/imu_record.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/signal.hpp"

namespace gdrag::imu {
namespace {

constexpr double kShortestOverlap = 0.5;  // s: a still period, the motion and some margin
// The epochs place the streams to a few ms; the correlation looks this far either side.
constexpr double kCorrelationSearch = 0.004;  // s
// Below this peak correlation the events do not match well enough to trust the refinement.
constexpr double kTrustedCorrelation = 0.5;  // assumed
// Running-median half width that removes slow levels (1 g, 0 g) from |a| and keeps the events.
constexpr double kLevelWindow = 0.025;  // s

struct Stream {
  std::vector<double> time;  // on the accelerometer clock
  std::vector<Vec3> values;
};

Stream place(const MetaWearRecord& record, const SampleClock& clock, double start) {
  Stream stream;
  stream.values = record.values;
  stream.time.resize(record.values.size());
  for (std::size_t i = 0; i < stream.time.size(); ++i) stream.time[i] = start + clock.time_of(i);
  return stream;
}

// Normalised correlation of two equally long zero-mean signals.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return aa > 0.0 && bb > 0.0 ? ab / std::sqrt(aa * bb) : 0.0;
}

std::vector<double> zero_mean(std::vector<double> v) {
  const double mean = mean_and_spread(v, 0, v.size()).mean;
  for (double& x : v) x -= mean;
  return v;
}

// Sharp events in |a|: the magnitude less its slow level.
std::vector<double> force_events(const std::vector<Vec3>& force, double step) {
  const std::vector<double> magnitude = norms(force);
  const auto half = static_cast<std::size_t>(std::lround(kLevelWindow / step));
  const std::vector<double> level = running_median(magnitude, half);
  std::vector<double> events(magnitude.size());
  for (std::size_t i = 0; i < events.size(); ++i) events[i] = std::abs(magnitude[i] - level[i]);
  return zero_mean(events);
}

// The same events in the gyroscope: the magnitude of the angular acceleration, which a contact
// force's torque drives together with |a|.
std::vector<double> rotation_events(const Stream& gyro, const std::vector<double>& times,
                                    double shift) {
  std::vector<Vec3> rate(times.size());
  for (std::size_t i = 0; i < times.size(); ++i)
    rate[i] = interpolate(gyro.time, gyro.values, times[i] - shift);
  return zero_mean(norms(differentiate(rate, times[1] - times[0])));
}

}  // namespace

ImuRecord combine_streams(MetaWearRecord accelerometer, MetaWearRecord gyroscope,
                          const ClockOptions& options) {
  ImuRecord record;
  StreamAlignment& alignment = record.alignment;
  for (MetaWearRecord* stream : {&accelerometer, &gyroscope})
    if (stream->bridged.size() != stream->values.size())
      stream->bridged.assign(stream->values.size(), false);
  if (options.fill_gaps > 0.0) {
    alignment.accelerometer_gaps_bridged = bridge_gaps(accelerometer, options);
    alignment.gyroscope_gaps_bridged = bridge_gaps(gyroscope, options);
  }
  const SampleClock acc_clock = rebuild_clock(accelerometer, options);
  const SampleClock gyro_clock = rebuild_clock(gyroscope, options);
  const Stream acc = place(accelerometer, acc_clock, 0.0);
  Stream gyro = place(gyroscope, gyro_clock, gyro_clock.start_epoch - acc_clock.start_epoch);

  alignment.accelerometer_rate = acc_clock.rate;
  alignment.gyroscope_rate = gyro_clock.rate;
  alignment.accelerometer_samples_per_stamp = acc_clock.samples_per_stamp;
  alignment.gyroscope_samples_per_stamp = gyro_clock.samples_per_stamp;
  for (const auto& [name, rate] :
       {std::pair{"accelerometer", acc_clock.rate}, std::pair{"gyroscope", gyro_clock.rate}})
    if (rate < kSlowestImpactRate)
      alignment.warnings.push_back(fmt::format(
          "the {} records at {:.1f} Hz, too slow for an impact: below {:.0f} Hz the launch push "
          "(about 20 ms) gets fewer than 10 samples (the paper records at 1600 Hz)",
          name, rate, kSlowestImpactRate));
  alignment.gyroscope_start_from_epochs = gyro.time.front();
  alignment.accelerometer_truncated_row_dropped = accelerometer.truncated_last_row_dropped;
  alignment.gyroscope_truncated_row_dropped = gyroscope.truncated_last_row_dropped;

  const double step = 1.0 / acc_clock.rate;
  const double overlap_begin = std::max(0.0, gyro.time.front());
  const double overlap_end = std::min(acc.time.back(), gyro.time.back());
  if (overlap_end - overlap_begin < kShortestOverlap)
    fail(
        "{} and {} overlap for {:.3f} s on their time stamps; the reconstruction needs at least "
        "{} s of both (are they from the same run?)",
        accelerometer.source.string(), gyroscope.source.string(),
        std::max(0.0, overlap_end - overlap_begin), kShortestOverlap);

  // Refine the gyroscope's placement: correlate on the overlap, away from its edges.
  const double margin = kCorrelationSearch + step;
  std::vector<double> times;
  std::vector<Vec3> forces;
  for (std::size_t i = 0; i < acc.time.size(); ++i)
    if (acc.time[i] >= overlap_begin + margin && acc.time[i] <= overlap_end - margin) {
      times.push_back(acc.time[i]);
      forces.push_back(acc.values[i]);
    }
  const std::vector<double> reference = force_events(forces, step);
  const auto lags = static_cast<int>(std::ceil(kCorrelationSearch / step));
  std::vector<double> scores;
  for (int lag = -lags; lag <= lags; ++lag)
    scores.push_back(correlation(reference, rotation_events(gyro, times, lag * step)));
  const auto best =
      static_cast<std::size_t>(std::max_element(scores.begin(), scores.end()) - scores.begin());
  alignment.correlation = scores[best];
  if (best > 0 && best + 1 < scores.size() && scores[best] >= kTrustedCorrelation) {
    const double lag = static_cast<double>(best) - lags +
                       parabolic_peak_offset(scores[best - 1], scores[best], scores[best + 1]);
    for (double& t : gyro.time) t += lag * step;
    alignment.refined_by_correlation = true;
  }
  alignment.gyroscope_start = gyro.time.front();
  // Non-zero between a bridged gyroscope sample and its neighbors.
  std::vector<double> gyro_bridged(gyroscope.bridged.begin(), gyroscope.bridged.end());

  for (std::size_t i = 0; i < acc.time.size(); ++i) {
    if (acc.time[i] < gyro.time.front() || acc.time[i] > gyro.time.back()) {
      ++alignment.accelerometer_rows_outside_gyroscope;
      continue;
    }
    record.time.push_back(acc.time[i]);
    record.specific_force.push_back(acc.values[i]);
    record.angular_velocity.push_back(interpolate(gyro.time, gyro.values, acc.time[i]));
    record.bridged.push_back(accelerometer.bridged[i] ||
                             interpolate(gyro.time, gyro_bridged, acc.time[i]) > 0.0);
  }
  return record;
}

io::Json to_json(const StreamAlignment& a) {
  return io::Json{{"accelerometer_rate", a.accelerometer_rate},
                  {"gyroscope_rate", a.gyroscope_rate},
                  {"gyroscope_start_from_epochs", a.gyroscope_start_from_epochs},
                  {"gyroscope_start", a.gyroscope_start},
                  {"refined_by_correlation", a.refined_by_correlation},
                  {"correlation", a.correlation},
                  {"accelerometer_rows_outside_gyroscope", a.accelerometer_rows_outside_gyroscope},
                  {"accelerometer_truncated_row_dropped", a.accelerometer_truncated_row_dropped},
                  {"gyroscope_truncated_row_dropped", a.gyroscope_truncated_row_dropped},
                  {"accelerometer_samples_per_stamp", a.accelerometer_samples_per_stamp},
                  {"gyroscope_samples_per_stamp", a.gyroscope_samples_per_stamp},
                  {"accelerometer_gaps_bridged", a.accelerometer_gaps_bridged},
                  {"gyroscope_gaps_bridged", a.gyroscope_gaps_bridged},
                  {"warnings", a.warnings}};
}

}  // namespace gdrag::imu
