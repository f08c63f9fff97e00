#include "gdrag/imu/launch_wrap.hpp"

#include <algorithm>
#include <cmath>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/sin2_pulse.hpp"

namespace gdrag::imu {
namespace {

// A sin² pulse that gains unit speed over `duration`: velocity, position and angle profiles
// of the push (scaled by the launch velocity) and of the stop (1 − that).
PathState unit_pulse(double tau, double duration) {
  return sin2_pulse(std::clamp(tau, 0.0, duration), duration, 2.0 / duration);
}

// exp(θ axis / 2) for a lab-frame rotation vector θ axis = `rotation`.
Quat rotation_of(const Vec3& rotation) {
  const double angle = rotation.norm();
  if (angle == 0.0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, rotation / angle));
}

struct Kinematics {
  Vec3 position, velocity, acceleration, angular_velocity;
  Quat orientation;
};

io::TrajectorySample sample_of(double time, const Kinematics& k) {
  io::TrajectorySample s;
  s.time = time;
  s.position = k.position;
  s.velocity = k.velocity;
  s.acceleration = k.acceleration;
  s.angular_velocity = k.angular_velocity;
  s.orientation = k.orientation.normalized();
  return s;
}

void check(const io::Trajectory& impact, const LaunchWrap& wrap) {
  if (impact.samples.size() < 2) fail("wrap: the trajectory needs at least 2 samples");
  if (!impact.fields.velocity || !impact.fields.acceleration)
    fail("wrap: the trajectory needs velocity (vx,vy,vz) and acceleration (ax,ay,az) columns");
  if (!impact.meta.gravity)
    fail("wrap: the trajectory's sidecar gives no gravity: it decides drop tower (0) or lab run");
  if (!(impact.samples.front().velocity.z() < 0.0))
    fail("wrap: the trajectory must start moving down (vz < 0 at its first sample), found vz = {}",
         impact.samples.front().velocity.z());
  if (!(wrap.push_peak > 0.0 && wrap.sample_rate > 0.0 && wrap.flight_height >= 0.0 &&
        wrap.still_duration > 0.0 && wrap.hold_duration >= 0.0 && wrap.stop_duration > 0.0 &&
        wrap.rest_duration > 0.0 && wrap.after_landing >= 0.0))
    fail("wrap: durations, the push peak and the sample rate must be positive");
}

}  // namespace

io::Trajectory wrap_in_launch(const io::Trajectory& impact, const LaunchWrap& wrap) {
  check(impact, wrap);
  const double g = *impact.meta.gravity;
  const bool drop_tower = g == 0.0;
  const Vec3 gravity(0.0, 0.0, -g);
  const auto state_of = [&](const io::TrajectorySample& s) {
    return Kinematics{s.position, s.velocity, s.acceleration,
                      impact.fields.angular_velocity ? s.angular_velocity : Vec3::Zero(),
                      impact.fields.orientation ? s.orientation : Quat::Identity()};
  };
  const Kinematics first = state_of(impact.samples.front());
  const Kinematics last = state_of(impact.samples.back());

  // Free flight backwards from the first sample, then the push that reaches its start speed.
  const double fall_speed = -first.velocity.z();
  double flight = first.velocity.norm() > 0.0 ? wrap.flight_height / first.velocity.norm() : 0.0;
  if (g > 0.0) {
    const double height = std::min(wrap.flight_height, 0.75 * fall_speed * fall_speed / (2 * g));
    flight = (fall_speed - std::sqrt(fall_speed * fall_speed - 2.0 * g * height)) / g;
  }
  const Vec3 launch_velocity = first.velocity - gravity * flight;
  const double push = 2.0 * launch_velocity.norm() / wrap.push_peak;
  const double push_distance = unit_pulse(push, push).distance;  // × launch velocity
  const Vec3 flight_start =
      first.position - launch_velocity * flight - 0.5 * gravity * flight * flight;
  const Vec3 launch_position = flight_start - launch_velocity * push_distance;
  const Vec3 spin = first.angular_velocity;  // kept through the flight, grown during the push
  const Vec3 turned_before = spin * (push_distance + flight);

  const double launch_time = wrap.still_duration + (drop_tower ? wrap.hold_duration : 0.0);
  const double entry_time = launch_time + push + flight;
  const double offset = entry_time - impact.samples.front().time;

  const auto before = [&](double t) {
    const double tau = t - launch_time;
    Kinematics k{launch_position, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Quat::Identity()};
    Vec3 turned = Vec3::Zero();
    if (tau >= push) {
      const double f = tau - push;
      k.position = flight_start + launch_velocity * f + 0.5 * gravity * f * f;
      k.velocity = launch_velocity + gravity * f;
      k.acceleration = gravity;
      k.angular_velocity = spin;
      turned = spin * (push_distance + f);
    } else if (tau > 0.0) {
      const PathState p = unit_pulse(tau, push);
      k.position = launch_position + launch_velocity * p.distance;
      k.velocity = launch_velocity * p.speed;
      k.acceleration = launch_velocity * p.acceleration;
      k.angular_velocity = spin * p.speed;
      turned = spin * p.distance;
    }
    k.orientation = rotation_of(turned - turned_before) * first.orientation;
    return k;
  };

  // The stop: velocity and spin fall to zero together with a sin² deceleration.
  const double end_speed = last.velocity.norm();
  const double stop = std::max(wrap.stop_duration, 2.0 * end_speed / wrap.push_peak);
  const double end_time = impact.samples.back().time + offset;
  const auto after = [&](double t) {
    const PathState p = unit_pulse(t - end_time, stop);
    const double remaining = std::min(t - end_time, stop) - p.distance;
    return Kinematics{last.position + last.velocity * remaining, last.velocity * (1.0 - p.speed),
                      -last.velocity * p.acceleration, last.angular_velocity * (1.0 - p.speed),
                      rotation_of(last.angular_velocity * remaining) * last.orientation};
  };
  const double rest_begin = end_time + stop;
  double record_end = rest_begin + wrap.rest_duration;
  CapsuleProfile capsule = wrap.capsule;
  capsule.release.reset();
  capsule.landing.reset();
  capsule.lab_gravity = drop_tower ? wrap.lab_gravity : g;
  if (drop_tower) {
    capsule.release = wrap.still_duration;
    capsule.landing = record_end;
    record_end += capsule.landing_duration;
  }
  record_end += wrap.after_landing;

  io::Trajectory out;
  out.fields = {true, true, false, true, true};
  const double dt = 1.0 / wrap.sample_rate;
  // Added samples keep half a step clear of the impact's own, so that times stay increasing.
  for (long k = 0; static_cast<double>(k) * dt < entry_time - 0.5 * dt; ++k)
    out.samples.push_back(
        sample_of(static_cast<double>(k) * dt, before(static_cast<double>(k) * dt)));
  for (const io::TrajectorySample& s : impact.samples)
    out.samples.push_back(sample_of(s.time + offset, state_of(s)));
  for (long k = 1; end_time + static_cast<double>(k) * dt <= record_end; ++k)
    out.samples.push_back(sample_of(end_time + static_cast<double>(k) * dt,
                                    after(end_time + static_cast<double>(k) * dt)));

  out.meta = impact.meta;
  out.meta.extra["wrap"] = {{"time_offset", offset},
                            {"launch_time", launch_time},
                            {"entry_time", entry_time},
                            {"stop_time", rest_begin}};
  if (drop_tower) out.meta.extra["capsule"] = to_json(capsule);
  return out;
}

}  // namespace gdrag::imu
