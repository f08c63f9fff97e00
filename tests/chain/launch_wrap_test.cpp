// wrap_in_launch: the impact inside a launch record is unchanged, and the added periods are
// continuous and consistent (velocity = d position/dt, ω matches dq/dt).
#include "gdrag/imu/launch_wrap.hpp"

#include <gtest/gtest.h>

#include "gdrag/analysis/synthetic.hpp"

namespace gdrag::imu {
namespace {

io::Trajectory spinning_impact(double gravity) {
  analysis::SyntheticImpact spec;
  spec.gravity = gravity;
  spec.v0 = 1.2;
  spec.gamma = analysis::gamma_from_cgd(1.2, spec.bulk_density, spec.diameter);
  spec.sample_rate = 8000.0;
  spec.with_rotation = true;
  spec.spin.per_metre = 25.0;
  spec.spin.axis = Vec3(0.2, 1.0, 0.4);
  return analysis::synthesize_drag_trajectory(spec);
}

// The largest of residual(a, b, dt) over consecutive samples.
template <class Residual>
double worst_step(const io::Trajectory& t, Residual residual) {
  double worst = 0.0;
  for (std::size_t i = 1; i < t.samples.size(); ++i)
    worst = std::max(
        worst, residual(t.samples[i - 1], t.samples[i], t.samples[i].time - t.samples[i - 1].time));
  return worst;
}

// |x(t+dt) − x(t) − dt (ẋ(t) + ẋ(t+dt))/2|: the trapezoid rule is exact to O(dt³ ẍ̇), so
// consistent columns give a tiny value and a jump a large one. The same for q and ω.
double worst_position_step(const io::Trajectory& t) {
  return worst_step(t, [](const auto& a, const auto& b, double dt) {
    return (b.position - a.position - 0.5 * dt * (a.velocity + b.velocity)).norm();
  });
}

double worst_rotation_step(const io::Trajectory& t) {
  return worst_step(t, [](const auto& a, const auto& b, double dt) {
    const Eigen::AngleAxisd step(b.orientation * a.orientation.conjugate());
    return (step.angle() * step.axis() - 0.5 * dt * (a.angular_velocity + b.angular_velocity))
        .norm();
  });
}

TEST(LaunchWrap, KeepsTheImpactAndAddsConsistentPeriods) {
  for (const double gravity : {0.0, 9.81}) {
    const io::Trajectory impact = spinning_impact(gravity);
    const io::Trajectory wrapped = wrap_in_launch(impact, LaunchWrap{});
    const double offset = wrapped.meta.extra.at("wrap").at("time_offset").get<double>();
    // The impact's samples are there unchanged, shifted in time.
    std::size_t found = 0;
    for (const auto& s : wrapped.samples)
      if (std::abs(s.time - (impact.samples[100].time + offset)) < 1e-12) {
        EXPECT_EQ(s.position, impact.samples[100].position);
        EXPECT_EQ(s.velocity, impact.samples[100].velocity);
        ++found;
      }
    EXPECT_EQ(found, 1u);
    // Starts and ends at rest.
    EXPECT_EQ(wrapped.samples.front().velocity.norm(), 0.0);
    EXPECT_EQ(wrapped.samples.front().angular_velocity.norm(), 0.0);
    EXPECT_LT(wrapped.samples.back().velocity.norm(), 1e-12);
    EXPECT_LT(wrapped.samples.back().angular_velocity.norm(), 1e-12);
    // Continuity: a seam that jumped by one step of motion would leave ≈ v dt = 1.5e-4 m and
    // ω dt = 4e-3 rad. Smooth columns leave the trapezoid rule's error: below 1e-8 m at 8 kHz,
    // and for the spin dt² Δω̇ / 8 ≈ 5e-7 rad where ω̇ has a kink (up to g × 25 rad/m at the
    // seam of the 1 g flight, whose spin is held, with the impact's, which follows the speed).
    EXPECT_LT(worst_position_step(wrapped), 1e-8) << "g = " << gravity;
    EXPECT_LT(worst_rotation_step(wrapped), 1e-6) << "g = " << gravity;
    EXPECT_EQ(wrapped.meta.extra.contains("capsule"), gravity == 0.0);
    for (std::size_t i = 1; i < wrapped.samples.size(); ++i)
      ASSERT_GT(wrapped.samples[i].time, wrapped.samples[i - 1].time);
  }
}

}  // namespace
}  // namespace gdrag::imu
