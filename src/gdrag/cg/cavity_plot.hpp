#pragma once
// The picture of a cavity, as in the paper's insets: φ on the (r, z) plane (mirrored to −r),
// the cavity boundary, the fitted cone and the projectile's outline (PNG or SVG via gnuplot).
#include <filesystem>
#include <vector>

#include "gdrag/cg/cavity.hpp"

namespace gdrag::cg {

void plot_cavity(const Cavity& cavity, const std::vector<std::filesystem::path>& outputs);

}  // namespace gdrag::cg
