#pragma once
// The calibration file: which grain parameters to vary over which ranges, which measured
// quantities their simulated impacts must reproduce, and how many impacts may be spent. See
// docs/calibration.md for the format; paths in it are relative to its folder.
//
//   base = "impact.toml"      the impact config every run starts from
//   runs = 40                 the budget of impacts
//   [[parameter]] key = "materials[0].friction", range = [0.3, 0.9]
//   [[target]] quantity = "cgd", value = 1.22, error = 0.01, v0 = 1.5, gravity = 0
//   [[target]] fit = "measured/FIT.json", quantity = "cgd"
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gdrag/io/config_override.hpp"

namespace gdrag::calibration {

struct Parameter {
  std::string key;  // any key `--set` takes
  double low = 0.0, high = 0.0;
  // Whether the bed depends on it: every key but the projectile's and the outputs' shapes the
  // bed (a grain's friction changes how it settles), so only those reuse a bed.
  bool shapes_bed = true;
};

enum class Quantity { cgd, kappa, stress_slope, depth };

struct Target {
  Quantity quantity = Quantity::cgd;
  double value = 0.0, error = 0.0;
  double v0 = 0.0;            // m/s, the launch speed of the impact that measures it
  double gravity = 0.0;       // m/s², magnitude
  std::filesystem::path fit;  // the measured FIT.json it came from; empty: given as numbers
  std::string name;           // "cgd at v0 = 1.5 m/s, g = 0 m/s²", for tables and messages
  std::string column;         // "cgd_v1.5_g0", for CSV headers
};

struct CalibrationSpec {
  std::filesystem::path file;
  std::filesystem::path base_config;
  int runs = 0;          // impacts, at most
  int initial_sets = 0;  // sets of the space-filling start before the surrogate leads
  std::vector<Parameter> parameters;
  std::vector<Target> targets;
  std::vector<io::ConfigOverride> common_overrides;  // [set]: every preparation and run
  double earth_gravity = 9.81;                       // m/s² per g̃, for folder names
  std::string v0_key = "projectile.v0";
  std::string gravity_key = "gravity.vector";
  int jobs = 1;
  int threads = 0;  // all jobs together; 0: all cores
};

const char* quantity_name(Quantity quantity);

// The distinct impacts every parameter set needs: (v0, gravity), sorted.
std::vector<std::pair<double, double>> impacts_per_set(const CalibrationSpec& spec);

// Reads and checks the file, the base config with every parameter at both ends of its range
// (an unknown key or a value the config refuses is named now, before any run), each target
// (a quantity no impact of it can measure, such as κ at g = 0, is refused) and the budget.
CalibrationSpec read_calibration(const std::filesystem::path& file);
CalibrationSpec parse_calibration(const std::string& text, const std::filesystem::path& file);

}  // namespace gdrag::calibration
