// End-to-end: `gdrag cg` and `gdrag cavity` as a user runs them.
#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cg/synthetic_beds.hpp"
#include "gdrag/cg/field_output.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/io/gnuplot.hpp"
#include "gdrag/io/json_file.hpp"
#include "support/test_support.hpp"

using namespace gdrag;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

io::Snapshot small_bed(double time) {
  io::Snapshot s =
      test::jittered_bed(Vec3(-0.01, -0.01, -0.01), Vec3(0.01, 0.01, 0.0), 2.5e-3, 1e-3, 50.0, 4);
  s.time = time;
  s.has_contacts = true;
  s.contacts.push_back({0, 1, 0.5 * (s.positions[0] + s.positions[1]), Vec3(0.1, 0, 0)});
  s.contacts.push_back({2, -1, s.positions[2] - Vec3(0, 0, 1e-3), Vec3(0, 0, 0.2)});
  return s;
}

}  // namespace

TEST(CgCommand, WritesFieldsForASeries) {
  test::TempDir dir;
  io::write_snapshot(dir / "a.vtp", small_bed(0.0));
  io::write_snapshot(dir / "b.vtp", small_bed(0.5));
  // A glob passes the contact files too: they are recognised and skipped.
  const auto result = test::run_gdrag(fmt::format(
      "cg {0}/a.vtp {0}/a_contacts.vtp {0}/b.vtp --width 1e-3 --grid axisymmetric --spacing 1e-3 "
      "--out {0}/out",
      dir.path().string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("2 frame(s)"));
  for (const char* name : {"a.vti", "a.csv", "b.vti", "b.csv", "fields.pvd"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / name)) << name;
  const io::CsvTable table = io::CsvTable::read(dir.path() / "out" / "a.csv");
  EXPECT_THAT(table.header(),
              ::testing::ElementsAre(
                  "r", "z", "volume_fraction", "density", "velocity_r", "velocity_theta",
                  "velocity_z", "kinetic_stress_rr", "kinetic_stress_rtheta", "kinetic_stress_rz",
                  "kinetic_stress_thetatheta", "kinetic_stress_thetaz", "kinetic_stress_zz",
                  "contact_stress_rr", "contact_stress_rtheta", "contact_stress_rz",
                  "contact_stress_thetar", "contact_stress_thetatheta", "contact_stress_thetaz",
                  "contact_stress_zr", "contact_stress_ztheta", "contact_stress_zz"));
  const std::string vti = test::read_text(dir.path() / "out" / "a.vti");
  EXPECT_THAT(vti, HasSubstr(R"(<VTKFile type="ImageData" version="1.0")"));
  EXPECT_THAT(vti, HasSubstr(R"(Name="contact_stress" NumberOfComponents="9")"));
  EXPECT_THAT(test::read_text(dir.path() / "out" / "fields.pvd"),
              HasSubstr(R"(timestep="0.5" group="" part="0" file="b.vti")"));
}

TEST(CgCommand, CartesianHeaderStartsWithXyz) {
  const auto header =
      cg::field_csv_header(cg::Grid::cartesian(Vec3::Zero(), Vec3::Zero(), 1.0), true, false);
  EXPECT_THAT(std::vector<std::string>(header.begin(), header.begin() + 8),
              ::testing::ElementsAre("x", "y", "z", "volume_fraction", "density", "velocity_x",
                                     "velocity_y", "velocity_z"));
  EXPECT_EQ(header.size(), 14u);  // no contact stress columns without contacts
}

TEST(CgCommand, WithoutMassesTheFieldsThatNeedNoneAreWritten) {
  test::TempDir dir;
  // Two grains moving at different speeds: the volume-weighted velocity between them.
  test::write_text(dir / "p.csv",
                   "x,y,z,radius,vx,vy,vz\n0,0,0,0.001,1,0,0\n0.0015,0,0,0.001,3,0,0\n");
  const std::string d = dir.path().string();
  const auto r =
      test::run_gdrag(fmt::format("cg {0}/p.csv --width 0.001 --spacing 0.00075 --out {0}/out", d));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("has no mass column: volume fraction, velocity"));
  EXPECT_THAT(r.output, HasSubstr("grain volume on the grid"));
  const io::CsvTable table = io::CsvTable::read(dir.path() / "out" / "p.csv");
  EXPECT_THAT(table.header(), ::testing::ElementsAre("x", "y", "z", "volume_fraction", "velocity_x",
                                                     "velocity_y", "velocity_z"));
  // The same fields as with a density: φ and the velocity do not depend on it.
  const auto with_density = test::run_gdrag(
      fmt::format("cg {0}/p.csv --density 50 --width 0.001 --spacing 0.00075 --out {0}/dense", d));
  ASSERT_EQ(with_density.exit_code, 0) << with_density.output;
  const io::CsvTable dense = io::CsvTable::read(dir.path() / "dense" / "p.csv");
  ASSERT_EQ(dense.rows(), table.rows());
  for (const char* column : {"volume_fraction", "velocity_x"}) {
    const std::vector<double> a = table.numbers(column), b = dense.numbers(column);
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_NEAR(a[k], b[k], 1e-12 * (1 + std::abs(b[k])));
  }
  const std::vector<double> vx = table.numbers("velocity_x");
  EXPECT_GT(*std::max_element(vx.begin(), vx.end()), 2.0);  // both grains reach some nodes
  EXPECT_THAT(test::read_text(dir.path() / "out" / "p.vti"), Not(HasSubstr("kinetic_stress")));
}

TEST(CgCommand, BadInputIsReportedClearly) {
  test::TempDir dir;
  test::write_text(dir / "p.csv", "x,y,z,radius\n0,0,0,0.001\n0.002,0,0,0.001\n");
  const std::string d = dir.path().string();
  auto r = test::run_gdrag(fmt::format("cg {0}/p.csv --density 50 --width -1 --out {0}/out", d));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("width must be positive"));
  r = test::run_gdrag(fmt::format("cg {0}/p.csv --density 50 --grid 2d --out {0}/out", d));
  EXPECT_NE(r.exit_code, 0);  // CLI11's usage error
  EXPECT_THAT(r.output, HasSubstr("--grid"));
  r = test::run_gdrag(fmt::format("cg {0}/missing.vtp --out {0}/out", d));
  EXPECT_NE(r.exit_code, 0);
  r = test::run_gdrag(fmt::format("cavity {0}/p.csv --density 50 --out {0}/out", d));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("kind projectile"));
  r = test::run_gdrag(fmt::format("cg {0}/p.csv --density 50 --out {0}/out", d));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(CavityCommand, ReportsTheConeAndDrawsIt) {
  test::TempDir dir;
  const io::Snapshot s = test::cone_bed(21.0 * std::numbers::pi / 180.0, 0.06);
  io::write_snapshot(dir / "s.vtp", s);
  io::write_snapshot(dir / "t.vtp", s);  // a series of two: the cone's plot over time
  const bool plot = io::gnuplot_available();
  const auto result =
      test::run_gdrag(fmt::format("cavity {0}/s.vtp {0}/t.vtp --threshold 0.19 --out {0}/out{1}",
                                  dir.path().string(), plot ? "" : " --no-plot"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("alpha = "));
  const io::Json json = io::read_json(dir.path() / "out" / "cavity.json");
  const io::Json& cone = json["snapshots"][0]["cone"];
  ASSERT_TRUE(cone["valid"].get<bool>());
  EXPECT_NEAR(cone["opening_angle_deg"].get<double>(), 21.0, 1.0);  // the issue's 1°
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "cavity.csv"));
  if (plot) {
    EXPECT_GT(std::filesystem::file_size(dir.path() / "out" / "s_cavity.png"), 1000u);
    EXPECT_GT(std::filesystem::file_size(dir.path() / "out" / "cone.png"), 1000u);
  }
}
