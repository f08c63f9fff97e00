#include "gdrag/scenario/packing_file.hpp"

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"

namespace gdrag::scenario {

void read_packing_csv(const std::filesystem::path& file, dem::MaterialId material, double density,
                      std::int64_t first_id, dem::ParticleStore& particles) {
  const io::CsvTable table = io::CsvTable::read(file);
  const std::size_t x = table.column_index("x"), y = table.column_index("y"),
                    z = table.column_index("z"), r = table.column_index("radius");
  const auto vx = table.find_column("vx"), vy = table.find_column("vy"),
             vz = table.find_column("vz");
  const bool has_velocity = vx && vy && vz;
  if (!has_velocity && (vx || vy || vz))
    fail("{}: the columns vx,vy,vz go together; some are missing", file.string());
  if (table.rows() == 0) fail("{}: the packing has no rows", file.string());
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const double radius = table.number(row, r);
    if (!(radius > 0))
      fail("{}: line {}: radius must be positive (got {})", file.string(), table.line_of(row),
           radius);
    const Vec3 position(table.number(row, x), table.number(row, y), table.number(row, z));
    const Vec3 velocity =
        has_velocity ? Vec3(table.number(row, *vx), table.number(row, *vy), table.number(row, *vz))
                     : Vec3::Zero();
    particles.add(position, velocity, Vec3::Zero(), radius, density, material,
                  first_id + static_cast<std::int64_t>(row));
  }
}

void write_packing_csv(const std::filesystem::path& file, const dem::ParticleStore& particles) {
  std::vector<std::size_t> order(particles.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return particles.id[a] < particles.id[b]; });
  io::AtomicOutputFile out(file);
  out.stream() << "x,y,z,radius,vx,vy,vz\n";
  fmt::memory_buffer line;
  for (std::size_t k : order) {
    const Vec3& x = particles.position[k];
    const Vec3& v = particles.velocity[k];
    line.clear();
    fmt::format_to(std::back_inserter(line), "{},{},{},{},{},{},{}\n", x.x(), x.y(), x.z(),
                   particles.radius[k], v.x(), v.y(), v.z());
    out.stream().write(line.data(), static_cast<std::streamsize>(line.size()));
  }
  out.commit();
}

}  // namespace gdrag::scenario
