#pragma once
// A plain simulation for the command tests: 12 × 12 × 12 grains on a lattice 0.2 mm apart, each
// with its own small velocity, falling onto the floor of a square box at 1 g, so that contacts
// form and break throughout; dt 1e-5 s. The packing goes to `packing`, beside the config.
#include <filesystem>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "support/test_support.hpp"

namespace gdrag::test {

// `simulation`, `material` and `output`: more keys of [simulation] (the duration at least), of
// the material and of [output].
inline std::string plain_lattice_config(const std::filesystem::path& packing,
                                        const std::string& simulation, const std::string& material,
                                        const std::string& output) {
  std::string csv = "x,y,z,radius,vx,vy,vz\n";
  int k = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int l = 0; l < 12; ++l, ++k)
        csv += fmt::format("{},{},{},0.0016,{},{},{}\n", -0.0198 + 0.0036 * i, -0.0198 + 0.0036 * j,
                           0.002 + 0.0036 * l, 0.01 * ((k * 7) % 11 - 5), 0.01 * ((k * 5) % 13 - 6),
                           -0.02 * ((k * 3) % 7));
  write_text(packing, csv);
  std::string walls;
  for (const auto& [point, normal] : {std::pair{"0, 0, 0", "0, 0, 1"},
                                      {"-0.022, 0, 0", "1, 0, 0"},
                                      {"0.022, 0, 0", "-1, 0, 0"},
                                      {"0, -0.022, 0", "0, 1, 0"},
                                      {"0, 0.022, 0", "0, -1, 0"}})
    walls +=
        fmt::format("[[walls]]\ntype = \"plane\"\npoint = [{}]\nnormal = [{}]\nmaterial = \"pp\"\n",
                    point, normal);
  return fmt::format(
      "[simulation]\ndt = 1e-5\n{}[gravity]\nvector = [0, 0, -9.81]\n"
      "[[materials]]\nname = \"pp\"\ndensity = 900\nyoungs_modulus = 5e6\npoisson_ratio = 0.3\n"
      "restitution = 0.4\nfriction = 0.5\n{}{}[bed]\nfrom = \"{}\"\nmaterial = \"pp\"\n"
      "[output]\n{}\n",
      simulation, material, walls, packing.filename().string(), output);
}

}  // namespace gdrag::test
