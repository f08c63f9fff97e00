#include "gdrag/scenario/packing_file.hpp"

#include "gdrag/core/error.hpp"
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

}  // namespace gdrag::scenario
