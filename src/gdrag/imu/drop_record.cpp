#include "gdrag/imu/drop_record.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/sin2_pulse.hpp"

namespace gdrag::imu {
namespace {

constexpr double kPi = std::numbers::pi;

// m v̇ = m g − γ v² from speed v at depth 0; k = γ / m. Exact in every regime.
class DragPhase {
 public:
  DragPhase(double gravity, double k, double entry_speed) : g_(gravity), k_(k), v_(entry_speed) {
    if (g_ > 0.0) {
      terminal_ = std::sqrt(g_ / k_);
      rate_ = std::sqrt(g_ * k_);
      below_terminal_ = v_ < terminal_;
      phase_ = below_terminal_ ? std::atanh(v_ / terminal_) : std::atanh(terminal_ / v_);
    }
  }

  PathState at(double tau) const {
    if (g_ == 0.0) {
      const double grow = 1.0 + k_ * v_ * tau;
      const double speed = v_ / grow;
      return {std::log(grow) / k_, speed, -k_ * speed * speed};
    }
    const double x = rate_ * tau + phase_;
    const double speed = below_terminal_ ? terminal_ * std::tanh(x) : terminal_ / std::tanh(x);
    const double distance = below_terminal_ ? std::log(std::cosh(x) / std::cosh(phase_)) / k_
                                            : std::log(std::sinh(x) / std::sinh(phase_)) / k_;
    return {distance, speed, g_ - k_ * speed * speed};
  }

  double time_to(double depth) const {
    if (g_ == 0.0) return std::expm1(k_ * depth) / (k_ * v_);
    const double x = below_terminal_ ? std::acosh(std::cosh(phase_) * std::exp(k_ * depth))
                                     : std::asinh(std::sinh(phase_) * std::exp(k_ * depth));
    return (x - phase_) / rate_;
  }

 private:
  double g_, k_, v_;
  double terminal_ = 0.0, rate_ = 0.0, phase_ = 0.0;
  bool below_terminal_ = true;
};

struct Timeline {
  double launch, push, push_distance, flight, flight_gravity, surface_speed, bed, stop_speed, stop,
      end;
};

}  // namespace

double DropRecordParameters::drag() const {
  return drag_coefficient * bulk_density * kPi * diameter * diameter / 4.0;
}

io::Trajectory synthesize_drop_record(const DropRecordParameters& p) {
  if (!(p.launch_speed > 0.0) || !(p.push_peak > 0.0) || !(p.sample_rate > 0.0) ||
      !(p.stop_depth > 0.0) || !(p.flight_height >= 0.0))
    fail("drop record: launch speed, push peak, sample rate and stop depth must be positive");
  const double g = p.microgravity ? 0.0 : p.lab_gravity;
  const double k = p.drag() / p.mass;

  Timeline t{};
  t.launch = p.still_duration + (p.microgravity ? p.hold_duration : 0.0);
  t.push = 2.0 * p.launch_speed / p.push_peak;
  t.push_distance = sin2_pulse(t.push, t.push, p.push_peak).distance;
  t.flight_gravity = g;
  t.flight = g > 0.0 ? (std::sqrt(p.launch_speed * p.launch_speed + 2.0 * g * p.flight_height) -
                        p.launch_speed) /
                           g
                     : p.flight_height / p.launch_speed;
  t.surface_speed = p.launch_speed + g * t.flight;
  const DragPhase drag(g, k, t.surface_speed);
  t.bed = drag.time_to(p.stop_depth);
  t.stop_speed = drag.at(t.bed).speed;
  // The stop lasts long enough for its deceleration to stay within the push's peak.
  const double stop_duration = std::max(p.stop_duration, 2.0 * t.stop_speed / p.push_peak);
  const double stop_peak = 2.0 * t.stop_speed / stop_duration;
  const double rest_begin = t.launch + t.push + t.flight + t.bed + stop_duration;
  CapsuleProfile capsule = p.capsule;
  capsule.lab_gravity = p.lab_gravity;
  capsule.release.reset();
  capsule.landing.reset();
  t.end = rest_begin + p.rest_duration;
  if (p.microgravity) {
    capsule.release = p.still_duration;
    capsule.landing = t.end;
    t.end += capsule.landing_duration;
  }
  t.end += p.after_landing;

  const auto path_at = [&](double time) -> PathState {
    double tau = time - t.launch;
    if (tau <= 0.0) return {};
    if (tau < t.push) return sin2_pulse(tau, t.push, p.push_peak);
    tau -= t.push;
    if (tau < t.flight)
      return {t.push_distance + p.launch_speed * tau + 0.5 * g * tau * tau,
              p.launch_speed + g * tau, g};
    tau -= t.flight;
    const double surface = t.push_distance + p.flight_height;
    if (tau < t.bed) {
      const PathState in_bed = drag.at(tau);
      return {surface + in_bed.distance, in_bed.speed, in_bed.acceleration};
    }
    tau = std::min(tau - t.bed, stop_duration);
    const PathState braking = sin2_pulse(tau, stop_duration, stop_peak);
    return {surface + p.stop_depth + t.stop_speed * tau - braking.distance,
            t.stop_speed - braking.speed, -braking.acceleration};
  };

  // Tumbling: q = q0 ⊗ exp(θ a / 2) ⊗ exp(β θ b / 2) with θ = Ω s / v_launch.
  const Vec3 axis_a = Vec3(0.6, 0.0, 0.8).normalized();
  const Vec3 axis_b = Vec3(0.0, 1.0, 0.3).normalized();
  constexpr double kSecondAxisShare = 0.7;
  const double spin_per_metre = p.spin_rate / p.launch_speed;

  io::Trajectory truth;
  truth.fields.force = false;
  const double start_height = t.push_distance + p.flight_height;
  const auto count = static_cast<std::size_t>(std::floor(t.end * p.sample_rate)) + 1;
  truth.samples.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double time = static_cast<double>(i) / p.sample_rate;
    const PathState s = path_at(time);
    const double angle = spin_per_metre * s.distance;
    const double angle_rate = spin_per_metre * s.speed;
    const Quat second(Eigen::AngleAxisd(kSecondAxisShare * angle, axis_b));
    const Quat q = p.initial_orientation * Quat(Eigen::AngleAxisd(angle, axis_a)) * second;
    const Vec3 body_rate = angle_rate * (second.conjugate() * axis_a + kSecondAxisShare * axis_b);
    io::TrajectorySample& out = truth.samples[i];
    out.time = time;
    out.position = Vec3(0.0, 0.0, start_height - s.distance);
    out.velocity = Vec3(0.0, 0.0, -s.speed);
    out.acceleration = Vec3(0.0, 0.0, -s.acceleration);
    out.orientation = q;
    out.angular_velocity = q * body_rate;
  }
  truth.meta.mass = p.mass;
  truth.meta.diameter = p.diameter;
  truth.meta.bulk_density = p.bulk_density;
  truth.meta.gravity = g;
  truth.meta.surface_z = 0.0;
  truth.meta.floor_z = -(p.stop_depth + p.diameter / 2.0);
  truth.meta.v0 = t.surface_speed;
  truth.meta.extra["capsule"] = to_json(capsule);
  truth.meta.extra["drag"] = p.drag();
  truth.meta.extra["impact_time"] = t.launch + t.push + t.flight;
  truth.meta.extra["launch_time"] = t.launch;
  truth.meta.extra["stop_time"] = rest_begin;
  return truth;
}

}  // namespace gdrag::imu
