#pragma once
// Packings made elsewhere: a CSV with columns x,y,z,radius and optionally vx,vy,vz (SI).
#include <filesystem>

#include "gdrag/dem/particles.hpp"

namespace gdrag::scenario {

// Appends every row of `file` as a grain of `material` (density from `density`), with ids
// counting up from `first_id`. Errors name the file, line and column.
void read_packing_csv(const std::filesystem::path& file, dem::MaterialId material, double density,
                      std::int64_t first_id, dem::ParticleStore& particles);

// Writes `particles` in id order as such a CSV (x,y,z,radius,vx,vy,vz; every value exact, in
// the shortest form that reads back to the same double), atomically. For exporting a prepared
// bed to another run or another code.
void write_packing_csv(const std::filesystem::path& file, const dem::ParticleStore& particles);

}  // namespace gdrag::scenario
