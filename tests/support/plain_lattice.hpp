#pragma once
// A plain simulation for the command tests: 12 × 12 × 12 grains on a lattice 0.2 mm apart, each
// with its own small velocity, falling onto the floor of a square box at 1 g, so that contacts
// form and break throughout; dt 1e-5 s. The packing goes to `packing`, beside the config.
#include <filesystem>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "gdrag/io/json_file.hpp"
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

// The outputs of a plain run against a reference: particles.csv byte for byte, summary.json but
// for what the clock and the machine give (wall time, rate, threads, ranks), and no checkpoint or
// unfinished file left.
inline void expect_same_plain_outputs(const std::filesystem::path& reference,
                                      const std::filesystem::path& run) {
  auto without_clock = [](io::Json j) {
    for (const char* key : {"wall_time", "particle_steps_per_second", "threads", "ranks"})
      j.erase(key);
    return j;
  };
  EXPECT_TRUE(read_text(run / "particles.csv") == read_text(reference / "particles.csv"))
      << "particles.csv differs";
  EXPECT_EQ(without_clock(io::read_json(run / "summary.json")).dump(1),
            without_clock(io::read_json(reference / "summary.json")).dump(1));
  for (const char* name : {"run.gdck", "run.previous.gdck", "particles.csv.partial"})
    EXPECT_FALSE(std::filesystem::exists(run / name)) << name << " left after the run ended";
}

}  // namespace gdrag::test
