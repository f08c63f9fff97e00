#include "gdrag/imu/phase_detection.hpp"

#include <algorithm>
#include <cmath>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/signal.hpp"
#include "gdrag/imu/units.hpp"

namespace gdrag::imu {
namespace {

// Thresholds in g; all assumed, chosen against the sensor's noise (a few mg) and the smallest
// events of the paper's runs (the drag of a 0.4 m/s impact in the light beads, ≈ 0.03 g).
constexpr std::size_t kSmoothing = 4;       // half width of the moving average, samples
constexpr double kSmallestEvent = 0.01;     // g: a departure must exceed this and 8 σ
constexpr double kStillBaseline = 0.2;      // s of still record that set the 1 g level
constexpr double kReleaseSettling = 0.02;   // s after the release before the 0 g level
constexpr double kLevelWindow = 0.1;        // s over which the held 0 g level is measured
constexpr double kWeightless = 0.2;         // g: below this after the drop, it is a release
constexpr double kFreeFlight = 0.1;         // g: below this the launch push is over
constexpr double kFreeFlightLevel = 0.005;  // s of free flight that set its level
constexpr double kLandingLevel = 0.5;       // g: the capsule's deceleration lifts |a| above
constexpr double kLandingMedian = 0.016;    // s half width of the median that ignores bumps
constexpr double kRestDuration = 0.03;      // s at rest before it counts as stopped
constexpr double kRestRotation = 0.05;      // rad/s: slower than this is not rotating

struct Onset {
  std::size_t last_level = 0;  // last sample at the old level
  std::size_t past = 0;        // first sample clearly past it
};

class Detector {
 public:
  explicit Detector(const ImuRecord& record)
      : record_(record), step_(record.step()), magnitude_(norms(record.specific_force)) {
    for (double& m : magnitude_) m /= kStandardGravity;
    smoothed_ = moving_average(magnitude_, kSmoothing);
  }

  std::size_t samples(double duration) const {
    return static_cast<std::size_t>(std::ceil(duration / step_));
  }
  std::size_t size() const { return magnitude_.size(); }
  const std::vector<double>& magnitude() const { return magnitude_; }
  const std::vector<double>& smoothed() const { return smoothed_; }
  double noise() const { return smoothed_noise_; }
  void set_noise(double raw) { smoothed_noise_ = raw / std::sqrt(2.0 * kSmoothing + 1.0); }

  // First departure of the smoothed |a| from `level` in [from, to).
  std::optional<Onset> onset(std::size_t from, std::size_t to, double level) const {
    const double high = std::max(8.0 * smoothed_noise_, kSmallestEvent);
    const double low = high / 4.0;
    for (std::size_t k = from; k < std::min(to, size()); ++k) {
      if (std::abs(smoothed_[k] - level) <= high) continue;
      std::size_t j = k;
      while (j > from && std::abs(smoothed_[j] - level) > low) --j;
      return Onset{j, k};
    }
    return std::nullopt;
  }

  // The smoothed signal leaves the level kSmoothing samples before the first sample past the
  // event, so a step lies between last_level + kSmoothing and the sample after it.
  PhaseTime time_of(const Onset& onset) const {
    const double time = record_.time[onset.last_level] + (kSmoothing + 0.5) * step_;
    return {time, record_.time[onset.past] - record_.time[onset.last_level] + step_};
  }

 private:
  const ImuRecord& record_;
  double step_;
  std::vector<double> magnitude_;  // g
  std::vector<double> smoothed_;
  double smoothed_noise_ = 0.0;
};

std::size_t back_off(std::size_t index, std::size_t margin) {
  return index > margin ? index - margin : 0;
}

// The first run of kRestDuration in [from, to) where |a| holds `level` and nothing rotates.
SampleRange find_rest(const Detector& detector, const ImuRecord& record, std::size_t from,
                      std::size_t to, double level, const Vec3& gyro_level) {
  const double band = std::max(4.0 * detector.noise(), kSmallestEvent);
  const std::size_t needed = detector.samples(kRestDuration);
  std::size_t run_begin = from;
  for (std::size_t i = from; i < to; ++i) {
    const bool resting = std::abs(detector.smoothed()[i] - level) <= band &&
                         (record.angular_velocity[i] - gyro_level).norm() <= kRestRotation;
    if (!resting) {
      run_begin = i + 1;
      continue;
    }
    if (i + 1 - run_begin < needed) continue;
    std::size_t end = i + 1;
    while (end < to && std::abs(detector.smoothed()[end] - level) <= band &&
           (record.angular_velocity[end] - gyro_level).norm() <= kRestRotation)
      ++end;
    return {run_begin, end};
  }
  return {};
}

}  // namespace

Phases detect_phases(const ImuRecord& record) {
  Detector detector(record);
  const std::size_t n = detector.size();
  const std::size_t margin = 2 * kSmoothing + 2;
  const std::size_t baseline = detector.samples(kStillBaseline);
  if (n < 4 * baseline)
    fail("the IMU record holds {} samples ({:.3f} s); too short for a still period and a run", n,
         n * record.step());
  const MeanAndSpread still = mean_and_spread(detector.magnitude(), 0, baseline);
  if (std::abs(still.mean - 1.0) > 0.2 || still.standard_deviation > 0.05)
    fail(
        "the IMU record starts at |a| = {:.3f} ± {:.3f} g; it must start with the projectile "
        "at rest at 1 g (or the accelerometer file is not in g)",
        still.mean, still.standard_deviation);
  detector.set_noise(still.standard_deviation);

  Phases phases;
  const auto first = detector.onset(baseline, n, still.mean);
  if (!first) fail("the IMU record shows no event: |a| stays at {:.3f} g throughout", still.mean);

  // A release leaves |a| near zero for long; a lab launch does not.
  const std::size_t settle = first->past + detector.samples(kReleaseSettling);
  const std::size_t level_end = settle + detector.samples(kLevelWindow);
  std::size_t launch_from = first->past;
  double launch_level = still.mean;
  if (level_end < n) {
    // A release only falls; a launch pushes |a| up (the spring) within the window.
    const auto largest = [&](std::size_t a, std::size_t b) {
      return *std::max_element(detector.smoothed().begin() + static_cast<std::ptrdiff_t>(a),
                               detector.smoothed().begin() + static_cast<std::ptrdiff_t>(b));
    };
    phases.microgravity =
        largest(first->past, settle) < still.mean && largest(settle, level_end) < kWeightless;
  }
  if (phases.microgravity) {
    phases.release = detector.time_of(*first);
    phases.still = {0, back_off(first->last_level, margin)};
    launch_level = mean_and_spread(detector.magnitude(), settle, level_end).mean;
    launch_from = settle;
  }
  const auto launch = phases.microgravity ? detector.onset(launch_from, n, launch_level) : first;
  if (!launch)
    fail("the IMU record shows a release at {:.4f} s but no launch after it", phases.release->time);
  phases.launch = detector.time_of(*launch);
  phases.launch_index = launch->last_level;
  if (phases.microgravity)
    phases.weightless_rest = {settle, back_off(launch->last_level, margin)};
  else
    phases.still = {0, back_off(launch->last_level, margin)};

  std::size_t push_end = launch->past;
  while (push_end < n && detector.smoothed()[push_end] < kFreeFlight) ++push_end;
  while (push_end < n && detector.smoothed()[push_end] >= kFreeFlight) ++push_end;
  const std::size_t flight_begin = push_end + margin;
  const std::size_t flight_level_end = flight_begin + detector.samples(kFreeFlightLevel);
  if (flight_level_end >= n)
    fail(
        "the IMU record shows a launch at {:.4f} s but no free flight after it (|a| stays above "
        "{} g)",
        phases.launch->time, kFreeFlight);
  const double flight_level =
      mean_and_spread(detector.magnitude(), flight_begin, flight_level_end).mean;
  const auto impact = detector.onset(flight_level_end, n, flight_level);
  if (!impact)
    fail("the IMU record shows a launch at {:.4f} s but no impact after it", phases.launch->time);
  phases.impact = detector.time_of(*impact);
  phases.impact_index = impact->last_level;
  phases.free_flight = {flight_begin, back_off(impact->last_level, margin)};

  phases.end_index = n;
  if (phases.microgravity) {
    const std::vector<double> median =
        running_median(detector.magnitude(), detector.samples(kLandingMedian));
    std::size_t last_weightless = n;
    for (std::size_t i = n; i-- > impact->past;)
      if (median[i] < kLandingLevel) {
        last_weightless = i;
        break;
      }
    if (last_weightless + 1 < n) {
      const std::size_t from =
          std::max(impact->past, back_off(last_weightless, 2 * detector.samples(kLandingMedian)));
      const std::size_t level_begin = std::max(impact->past, back_off(from, baseline / 4));
      const double level = from > level_begin
                               ? mean_and_spread(detector.magnitude(), level_begin, from).mean
                               : detector.smoothed()[from];
      if (const auto landing = detector.onset(from, n, level)) {
        phases.landing = detector.time_of(*landing);
        phases.end_index = back_off(landing->last_level, margin);
      }
    }
  }

  const Vec3 gyro_level = mean_vector(record.angular_velocity, phases.still.begin,
                                      std::max(phases.still.end, phases.still.begin + 1));
  const double rest_level = phases.microgravity ? launch_level : still.mean;
  phases.rest_after_stop =
      find_rest(detector, record, impact->past, phases.end_index, rest_level, gyro_level);
  if (phases.rest_after_stop.size() > 0)
    phases.stop =
        PhaseTime{record.time[phases.rest_after_stop.begin], (kSmoothing + 1) * record.step()};
  return phases;
}

io::Json to_json(const Phases& phases) {
  io::Json json = io::Json::object();
  const auto put = [&](const char* name, const std::optional<PhaseTime>& phase) {
    json[name] = phase ? io::Json(phase->time) : io::Json(nullptr);
    json[std::string(name) + "_uncertainty"] =
        phase ? io::Json(phase->uncertainty) : io::Json(nullptr);
  };
  put("release", phases.release);
  put("launch", phases.launch);
  put("impact", phases.impact);
  put("landing", phases.landing);
  put("stop", phases.stop);
  json["microgravity"] = phases.microgravity;
  return json;
}

}  // namespace gdrag::imu
