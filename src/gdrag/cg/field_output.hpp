#pragma once
// Writing coarse-grained fields: VTK ImageData (.vti, ParaView) and CSV, both atomically.
//
// CSV columns, in order: the node coordinates (x,y,z or r,z), volume_fraction, density,
// velocity_<c> for c in (x,y,z) or (r,theta,z), kinetic_stress_<ab> (symmetric: xx,xy,xz,yy,yz,zz
// or rr,rtheta,rz,thetatheta,thetaz,zz), then, when the snapshot had contacts, the nine
// contact_stress_<ab> (row a, column b; not symmetric in general).
// The .vti holds the same fields as point data (vectors of 3, tensors of 9, row-major); the
// axisymmetric grid is an image with x = r, one node in y, z = z.
#include <filesystem>
#include <string>
#include <vector>

#include "gdrag/cg/fields.hpp"

namespace gdrag::cg {

// The columns of write_fields_csv: coordinates, volume_fraction, density (with masses),
// velocity, kinetic stress (with masses), contact stress (with contacts).
std::vector<std::string> field_csv_header(const Grid& grid, bool has_mass, bool has_contact_stress);
void write_fields_csv(const std::filesystem::path& csv, const Fields& fields);
void write_fields_vti(const std::filesystem::path& vti, const Fields& fields);

}  // namespace gdrag::cg
