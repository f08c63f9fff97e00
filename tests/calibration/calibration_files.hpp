#pragma once
// What the calibration tests share: a small impact config (a few hundred EPP grains in a narrow
// cylinder, a 16 mm projectile), a calibration file over it, and a runner that stands in for
// gdrag with a known response: C_gd = 0.9 + 0.6 μ + 0.8 μ_r at g = 0 and twice that at 1 g.
#include <map>
#include <string>

#include <fmt/format.h>

#include "gdrag/analysis/synthetic.hpp"
#include "gdrag/calibration/calibration_spec.hpp"
#include "gdrag/campaign/campaign_runner.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/io/trajectory.hpp"
#include "support/small_impact.hpp"
#include "support/test_support.hpp"

namespace gdrag::calibration::test_support {

// `grains` EPP P9270 grains in a cylinder of `radius`; the projectile at 1.5 m/s, the impact at
// g = 0 for 0.03 s, its trajectory every 0.1 ms and no snapshots.
inline std::string small_impact(int grains = 600, double radius = 0.02) {
  test::SmallImpact s;
  s.grains = grains;
  s.container_radius = radius;
  s.duration = 0.03;
  s.extra = "[output]\ntrajectory_interval = 1e-4\nsnapshot_interval = 0\n";
  return test::small_impact_toml(s);
}

inline constexpr const char* kCalibration = R"(
base = "impact.toml"
runs = 12
initial_sets = 3

[[parameter]]
key = "materials[0].friction"
range = [0.2, 0.9]

[[target]]
quantity = "cgd"
value = 1.272
error = 0.01
gravity = 0
)";

inline CalibrationSpec write_calibration(const test::TempDir& dir,
                                         const std::string& text = kCalibration) {
  test::write_text(dir / "impact.toml", small_impact());
  test::write_text(dir / "calibration.toml", text);
  return read_calibration(dir / "calibration.toml");
}

// The value a run's arguments give a key (--set KEY=VALUE), or `fallback`.
inline double set_value(const campaign::RunJob& run, const std::string& key, double fallback) {
  for (std::size_t i = 0; i + 1 < run.arguments.size(); ++i)
    if (run.arguments[i] == "--set" && run.arguments[i + 1].starts_with(key + "="))
      return std::stod(run.arguments[i + 1].substr(key.size() + 1));
  return fallback;
}

inline double known_cgd(double friction, double rolling, double g_tilde) {
  return (0.9 + 0.6 * friction + 0.8 * rolling) * (g_tilde > 0 ? 2.0 : 1.0);
}

class KnownResponseRunner : public campaign::CampaignRunner {
 public:
  std::string fail_run;  // a label that fails once (a run cut short)
  int runs = 0, beds = 0;

  void prepare_bed(const campaign::BedJob& bed) override {
    ++beds;
    std::filesystem::create_directories(bed.dir);
    test::write_text(bed.checkpoint, "synthetic bed\n");
  }

  void run_impact(const campaign::RunJob& run) override {
    if (run.label == fail_run) {
      fail_run.clear();
      gdrag::fail("run {}: stopped (as asked)", run.label);
    }
    ++runs;
    analysis::SyntheticImpact spec;
    spec.bulk_density = 70.0;
    spec.gravity = run.gravity;
    spec.v0 = run.v0;
    const double cgd = known_cgd(set_value(run, "materials[0].friction", 0.5),
                                 set_value(run, "materials[0].rolling_friction", 0.0), run.g_tilde);
    spec.gamma = analysis::gamma_from_cgd(cgd, spec.bulk_density, spec.diameter);
    spec.kappa = run.g_tilde > 0.0 ? 3.0 : 0.0;
    spec.noise = {1e-5, 0.002, 0.05};
    spec.seed = std::hash<std::string>{}(run.label);
    std::filesystem::create_directories(run.dir);
    io::write_trajectory(run.dir / "trajectory.csv", analysis::synthesize_drag_trajectory(spec));
    io::write_json(run.dir / "summary.json", {{"stop_reason", "rest"}});
  }
};

}  // namespace gdrag::calibration::test_support
