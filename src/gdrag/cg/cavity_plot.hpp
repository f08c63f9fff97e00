#pragma once
// The picture of a cavity, as in the paper's insets: φ on the (r, z) plane (mirrored to −r),
// the cavity boundary, the fitted cone and the projectile's outline (PNG or SVG via gnuplot).
#include <filesystem>
#include <vector>

#include "gdrag/cg/cavity.hpp"

namespace gdrag::cg {

void plot_cavity(const Cavity& cavity, const std::vector<std::filesystem::path>& outputs);

// The cone over a series: tan(α/2) of each fitted cone (with its error) and the ratio of the
// cavity front's speed to the projectile's between snapshots, against time, with the paper's
// v_f/v = tan(α/2) ≈ 0.2 for reference. Cones fitted on fewer than `min_levels` levels (a cavity
// just opening) are left out.
void plot_cone_series(const std::vector<Cavity>& series, const std::vector<FrontSpeed>& speeds,
                      const std::vector<std::filesystem::path>& outputs,
                      std::size_t min_levels = 20);

}  // namespace gdrag::cg
