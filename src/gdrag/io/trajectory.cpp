#include "gdrag/io/trajectory.hpp"

#include <array>
#include <string>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"

namespace gdrag::io {
namespace {

constexpr std::array<const char*, 7> kMetaKeys = {
    "mass", "diameter", "bulk_density", "gravity", "surface_z", "floor_z", "v0"};

std::optional<double>* meta_field(TrajectoryMeta& meta, std::size_t i) {
  std::array<std::optional<double>*, 7> fields = {
      &meta.mass,    &meta.diameter, &meta.bulk_density, &meta.gravity, &meta.surface_z,
      &meta.floor_z, &meta.v0};
  return fields[i];
}

// Reads a group of columns that must be present together; returns false when none are. A vector
// along z alone (`along_z`: LIGGGHTS' `fix print`, a one-axis camera track) may give only its
// last column, the others then being zero.
bool read_group(const CsvTable& table, const std::vector<std::string>& names,
                std::vector<std::vector<double>>& out, bool along_z = false) {
  std::size_t present = 0;
  for (const auto& name : names) present += table.has_column(name) ? 1 : 0;
  if (present == 0) return false;
  out.clear();
  if (along_z && present == 1 && table.has_column(names.back())) {
    const std::vector<double> zero(table.rows(), 0.0);
    out = {zero, zero, table.numbers(names.back())};
    return true;
  }
  if (present != names.size())
    fail("{}: the columns {} go together{}; some are missing", table.source().string(),
         fmt::join(names, ","), along_z ? fmt::format(" (or {} alone)", names.back()) : "");
  for (const auto& name : names) out.push_back(table.numbers(name));
  return true;
}

}  // namespace

std::filesystem::path sidecar_path(const std::filesystem::path& csv) {
  std::filesystem::path json = csv;
  json.replace_extension(".json");
  return json;
}

TrajectoryMeta meta_from_json(const Json& json, const std::string& source) {
  TrajectoryMeta meta;
  if (!json.is_object()) fail("{}: expected a JSON object", source);
  for (const auto& [key, value] : json.items()) {
    bool known = false;
    for (std::size_t i = 0; i < kMetaKeys.size(); ++i) {
      if (key != kMetaKeys[i]) continue;
      known = true;
      if (value.is_null()) break;
      if (!value.is_number()) fail("{}: '{}' must be a number or null", source, key);
      *meta_field(meta, i) = value.get<double>();
    }
    if (!known) meta.extra[key] = value;
  }
  return meta;
}

Json meta_to_json(const TrajectoryMeta& meta) {
  Json json = Json::object();
  TrajectoryMeta copy = meta;
  for (std::size_t i = 0; i < kMetaKeys.size(); ++i) {
    const auto& field = *meta_field(copy, i);
    json[kMetaKeys[i]] = field ? Json(*field) : Json(nullptr);
  }
  for (const auto& [key, value] : meta.extra.items()) json[key] = value;
  return json;
}

Trajectory read_trajectory(const std::filesystem::path& csv) {
  const CsvTable table = CsvTable::read(csv);
  Trajectory trajectory;
  const std::vector<double> time = table.numbers("time");
  std::vector<std::vector<double>> pos, vel, acc, force, omega, quat;
  if (!read_group(table, {"x", "y", "z"}, pos, true))
    fail("{}: missing the position columns x,y,z (or z alone)", csv.string());
  trajectory.fields.velocity = read_group(table, {"vx", "vy", "vz"}, vel, true);
  trajectory.fields.acceleration = read_group(table, {"ax", "ay", "az"}, acc, true);
  trajectory.fields.force = read_group(table, {"fx", "fy", "fz"}, force, true);
  trajectory.fields.angular_velocity = read_group(table, {"wx", "wy", "wz"}, omega);
  trajectory.fields.orientation = read_group(table, {"qw", "qx", "qy", "qz"}, quat);
  trajectory.samples.resize(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    TrajectorySample& s = trajectory.samples[r];
    s.time = time[r];
    if (r > 0 && !(time[r] > time[r - 1]))
      fail("{}: line {}: time {} does not increase (previous {})", csv.string(), table.line_of(r),
           time[r], time[r - 1]);
    auto vec = [&](const std::vector<std::vector<double>>& g) {
      return Vec3(g[0][r], g[1][r], g[2][r]);
    };
    s.position = vec(pos);
    if (trajectory.fields.velocity) s.velocity = vec(vel);
    if (trajectory.fields.acceleration) s.acceleration = vec(acc);
    if (trajectory.fields.force) s.force = vec(force);
    if (trajectory.fields.angular_velocity) s.angular_velocity = vec(omega);
    if (trajectory.fields.orientation)
      s.orientation = Quat(quat[0][r], quat[1][r], quat[2][r], quat[3][r]);
  }
  const std::filesystem::path json = sidecar_path(csv);
  if (std::filesystem::exists(json))
    trajectory.meta = meta_from_json(read_json(json), json.string());
  return trajectory;
}

void write_trajectory(const std::filesystem::path& csv, const Trajectory& trajectory) {
  const TrajectoryFields& f = trajectory.fields;
  std::vector<std::string> header = {"time", "x", "y", "z"};
  auto add = [&](bool on, std::initializer_list<const char*> names) {
    if (on) header.insert(header.end(), names.begin(), names.end());
  };
  add(f.velocity, {"vx", "vy", "vz"});
  add(f.acceleration, {"ax", "ay", "az"});
  add(f.force, {"fx", "fy", "fz"});
  add(f.angular_velocity, {"wx", "wy", "wz"});
  add(f.orientation, {"qw", "qx", "qy", "qz"});
  write_file_atomically(csv, [&](std::ostream& out) {
    CsvWriter writer(out, header);
    std::vector<double> row;
    for (const TrajectorySample& s : trajectory.samples) {
      row.assign({s.time, s.position.x(), s.position.y(), s.position.z()});
      auto put = [&](bool on, const Vec3& v) {
        if (on) row.insert(row.end(), {v.x(), v.y(), v.z()});
      };
      put(f.velocity, s.velocity);
      put(f.acceleration, s.acceleration);
      put(f.force, s.force);
      put(f.angular_velocity, s.angular_velocity);
      if (f.orientation)
        row.insert(row.end(),
                   {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()});
      writer.row(row);
    }
  });
  write_json(sidecar_path(csv), meta_to_json(trajectory.meta));
}

}  // namespace gdrag::io
