#pragma once
// The particle snapshot: every particle's state at one instant (and, optionally, every contact
// with its force), as the DEM engine writes it and `gdrag cg` reads it.
//
// On disk it is VTK XML PolyData (ParaView opens it): STEM.vtp holds the particles (points =
// centres; PointData radius, mass, velocity, angular_velocity, id, kind; FieldData TimeValue) and,
// with contacts, STEM_contacts.vtp beside it holds one point per contact (PointData ids = i, j and
// force = force on i from j). Data are appended raw binary, so values round-trip bit for bit.
// A particle CSV (x,y,z,radius[,vx,vy,vz][,mass][,id][,kind]) is read too.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gdrag/core/vec.hpp"

namespace gdrag::io {

struct SnapshotContact {
  std::int64_t i = 0, j = 0;  // particle ids; j < 0 means wall number (-1 - j)
  Vec3 point = Vec3::Zero();  // contact point
  Vec3 force = Vec3::Zero();  // force on i from j (normal + tangential)
};

enum class ParticleKind : std::int32_t { grain = 0, projectile = 1 };

struct Snapshot {
  double time = 0.0;
  std::vector<std::int64_t> ids;
  std::vector<Vec3> positions, velocities, angular_velocities;
  std::vector<double> radii, masses;
  std::vector<ParticleKind> kinds;
  // False for a particle CSV read without masses: `masses` then holds the volumes (a unit
  // density), so that mass-weighted means are the volume-weighted ones of equally dense grains.
  bool has_masses = true;
  bool has_contacts = false;
  std::vector<SnapshotContact> contacts;
};

// "dir/STEM.vtp" -> "dir/STEM_contacts.vtp".
std::filesystem::path contacts_path(const std::filesystem::path& vtp);

// Writes STEM.vtp and, with has_contacts, STEM_contacts.vtp, each atomically. The per-particle
// vectors must all have one entry per particle.
void write_snapshot(const std::filesystem::path& vtp, const Snapshot& snapshot);

// Reads a .vtp written by write_snapshot (with its _contacts.vtp when present) or a particle
// CSV. A CSV without a mass column takes `default_density` (kg/m³) to give every particle the
// mass of a solid sphere; without one its snapshot has no masses (has_masses). A UserError names
// the file and what is wrong.
Snapshot read_snapshot(const std::filesystem::path& file,
                       std::optional<double> default_density = {});

// A ParaView time series: (time, file relative to the .pvd) pairs, written atomically.
void write_pvd(const std::filesystem::path& pvd,
               const std::vector<std::pair<double, std::string>>& frames);

}  // namespace gdrag::io
