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

TEST(Trajectory, MotionAlongZAloneReadsWithXAndYZero) {
  test::TempDir dir;
  // As LIGGGHTS' `fix print` gives it once its step is turned into time: time,z,vz,fz.
  test::write_text(dir / "a.csv", "time,z,vz,fz\n0,0.1,-1.5,0\n1e-4,0.09985,-1.49,0.02\n");
  const io::Trajectory t = io::read_trajectory(dir / "a.csv");
  ASSERT_EQ(t.samples.size(), 2u);
  EXPECT_EQ(t.samples[1].position, Vec3(0, 0, 0.09985));
  EXPECT_TRUE(t.fields.velocity);
  EXPECT_EQ(t.samples[1].velocity, Vec3(0, 0, -1.49));
  EXPECT_TRUE(t.fields.force);
  EXPECT_EQ(t.samples[1].force.z(), 0.02);
  EXPECT_FALSE(t.fields.acceleration);
  // Two of three is neither: x with z but no y is still an error, and says what would do.
  test::write_text(dir / "b.csv", "time,x,z\n0,0,0.1\n");
  try {
    (void)io::read_trajectory(dir / "b.csv");
    ADD_FAILURE() << "x,z without y was read";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the columns x,y,z go together (or z alone)"));
  }
}
