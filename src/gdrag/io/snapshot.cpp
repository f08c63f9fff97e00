#include "gdrag/io/snapshot.hpp"

#include <cmath>
#include <functional>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/io/vtk_xml.hpp"

namespace gdrag::io {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as packed doubles");

std::span<const double> flat(const std::vector<Vec3>& vectors) {
  return {vectors.empty() ? nullptr : vectors.front().data(), 3 * vectors.size()};
}

std::vector<Vec3> unflatten(const std::vector<double>& values) {
  std::vector<Vec3> vectors(values.size() / 3);
  for (std::size_t k = 0; k < vectors.size(); ++k)
    vectors[k] = Vec3(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
  return vectors;
}

// One PolyData file of vertices at `points`, with the point data that `add_point_data` adds
// (it returns the DataArray elements) and the time as FieldData.
void write_point_cloud(const std::filesystem::path& vtp, double time,
                       const std::vector<Vec3>& points, const std::string& point_data_attributes,
                       const std::function<std::string(VtkAppendedData&)>& add_point_data) {
  const std::size_t count = points.size();
  std::vector<std::int64_t> connectivity(count), offsets(count);
  for (std::size_t k = 0; k < count; ++k) {
    connectivity[k] = static_cast<std::int64_t>(k);
    offsets[k] = static_cast<std::int64_t>(k + 1);
  }
  VtkAppendedData data;
  const std::string time_array =
      data.add("TimeValue", std::span(&time, 1), 1, R"(NumberOfTuples="1")");
  const std::string point_arrays = add_point_data(data);
  const std::string point_array = data.add("Points", flat(points), 3);
  const std::string connectivity_array =
      data.add("connectivity", std::span<const std::int64_t>(connectivity));
  const std::string offsets_array = data.add("offsets", std::span<const std::int64_t>(offsets));
  write_file_atomically(
      vtp,
      [&](std::ostream& out) {
        out << "<?xml version=\"1.0\"?>\n" << vtk_file_element("PolyData") << "\n  <PolyData>\n";
        out << "    <FieldData>\n      " << time_array << "\n    </FieldData>\n";
        out << fmt::format(
            "    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
            "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
            count);
        out << "      <PointData " << point_data_attributes << ">\n"
            << point_arrays << "      </PointData>\n";
        out << "      <Points>\n        " << point_array << "\n      </Points>\n";
        out << "      <Verts>\n        " << connectivity_array << "\n        " << offsets_array
            << "\n      </Verts>\n";
        out << "    </Piece>\n  </PolyData>\n";
        data.write(out);
        out << "</VTKFile>\n";
      },
      true);
}

std::string indented(const std::string& element) {
  return "        " + element + "\n";
}

void check_sizes(const Snapshot& s) {
  const std::size_t n = s.positions.size();
  if (s.ids.size() != n || s.velocities.size() != n || s.angular_velocities.size() != n ||
      s.radii.size() != n || s.masses.size() != n || s.kinds.size() != n)
    fail(
        "write_snapshot: the particle arrays differ in length (positions {}, ids {}, velocities "
        "{}, angular velocities {}, radii {}, masses {}, kinds {})",
        n, s.ids.size(), s.velocities.size(), s.angular_velocities.size(), s.radii.size(),
        s.masses.size(), s.kinds.size());
}

void write_contacts(const std::filesystem::path& vtp, const Snapshot& snapshot) {
  const std::size_t count = snapshot.contacts.size();
  std::vector<Vec3> points(count), forces(count);
  std::vector<std::int64_t> pairs(2 * count);
  for (std::size_t k = 0; k < count; ++k) {
    const SnapshotContact& c = snapshot.contacts[k];
    points[k] = c.point;
    forces[k] = c.force;
    pairs[2 * k] = c.i;
    pairs[2 * k + 1] = c.j;
  }
  write_point_cloud(vtp, snapshot.time, points, R"(Vectors="force")", [&](VtkAppendedData& data) {
    std::string elements = indented(data.add("ids", std::span<const std::int64_t>(pairs), 2));
    elements += indented(data.add("force", flat(forces), 3));
    return elements;
  });
}

// The snapshot's checks on values, whichever file they came from.
void validate(const Snapshot& s, const std::filesystem::path& file) {
  std::unordered_set<std::int64_t> seen;
  for (std::size_t k = 0; k < s.positions.size(); ++k) {
    if (!s.positions[k].allFinite() || !s.velocities[k].allFinite() ||
        !s.angular_velocities[k].allFinite())
      fail("'{}': particle {} has a position or velocity that is not finite", file.string(),
           s.ids[k]);
    if (!(s.radii[k] > 0.0) || !std::isfinite(s.radii[k]))
      fail("'{}': particle {} has radius {}, expected a positive value", file.string(), s.ids[k],
           s.radii[k]);
    if (!(s.masses[k] > 0.0) || !std::isfinite(s.masses[k]))
      fail("'{}': particle {} has mass {}, expected a positive value", file.string(), s.ids[k],
           s.masses[k]);
    const auto kind = static_cast<std::int32_t>(s.kinds[k]);
    if (kind != 0 && kind != 1)
      fail("'{}': particle {} has kind {}, expected 0 (grain) or 1 (projectile)", file.string(),
           s.ids[k], kind);
    if (!seen.insert(s.ids[k]).second)
      fail("'{}': the particle id {} appears twice", file.string(), s.ids[k]);
  }
  for (const SnapshotContact& c : s.contacts) {
    if (!seen.contains(c.i) || (c.j >= 0 && !seen.contains(c.j)))
      fail("'{}': the contact ({}, {}) names a particle id that the snapshot lacks",
           contacts_path(file).string(), c.i, c.j);
    if (!c.point.allFinite() || !c.force.allFinite())
      fail("'{}': the contact ({}, {}) has a point or force that is not finite",
           contacts_path(file).string(), c.i, c.j);
  }
}

Snapshot read_vtp(const std::filesystem::path& file) {
  if (file.stem().string().ends_with("_contacts"))
    fail("'{}' is a contact file: pass its particle file (without _contacts) instead",
         file.string());
  const VtkXmlReader reader(file, "PolyData");
  const std::size_t n = reader.element_count("Piece", "NumberOfPoints");
  Snapshot s;
  s.time = reader.float64_array("FieldData", "TimeValue", 1, 1).front();
  s.positions = unflatten(reader.float64_array("Points", "", 3, n));
  s.radii = reader.float64_array("PointData", "radius", 1, n);
  s.masses = reader.float64_array("PointData", "mass", 1, n);
  s.velocities = unflatten(reader.float64_array("PointData", "velocity", 3, n));
  s.angular_velocities = unflatten(reader.float64_array("PointData", "angular_velocity", 3, n));
  s.ids = reader.int64_array("PointData", "id", 1, n);
  for (const std::int32_t kind : reader.int32_array("PointData", "kind", 1, n))
    s.kinds.push_back(static_cast<ParticleKind>(kind));

  const std::filesystem::path contacts_file = contacts_path(file);
  if (std::filesystem::exists(contacts_file)) {
    const VtkXmlReader contacts(contacts_file, "PolyData");
    const std::size_t m = contacts.element_count("Piece", "NumberOfPoints");
    const std::vector<Vec3> points = unflatten(contacts.float64_array("Points", "", 3, m));
    const std::vector<Vec3> forces = unflatten(contacts.float64_array("PointData", "force", 3, m));
    const std::vector<std::int64_t> pairs = contacts.int64_array("PointData", "ids", 2, m);
    s.has_contacts = true;
    s.contacts.resize(m);
    for (std::size_t k = 0; k < m; ++k)
      s.contacts[k] = {pairs[2 * k], pairs[2 * k + 1], points[k], forces[k]};
  }
  return s;
}

Snapshot read_particle_csv(const std::filesystem::path& file,
                           std::optional<double> default_density) {
  const CsvTable table = CsvTable::read(file);
  static const std::unordered_set<std::string> known = {
      "time", "x", "y", "z", "radius", "vx", "vy", "vz", "wx", "wy", "wz", "mass", "id", "kind"};
  for (const std::string& column : table.header())
    if (!known.contains(column))
      fail(
          "'{}': unknown column '{}' (a particle CSV has x,y,z,radius and optionally "
          "vx,vy,vz, wx,wy,wz, mass, id, kind, time)",
          file.string(), column);
  const auto group = [&](const char* a, const char* b, const char* c) {
    const int present = table.has_column(a) + table.has_column(b) + table.has_column(c);
    if (present != 0 && present != 3)
      fail("'{}': the columns {},{},{} come together; some are missing", file.string(), a, b, c);
    return present == 3;
  };
  const auto vectors = [&](const char* a, const char* b, const char* c) {
    std::vector<Vec3> out(table.rows(), Vec3::Zero());
    if (!group(a, b, c)) return out;
    const auto xs = table.numbers(a), ys = table.numbers(b), zs = table.numbers(c);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = Vec3(xs[k], ys[k], zs[k]);
    return out;
  };
  Snapshot s;
  s.positions = vectors("x", "y", "z");
  if (!table.has_column("x")) fail("'{}': missing the columns x,y,z", file.string());
  s.radii = table.numbers("radius");
  s.velocities = vectors("vx", "vy", "vz");
  s.angular_velocities = vectors("wx", "wy", "wz");
  if (table.has_column("mass")) {
    s.masses = table.numbers("mass");
  } else {
    if (default_density && (!(*default_density > 0.0) || !std::isfinite(*default_density)))
      fail("the grain density must be positive, got {}", *default_density);
    s.has_masses = default_density.has_value();
    for (const double r : s.radii)
      s.masses.push_back(default_density.value_or(1.0) * 4.0 / 3.0 * std::numbers::pi * r * r * r);
  }
  const auto integers = [&](const char* column, std::int64_t first, bool step) {
    std::vector<std::int64_t> out(table.rows());
    const auto index = table.find_column(column);
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (!index) {
        out[k] = first + (step ? static_cast<std::int64_t>(k) : 0);
        continue;
      }
      const double value = table.number(k, *index);
      if (value != std::round(value))
        fail("'{}': line {}, column '{}': expected an integer, found {}", file.string(),
             table.line_of(k), column, value);
      out[k] = static_cast<std::int64_t>(value);
    }
    return out;
  };
  s.ids = integers("id", 0, true);
  for (const std::int64_t kind : integers("kind", 0, false))
    s.kinds.push_back(static_cast<ParticleKind>(kind));
  if (table.has_column("time") && table.rows() > 0) {
    const std::vector<double> times = table.numbers("time");
    s.time = times.front();
    for (std::size_t k = 0; k < times.size(); ++k)
      if (times[k] != s.time)
        fail("'{}': line {}: a snapshot has one time, but the column 'time' changes ({} vs {})",
             file.string(), table.line_of(k), times[k], s.time);
  }
  return s;
}

}  // namespace

std::filesystem::path contacts_path(const std::filesystem::path& vtp) {
  std::filesystem::path contacts = vtp;
  contacts.replace_filename(vtp.stem().string() + "_contacts.vtp");
  return contacts;
}

void write_snapshot(const std::filesystem::path& vtp, const Snapshot& snapshot) {
  check_sizes(snapshot);
  std::vector<std::int32_t> kinds;
  kinds.reserve(snapshot.kinds.size());
  for (const ParticleKind kind : snapshot.kinds) kinds.push_back(static_cast<std::int32_t>(kind));
  write_point_cloud(
      vtp, snapshot.time, snapshot.positions, R"(Scalars="radius" Vectors="velocity")",
      [&](VtkAppendedData& data) {
        // One statement per array: the appended blocks follow the order of the add() calls.
        std::string elements =
            indented(data.add("radius", std::span<const double>(snapshot.radii)));
        elements += indented(data.add("mass", std::span<const double>(snapshot.masses)));
        elements += indented(data.add("velocity", flat(snapshot.velocities), 3));
        elements += indented(data.add("angular_velocity", flat(snapshot.angular_velocities), 3));
        elements += indented(data.add("id", std::span<const std::int64_t>(snapshot.ids)));
        elements += indented(data.add("kind", std::span<const std::int32_t>(kinds)));
        return elements;
      });
  if (snapshot.has_contacts) write_contacts(contacts_path(vtp), snapshot);
}

Snapshot read_snapshot(const std::filesystem::path& file, std::optional<double> default_density) {
  const std::string extension = file.extension().string();
  Snapshot snapshot;
  if (extension == ".vtp") {
    snapshot = read_vtp(file);
  } else if (extension == ".csv") {
    snapshot = read_particle_csv(file, default_density);
  } else {
    fail("'{}': a snapshot is a .vtp (written by gdrag) or a particle .csv", file.string());
  }
  validate(snapshot, file);
  return snapshot;
}

void write_pvd(const std::filesystem::path& pvd,
               const std::vector<std::pair<double, std::string>>& frames) {
  write_file_atomically(pvd, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << R"(<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">)"
        << "\n"
        << "  <Collection>\n";
    for (const auto& [time, file] : frames)
      out << fmt::format(R"(    <DataSet timestep="{}" group="" part="0" file="{}"/>)", time,
                         xml_escape(file))
          << "\n";
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace gdrag::io
