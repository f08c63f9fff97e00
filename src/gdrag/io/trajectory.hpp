#pragma once
// The trajectory currency: one projectile's path as TRAJ.csv + TRAJ.json, the same schema whether
// it came from a simulation, an IMU reconstruction or a camera track, so that every analysis runs
// on all three.
//
// CSV columns (lab frame, z up, SI): time,x,y,z, then as available
//   vx,vy,vz  ax,ay,az  fx,fy,fz (force of grains and walls on it)  wx,wy,wz  qw,qx,qy,qz
// Position is required; each other group is present whole or not at all.
// JSON sidecar keys: mass, diameter, bulk_density, gravity (m/s², magnitude), surface_z,
// floor_z, v0; any of them may be null or absent, and other keys are kept as they are.
#include <filesystem>
#include <optional>
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::io {

struct TrajectorySample {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
  Vec3 force = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

// Which column groups a trajectory carries.
struct TrajectoryFields {
  bool velocity = true;
  bool acceleration = true;
  bool force = true;
  bool angular_velocity = true;
  bool orientation = true;
};

struct TrajectoryMeta {
  std::optional<double> mass;          // kg
  std::optional<double> diameter;      // m
  std::optional<double> bulk_density;  // kg/m³ of the bed
  std::optional<double> gravity;       // m/s², magnitude, pointing to −z
  std::optional<double> surface_z;     // bed surface height, m
  std::optional<double> floor_z;       // container floor height, m
  std::optional<double> v0;            // impact speed, m/s
  Json extra = Json::object();         // any other keys, kept on a round trip
};

struct Trajectory {
  std::vector<TrajectorySample> samples;
  TrajectoryFields fields;
  TrajectoryMeta meta;
};

// The sidecar of "dir/name.csv" is "dir/name.json".
std::filesystem::path sidecar_path(const std::filesystem::path& csv);

// Reads the CSV and, when it exists, its sidecar. Errors name the file, column and line; times
// must increase strictly.
Trajectory read_trajectory(const std::filesystem::path& csv);
// Writes the CSV (only the present column groups) and the sidecar, each atomically.
void write_trajectory(const std::filesystem::path& csv, const Trajectory& trajectory);

TrajectoryMeta meta_from_json(const Json& json, const std::string& source);
Json meta_to_json(const TrajectoryMeta& meta);

}  // namespace gdrag::io
