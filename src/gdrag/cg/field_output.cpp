#include "gdrag/cg/field_output.hpp"

#include <fmt/format.h>

#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/io/vtk_xml.hpp"

namespace gdrag::cg {
namespace {

constexpr int kSymmetricPairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};

std::vector<double> row_major(const std::vector<Mat3>& tensors) {
  std::vector<double> flat;
  flat.reserve(9 * tensors.size());
  for (const Mat3& t : tensors)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) flat.push_back(t(a, b));
  return flat;
}

std::vector<double> packed(const std::vector<Vec3>& vectors) {
  std::vector<double> flat;
  flat.reserve(3 * vectors.size());
  for (const Vec3& v : vectors) flat.insert(flat.end(), v.data(), v.data() + 3);
  return flat;
}

}  // namespace

std::vector<std::string> field_csv_header(const Grid& grid, bool has_mass,
                                          bool has_contact_stress) {
  const auto names = grid.component_names();
  std::vector<std::string> header;
  if (grid.geometry == Geometry::axisymmetric) {
    header = {"r", "z"};
  } else {
    header = {"x", "y", "z"};
  }
  header.push_back("volume_fraction");
  if (has_mass) header.push_back("density");
  for (const auto& c : names) header.push_back("velocity_" + c);
  if (has_mass)
    for (const auto& [a, b] : kSymmetricPairs)
      header.push_back("kinetic_stress_" + names[a] + names[b]);
  if (has_contact_stress)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) header.push_back("contact_stress_" + names[a] + names[b]);
  return header;
}

void write_fields_csv(const std::filesystem::path& csv, const Fields& fields) {
  const Grid& grid = fields.grid;
  const std::vector<std::string> header =
      field_csv_header(grid, fields.has_mass, fields.has_contact_stress);
  io::write_file_atomically(csv, [&](std::ostream& out) {
    io::CsvWriter writer(out, header);
    std::vector<double> row;
    for (std::size_t node = 0; node < grid.size(); ++node) {
      row.clear();
      const Vec3 x = grid.node(node);
      if (grid.geometry == Geometry::axisymmetric) {
        row.insert(row.end(), {x.x(), x.z()});
      } else {
        row.insert(row.end(), {x.x(), x.y(), x.z()});
      }
      row.push_back(fields.volume_fraction[node]);
      if (fields.has_mass) row.push_back(fields.density[node]);
      row.insert(row.end(), fields.velocity[node].data(), fields.velocity[node].data() + 3);
      if (fields.has_mass)
        for (const auto& [a, b] : kSymmetricPairs) row.push_back(fields.kinetic_stress[node](a, b));
      if (fields.has_contact_stress)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) row.push_back(fields.contact_stress[node](a, b));
      writer.row(row);
    }
  });
}

void write_fields_vti(const std::filesystem::path& vti, const Fields& fields) {
  const Grid& grid = fields.grid;
  const std::string extent =
      fmt::format("0 {} 0 {} 0 {}", grid.counts[0] - 1, grid.counts[1] - 1, grid.counts[2] - 1);
  const std::vector<double> velocity = packed(fields.velocity);
  const std::vector<double> kinetic = row_major(fields.kinetic_stress);
  const std::vector<double> contact = row_major(fields.contact_stress);
  io::VtkAppendedData data;
  const std::string time_array =
      data.add("TimeValue", std::span(&fields.time, 1), 1, R"(NumberOfTuples="1")");
  std::string arrays = data.add("volume_fraction", fields.volume_fraction) + "\n";
  if (fields.has_mass) arrays += data.add("density", fields.density) + "\n";
  arrays += data.add("velocity", velocity, 3) + "\n";
  if (fields.has_mass) arrays += data.add("kinetic_stress", kinetic, 9) + "\n";
  if (fields.has_contact_stress) arrays += data.add("contact_stress", contact, 9) + "\n";
  io::write_file_atomically(
      vti,
      [&](std::ostream& out) {
        out << "<?xml version=\"1.0\"?>\n" << io::vtk_file_element("ImageData") << "\n";
        out << fmt::format(
            "  <ImageData WholeExtent=\"{}\" Origin=\"{} {} {}\" Spacing=\"{} {} {}\">\n", extent,
            grid.origin.x(), grid.origin.y(), grid.origin.z(), grid.spacing, grid.spacing,
            grid.spacing);
        out << "    <FieldData>\n" << time_array << "\n    </FieldData>\n";
        out << fmt::format("    <Piece Extent=\"{}\">\n", extent);
        out << R"(      <PointData Scalars="volume_fraction" Vectors="velocity")"
            << (fields.has_mass ? R"( Tensors="kinetic_stress">)" : ">") << "\n"
            << arrays << "      </PointData>\n      <CellData>\n      </CellData>\n";
        out << "    </Piece>\n  </ImageData>\n";
        data.write(out);
        out << "</VTKFile>\n";
      },
      true);
}

}  // namespace gdrag::cg
