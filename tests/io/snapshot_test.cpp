#include "gdrag/io/snapshot.hpp"

#include <cstring>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"
#include "support/test_support.hpp"

using namespace gdrag;
using ::testing::HasSubstr;

namespace {

// Values chosen so that no decimal printing could carry them: only raw binary round-trips them.
io::Snapshot sample_snapshot() {
  io::Snapshot s;
  s.time = 0.1 + 0.2;
  for (int k = 0; k < 4; ++k) {
    s.ids.push_back(100 + k);
    s.positions.emplace_back(std::sqrt(2.0) * k, -1.0 / 3.0, std::nextafter(1.0, 2.0) * k);
    s.velocities.emplace_back(1e-300 * k, std::numbers::pi, -k / 7.0);
    s.angular_velocities.emplace_back(k, 2.0 * k, -3.0 / (k + 1));
    s.radii.push_back(0.0017 + 1e-17 * k);
    s.masses.push_back(2.4e-6 / (k + 3));
    s.kinds.push_back(k == 3 ? io::ParticleKind::projectile : io::ParticleKind::grain);
  }
  s.has_contacts = true;
  s.contacts.push_back({100, 101, Vec3(0.1, 0.2, 0.3), Vec3(1.0 / 3.0, -2.0, 1e-9)});
  s.contacts.push_back({102, -2, Vec3(-0.1, 0.0, 0.0), Vec3(0.0, 0.0, 7.0 / 9.0)});
  return s;
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

}  // namespace

TEST(Snapshot, VtpRoundTripIsBitExact) {
  test::TempDir dir;
  const io::Snapshot s = sample_snapshot();
  io::write_snapshot(dir / "snap.vtp", s);
  ASSERT_TRUE(std::filesystem::exists(dir / "snap_contacts.vtp"));
  const io::Snapshot back = io::read_snapshot(dir / "snap.vtp");
  EXPECT_TRUE(same_bits(back.time, s.time));
  ASSERT_EQ(back.positions.size(), s.positions.size());
  for (std::size_t k = 0; k < s.positions.size(); ++k) {
    EXPECT_EQ(back.ids[k], s.ids[k]);
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(same_bits(back.positions[k][c], s.positions[k][c]));
      EXPECT_TRUE(same_bits(back.velocities[k][c], s.velocities[k][c]));
      EXPECT_TRUE(same_bits(back.angular_velocities[k][c], s.angular_velocities[k][c]));
    }
    EXPECT_TRUE(same_bits(back.radii[k], s.radii[k]));
    EXPECT_TRUE(same_bits(back.masses[k], s.masses[k]));
    EXPECT_EQ(back.kinds[k], s.kinds[k]);
  }
  ASSERT_TRUE(back.has_contacts);
  ASSERT_EQ(back.contacts.size(), 2u);
  EXPECT_EQ(back.contacts[1].i, 102);
  EXPECT_EQ(back.contacts[1].j, -2);
  EXPECT_TRUE(same_bits(back.contacts[0].force.x(), s.contacts[0].force.x()));
  EXPECT_TRUE(same_bits(back.contacts[1].point.x(), s.contacts[1].point.x()));
}

TEST(Snapshot, WithoutContactsWritesOneFile) {
  test::TempDir dir;
  io::Snapshot s = sample_snapshot();
  s.has_contacts = false;
  io::write_snapshot(dir / "snap.vtp", s);
  EXPECT_FALSE(std::filesystem::exists(dir / "snap_contacts.vtp"));
  EXPECT_FALSE(io::read_snapshot(dir / "snap.vtp").has_contacts);
}

// The structure ParaView's vtkXMLPolyDataReader expects (VTK XML file formats, version 1.0):
// the VTKFile header with byte order and UInt64 headers, a Piece with the point and vertex
// counts, named point arrays in appended format with offsets that add up (each block is an
// 8-byte count followed by its bytes), and the '_' that starts the appended section.
TEST(Snapshot, XmlFollowsTheVtkLayout) {
  test::TempDir dir;
  const io::Snapshot s = sample_snapshot();
  io::write_snapshot(dir / "snap.vtp", s);
  const std::string text = test::read_text(dir / "snap.vtp");
  EXPECT_THAT(text, HasSubstr(R"(<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" )"
                              R"(header_type="UInt64">)"));
  EXPECT_THAT(text, HasSubstr(R"(<Piece NumberOfPoints="4" NumberOfVerts="4" NumberOfLines="0" )"
                              R"(NumberOfStrips="0" NumberOfPolys="0">)"));
  EXPECT_THAT(text, HasSubstr(R"(<DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" )"
                              R"(format="appended" offset="0"/>)"));
  for (const char* name :
       {"radius", "mass", "velocity", "angular_velocity", "id", "kind", "connectivity", "offsets"})
    EXPECT_THAT(text, HasSubstr(fmt::format("Name=\"{}\"", name)));
  EXPECT_THAT(text, HasSubstr(R"(<AppendedData encoding="raw">)"));
  // Offsets: every array's block is 8 + its byte count after the previous one.
  const std::regex element_pattern("<DataArray [^>]*>");
  const std::regex type_pattern(R"re(type="(\w+)")re");
  const std::regex components_pattern(R"re(NumberOfComponents="(\d)")re");
  const std::regex offset_pattern(R"re(offset="(\d+)")re");
  std::uint64_t expected = 0;
  int arrays = 0;
  const std::size_t appended = text.find("<AppendedData");
  for (std::sregex_iterator it(text.begin(), text.begin() + appended, element_pattern), end;
       it != end; ++it, ++arrays) {
    const std::string element = (*it)[0];
    std::smatch type, components, offset;
    ASSERT_TRUE(std::regex_search(element, type, type_pattern));
    ASSERT_TRUE(std::regex_search(element, offset, offset_pattern));
    EXPECT_EQ(std::stoull(offset[1]), expected) << element;
    const int count =
        std::regex_search(element, components, components_pattern) ? std::stoi(components[1]) : 1;
    const std::size_t tuples = arrays == 0 ? 1 : 4;  // TimeValue first, then per-point arrays
    expected += 8 + tuples * count * (type[1] == "Int32" ? 4 : 8);
  }
  EXPECT_EQ(arrays, 10);
  const std::size_t data_start = text.find('_', appended) + 1;
  EXPECT_EQ(text.substr(data_start + expected, 1), "\n");
  EXPECT_THAT(text.substr(data_start + expected), HasSubstr("</AppendedData>\n</VTKFile>"));
}

TEST(Snapshot, DamagedFilesAreClearErrors) {
  test::TempDir dir;
  io::write_snapshot(dir / "snap.vtp", sample_snapshot());
  const std::string text = test::read_text(dir / "snap.vtp");
  const auto expect_error = [&](const std::string& content, const std::string& message) {
    test::write_text(dir / "bad.vtp", content);
    try {
      io::read_snapshot(dir / "bad.vtp");
      ADD_FAILURE() << "no error for: " << message;
    } catch (const UserError& error) {
      EXPECT_THAT(error.what(), HasSubstr("bad.vtp"));
      EXPECT_THAT(error.what(), HasSubstr(message));
    }
  };
  expect_error(text.substr(0, text.size() - 200), "past the end");  // truncated
  expect_error(text.substr(0, 300), "");                            // cut inside the XML
  std::string renamed = text;
  renamed.replace(renamed.find("Name=\"mass\""), 11, "Name=\"mess\"");
  expect_error(renamed, "no data array 'mass'");
  std::string recounted = text;
  recounted.replace(recounted.find("NumberOfPoints=\"4\""), 18, "NumberOfPoints=\"5\"");
  expect_error(recounted, "holds");
  expect_error("hello", "not a VTK XML file");
  EXPECT_THROW(io::read_snapshot(dir / "snap_contacts.vtp"), UserError);
  EXPECT_THROW(io::read_snapshot(dir / "missing.vtp"), UserError);
}

TEST(Snapshot, ParticleCsvWithAndWithoutMass) {
  test::TempDir dir;
  test::write_text(dir / "p.csv",
                   "x,y,z,radius,vx,vy,vz\n0,0,0,0.001,1,2,3\n0.01,0,0,0.002,0,0,0\n");
  // Without a density the snapshot has no masses: the volumes stand in (a unit density).
  const io::Snapshot bare = io::read_snapshot(dir / "p.csv");
  EXPECT_FALSE(bare.has_masses);
  EXPECT_DOUBLE_EQ(bare.masses[1], 4.0 / 3.0 * std::numbers::pi * 8e-9);
  const io::Snapshot s = io::read_snapshot(dir / "p.csv", 1000.0);
  EXPECT_TRUE(s.has_masses);
  ASSERT_EQ(s.positions.size(), 2u);
  EXPECT_DOUBLE_EQ(s.masses[1], 1000.0 * 4.0 / 3.0 * std::numbers::pi * 8e-9);
  EXPECT_EQ(s.velocities[0], Vec3(1, 2, 3));
  EXPECT_EQ(s.ids[1], 1);
  EXPECT_EQ(s.kinds[0], io::ParticleKind::grain);
  EXPECT_FALSE(s.has_contacts);

  test::write_text(dir / "m.csv", "x,y,z,radius,mass,kind\n0,0,0,0.001,0.5,1\n");
  EXPECT_EQ(io::read_snapshot(dir / "m.csv").kinds[0], io::ParticleKind::projectile);
}

TEST(Snapshot, BadParticleCsvNamesTheProblem) {
  test::TempDir dir;
  const auto message = [&](const std::string& content) {
    test::write_text(dir / "p.csv", content);
    try {
      io::read_snapshot(dir / "p.csv", 1000.0);
    } catch (const UserError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("x,y,z,radius,vx\n0,0,0,1,1\n"), HasSubstr("vx,vy,vz come together"));
  EXPECT_THAT(message("x,y,z,radius,colour\n0,0,0,1,1\n"), HasSubstr("unknown column 'colour'"));
  EXPECT_THAT(message("x,y,z,radius\n0,0,0,-1\n"), HasSubstr("radius -1"));
  EXPECT_THAT(message("x,y,z\n0,0,0\n"), HasSubstr("missing column 'radius'"));
  EXPECT_THAT(message("x,y,z,radius,kind\n0,0,0,1,2\n"), HasSubstr("kind 2"));
  EXPECT_THAT(message("x,y,z,radius,id\n0,0,0,1,7\n1,0,0,1,7\n"), HasSubstr("id 7 appears twice"));
  EXPECT_THAT(message("x,y,z,radius\n0,0,abc,1\n"), HasSubstr("column 'z'"));
}

TEST(Snapshot, PvdListsFramesWithEscapedNames) {
  test::TempDir dir;
  io::write_pvd(dir / "series.pvd", {{0.0, "a.vti"}, {0.25, "b&c.vti"}});
  const std::string text = test::read_text(dir / "series.pvd");
  EXPECT_THAT(text, HasSubstr(R"(<VTKFile type="Collection")"));
  EXPECT_THAT(text,
              HasSubstr(R"(<DataSet timestep="0.25" group="" part="0" file="b&amp;c.vti"/>)"));
}
