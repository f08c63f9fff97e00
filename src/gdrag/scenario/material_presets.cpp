#include "gdrag/scenario/material_presets.hpp"

#include <array>

#include <fmt/format.h>

namespace gdrag::scenario {
namespace {

struct Preset {
  const char* name;
  double bulk_density;  // kg/m³, published (reference §1)
};

constexpr std::array<Preset, 2> kPresets{{{"epp-p9230", 30.0}, {"epp-p9270", 70.0}}};

}  // namespace

dem::Material material_preset(const std::string& name, const io::ConfigTable& table) {
  for (const Preset& preset : kPresets) {
    if (name != preset.name) continue;
    dem::Material m;
    m.density = preset.bulk_density / kPresetPackingFraction;  // ρ_p = ρ_b / φ
    m.restitution = 0.4;                                       // the paper's e
    // Not published (reference §1): the project's assumed defaults.
    m.youngs_modulus = 5e6;
    m.poisson_ratio = 0.3;
    m.friction = 0.5;
    m.rolling_friction = 0.0;
    return m;
  }
  std::vector<std::string> names;
  for (const Preset& preset : kPresets) names.emplace_back(preset.name);
  table.fail_at("preset",
                fmt::format("unknown preset '{}' (known: {})", name, fmt::join(names, ", ")));
}

}  // namespace gdrag::scenario
