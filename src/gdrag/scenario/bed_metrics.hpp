#pragma once
// What a prepared bed is: its surface height, packing fraction and bulk density, measured in the
// central part of the container so that the wall's looser first layer does not bias them.
#include <cstdint>
#include <optional>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/particles.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::scenario {

// Where the bed lies: a vertical cylinder (axis through axis_point) above floor_z.
struct BedRegion {
  Vec3 axis_point = Vec3::Zero();
  double radius = 0.0;
  double floor_z = 0.0;
};

// Fraction of the container radius inside which the bed is measured (*assumed*: keeps about two
// grain layers away from the wall of the paper's and the demo's containers).
inline constexpr double kMeasuredRadiusFraction = 0.8;

struct BedMetrics {
  std::size_t grains = 0;
  double surface_z = 0.0;         // median over columns of the highest grain top, m
  double packing_fraction = 0.0;  // grain volume / volume, between floor and surface
  double bulk_density = 0.0;      // grain mass / volume there, kg/m³
  double mean_height = 0.0;       // mean grain centre height above the floor, m
  std::size_t contacts = 0;       // filled in by the caller (the engine counts them)
};

// Measures every particle except the one with `skip_id` (the projectile).
BedMetrics measure_bed(const dem::ParticleStore& particles, const BedRegion& region,
                       std::optional<std::int64_t> skip_id = {});

io::Json bed_metrics_json(const BedMetrics& metrics);

}  // namespace gdrag::scenario
