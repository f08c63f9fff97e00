#pragma once
// Named materials for [[materials]] preset = "...": the paper's EPP beads. Every value of a
// preset can be overridden in the same table.
#include <string>

#include "gdrag/dem/material.hpp"
#include "gdrag/io/config.hpp"

namespace gdrag::scenario {

// The packing fraction that turns the published bulk densities into grain densities (reference
// §1: φ ≈ 0.60 after air fluidisation).
inline constexpr double kPresetPackingFraction = 0.6;

// The preset named `name` (its name field left empty), or a UserError at `table`'s "preset" key
// listing the known ones.
dem::Material material_preset(const std::string& name, const io::ConfigTable& table);

}  // namespace gdrag::scenario
