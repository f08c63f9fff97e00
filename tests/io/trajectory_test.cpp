#include "gdrag/io/trajectory.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"
#include "support/test_support.hpp"

using namespace gdrag;

TEST(Trajectory, RoundTripKeepsValuesFieldsAndMeta) {
  test::TempDir dir;
  io::Trajectory t;
  t.fields.force = false;
  for (int i = 0; i < 3; ++i) {
    io::TrajectorySample s;
    s.time = 0.1 * i;
    s.position = Vec3(0, 0, -0.01 * i);
    s.velocity = Vec3(0, 0, -1.5);
    s.orientation = Quat(Eigen::AngleAxisd(0.3 * i, Vec3::UnitX()));
    t.samples.push_back(s);
  }
  t.meta.mass = 0.01572;
  t.meta.v0 = 1.5;
  t.meta.extra["source"] = "test";
  io::write_trajectory(dir / "traj.csv", t);
  const io::Trajectory back = io::read_trajectory(dir / "traj.csv");
  ASSERT_EQ(back.samples.size(), 3u);
  EXPECT_FALSE(back.fields.force);
  EXPECT_TRUE(back.fields.orientation);
  EXPECT_EQ(back.samples[2].position.z(), t.samples[2].position.z());
  EXPECT_EQ(back.samples[2].orientation.coeffs(), t.samples[2].orientation.coeffs());
  EXPECT_EQ(*back.meta.mass, 0.01572);
  EXPECT_FALSE(back.meta.diameter.has_value());
  EXPECT_EQ(back.meta.extra["source"], "test");
}

TEST(Trajectory, PartialGroupAndNonIncreasingTimeAreErrors) {
  test::TempDir dir;
  test::write_text(dir / "a.csv", "time,x,y,z,vx\n0,0,0,0,1\n");
  EXPECT_THROW((void)io::read_trajectory(dir / "a.csv"), UserError);
  test::write_text(dir / "b.csv", "time,x,y,z\n0,0,0,0\n0,0,0,1\n");
  EXPECT_THROW((void)io::read_trajectory(dir / "b.csv"), UserError);
}
