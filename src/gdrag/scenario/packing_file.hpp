#pragma once
// Packings made elsewhere: a CSV with columns x,y,z,radius and optionally vx,vy,vz (SI).
#include <filesystem>

#include "gdrag/dem/particles.hpp"

namespace gdrag::scenario {

// Appends every row of `file` as a grain of `material` (density from `density`), with ids
// counting up from `first_id`. Errors name the file, line and column.
void read_packing_csv(const std::filesystem::path& file, dem::MaterialId material, double density,
                      std::int64_t first_id, dem::ParticleStore& particles);

}  // namespace gdrag::scenario
