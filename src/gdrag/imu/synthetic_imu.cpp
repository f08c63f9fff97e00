#include "gdrag/imu/synthetic_imu.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/capsule_profile.hpp"
#include "gdrag/imu/signal.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::imu {
namespace {

// The truth resampled at arbitrary times: linear in a and ω, spherical in q.
class TruthSampler {
 public:
  explicit TruthSampler(const io::Trajectory& truth) {
    const auto& s = truth.samples;
    if (s.size() < 3) fail("synth-imu: the trajectory needs at least 3 samples");
    for (const auto& sample : s) times_.push_back(sample.time);
    for (std::size_t i = 0; i < s.size(); ++i) {
      orientation_.push_back(truth.fields.orientation ? s[i].orientation : Quat::Identity());
      const Vec3 lab_rate = truth.fields.angular_velocity ? s[i].angular_velocity : Vec3::Zero();
      body_rate_.push_back(orientation_[i].conjugate() * lab_rate);
    }
    if (truth.fields.acceleration) {
      for (const auto& sample : s) acceleration_.push_back(sample.acceleration);
    } else if (truth.fields.velocity) {
      std::vector<Vec3> velocity;
      for (const auto& sample : s) velocity.push_back(sample.velocity);
      acceleration_ = differentiate_unevenly(velocity);
    } else {
      fail(
          "synth-imu: the trajectory needs acceleration (ax,ay,az) or velocity (vx,vy,vz) "
          "columns");
    }
    body_rate_change_ = differentiate_unevenly(body_rate_);
  }

  double begin() const { return times_.front(); }
  double end() const { return times_.back(); }
  Vec3 acceleration(double t) const { return interpolate(times_, acceleration_, t); }
  Vec3 body_rate(double t) const { return interpolate(times_, body_rate_, t); }
  Vec3 body_rate_change(double t) const { return interpolate(times_, body_rate_change_, t); }
  Quat orientation(double t) const {
    if (t <= times_.front()) return orientation_.front();
    if (t >= times_.back()) return orientation_.back();
    const auto i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) -
                                            times_.begin());
    const double w = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
    return orientation_[i - 1].slerp(w, orientation_[i]);
  }

 private:
  std::vector<Vec3> differentiate_unevenly(const std::vector<Vec3>& v) const {
    std::vector<Vec3> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t lo = i > 0 ? i - 1 : 0;
      const std::size_t hi = std::min(v.size() - 1, i + 1);
      out[i] = (v[hi] - v[lo]) / (times_[hi] - times_[lo]);
    }
    return out;
  }

  std::vector<double> times_;
  std::vector<Vec3> acceleration_, body_rate_, body_rate_change_;
  std::vector<Quat> orientation_;
};

class ErrorSource {
 public:
  explicit ErrorSource(std::uint64_t seed) : engine_(seed) {}
  Vec3 gaussian(double sigma) {
    std::normal_distribution<double> normal(0.0, sigma);
    return Vec3(normal(engine_), normal(engine_), normal(engine_));
  }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(engine_);
  }

 private:
  std::mt19937_64 engine_;
};

Vec3 clip(const Vec3& v, double range) {
  return v.cwiseMax(-range).cwiseMin(range);
}

std::vector<double> stamps(const std::vector<double>& times, const SensorModel& model,
                           ErrorSource& errors) {
  std::vector<double> out(times.size());
  const double start_ms = model.start_epoch * 1000.0;
  if (model.stamps == StampBehaviour::logged) {
    for (std::size_t i = 0; i < times.size(); ++i)
      out[i] = start_ms + 1000.0 * model.logger_tick * std::floor(times[i] / model.logger_tick);
    return out;
  }
  const std::size_t packet = std::max<std::size_t>(1, model.packet_samples);
  for (std::size_t first = 0; first < times.size(); first += packet) {
    const std::size_t last = std::min(times.size(), first + packet) - 1;
    double stamp = start_ms + 1000.0 * (times[last] + errors.uniform(0.0, model.host_latency));
    if (first > 0) stamp = std::max(stamp, out[first - 1]);
    for (std::size_t i = first; i <= last; ++i) out[i] = stamp;
  }
  return out;
}

std::vector<double> sample_times(double begin, double end, double rate) {
  std::vector<double> times;
  for (std::size_t i = 0;; ++i) {
    const double t = begin + static_cast<double>(i) / rate;
    if (t > end) break;
    times.push_back(t);
  }
  return times;
}

}  // namespace

StampBehaviour parse_stamp_behaviour(std::string_view name) {
  if (name == "logged") return StampBehaviour::logged;
  if (name == "streamed") return StampBehaviour::streamed;
  fail("unknown time-stamp behaviour '{}' (expected logged or streamed)", name);
}

SyntheticImu synthesize_imu(const io::Trajectory& truth, const SensorModel& model,
                            std::uint64_t seed) {
  const TruthSampler sampler(truth);
  CapsuleProfile capsule;
  if (truth.meta.extra.contains("capsule")) {
    capsule = capsule_from_json(truth.meta.extra.at("capsule"), "trajectory sidecar");
  } else {
    if (!truth.meta.gravity)
      fail("synth-imu: the trajectory's sidecar gives no gravity (nor a drop-tower 'capsule')");
    capsule.lab_gravity = *truth.meta.gravity;
  }

  ErrorSource errors(seed);
  SyntheticImu imu;
  imu.accelerometer_bias = errors.gaussian(model.accelerometer_bias);
  imu.gyroscope_bias = errors.gaussian(model.gyroscope_bias);
  const Vec3 acc_scale = Vec3::Ones() + errors.gaussian(model.scale_error);
  const Vec3 gyro_scale = Vec3::Ones() + errors.gaussian(model.scale_error);
  const double true_rate = model.rate * (1.0 + model.clock_error);
  const Vec3& r = model.lever_arm;

  const std::vector<double> acc_times = sample_times(sampler.begin(), sampler.end(), true_rate);
  for (double t : acc_times) {
    const Vec3 rate = sampler.body_rate(t);
    const Vec3 centre = sampler.orientation(t).conjugate() *
                        (sampler.acceleration(t) - capsule.effective_gravity(t));
    const Vec3 at_sensor =
        centre + sampler.body_rate_change(t).cross(r) + rate.cross(rate.cross(r));
    const Vec3 reading = acc_scale.cwiseProduct(at_sensor) + imu.accelerometer_bias +
                         errors.gaussian(model.accelerometer_noise);
    imu.accelerometer.values.push_back(clip(reading, model.accelerometer_range));
  }
  const std::vector<double> gyro_times =
      sample_times(sampler.begin() + model.gyroscope_delay,
                   sampler.end() - model.gyroscope_shortfall, true_rate);
  for (double t : gyro_times) {
    const Vec3 reading = gyro_scale.cwiseProduct(sampler.body_rate(t)) + imu.gyroscope_bias +
                         errors.gaussian(model.gyroscope_noise);
    imu.gyroscope.values.push_back(clip(reading, model.gyroscope_range));
  }
  const auto relative = [&](std::vector<double> times) {
    for (double& t : times) t -= sampler.begin();
    return times;
  };
  imu.accelerometer.epoch_ms = stamps(relative(acc_times), model, errors);
  imu.gyroscope.epoch_ms = stamps(relative(gyro_times), model, errors);
  return imu;
}

void write_synthetic_imu(const std::filesystem::path& dir, const SyntheticImu& imu,
                         MetaWearLayout layout) {
  io::ensure_directory(dir);
  write_metawear(dir / "accelerometer.csv", SensorKind::accelerometer, layout,
                 imu.accelerometer.epoch_ms, imu.accelerometer.values);
  write_metawear(dir / "gyroscope.csv", SensorKind::gyroscope, layout, imu.gyroscope.epoch_ms,
                 imu.gyroscope.values);
}

}  // namespace gdrag::imu
