// Shared by the impact-running commands (see impact_report.hpp).
#include "gdrag/cli/impact_report.hpp"

#include <fmt/format.h>

#include "gdrag/analysis/trajectory_analysis.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/config_override.hpp"
#include "gdrag/parallel/communicator.hpp"

namespace gdrag::cli {
namespace {

// The drag coefficient of the trajectory just written, or why there is none.
void print_drag(const std::filesystem::path& trajectory) {
  try {
    const analysis::TrajectoryAnalysis a =
        analysis::analyze_trajectory_file(trajectory, analysis::AnalysisOptions{});
    fmt::print("  drag (gdrag fit): C_gd = {:.3f} ± {:.3f}, gamma = {:.4g} kg/m over {} points\n",
               a.cgd, a.cgd_err, a.fit.gamma, a.fit.points);
  } catch (const UserError& e) {
    fmt::print("  drag: not fitted ({})\n", e.what());
  }
}

}  // namespace

void add_override_option(CLI::App& command, std::vector<std::string>& overrides) {
  command.add_option("--set", overrides, "Override a config value: KEY=VALUE (TOML), repeatable");
}

io::ConfigDocument load_config(const std::string& file, const std::vector<std::string>& overrides) {
  std::vector<io::ConfigOverride> parsed;
  for (const std::string& text : overrides) parsed.push_back(io::parse_override(text));
  return io::ConfigDocument::load(file, parsed);
}

scenario::ImpactRunOptions impact_options(const std::filesystem::path& out_dir, int threads,
                                          const std::string& from, bool quiet, bool resume) {
  scenario::ImpactRunOptions options;
  options.out_dir = out_dir;
  options.threads = threads;
  if (!from.empty()) options.from_checkpoint = from;
  options.progress = quiet ? scenario::Progress::Mode::off : scenario::Progress::detect();
  options.resume = resume;
  return options;
}

void run_impact_and_report(const io::ConfigDocument& document,
                           const scenario::ImpactRunOptions& options, ImpactStages stages) {
  scenario::ImpactSpec spec = scenario::read_impact_spec(document);
  document.root().reject_unknown_keys();
  if (stages == ImpactStages::bed_only) spec.projectile.reset();
  const scenario::ImpactRunResult r = scenario::run_impact(spec, options);
  if (!parallel::Communicator::world().root()) return;  // rank 0 speaks for the run
  const io::Json& s = r.summary;
  const scenario::BedMetrics& bed = r.bed;
  const int ranks = s["ranks"].get<int>();
  fmt::print("gdrag run: {} grains, dt = {:.4g} s, {}{} threads\n", bed.grains,
             s["dt"].get<double>(), ranks > 1 ? fmt::format("{} ranks × ", ranks) : std::string(),
             r.threads);
  for (const scenario::StageReport& stage : r.stages) {
    fmt::print("  {:<7} {:.4g} s simulated in {:.1f} s: {}\n", stage.stage, stage.simulated_time,
               stage.wall_time, stage.ended_by);
    if (stage.details.contains("largest_initial_overlap")) {
      const io::Json& overlap = stage.details["largest_initial_overlap"];
      if (overlap["between"].is_string())
        fmt::print(
            "          the packing's deepest overlap at the start: {:.3g} % of a radius ({})\n",
            100.0 * overlap["fraction_of_radius"].get<double>(),
            overlap["between"].get<std::string>());
    }
  }
  fmt::print(
      "  bed at launch: surface z = {:.4f} m, packing fraction {:.3f}, bulk density {:.1f} "
      "kg/m³, {} contacts\n",
      bed.surface_z, bed.packing_fraction, bed.bulk_density, bed.contacts);
  if (r.impact) {
    const scenario::ImpactOutcome& i = *r.impact;
    fmt::print("  impact: {} after {:.4g} s; penetration {:.4f} m (deepest {:.4f} m)\n",
               scenario::stop_reason_text(i.reason), i.stage.simulated_time, i.final_depth,
               i.max_depth);
    fmt::print("  speeds: v0 = {:.3f} m/s, at first contact {:.3f} m/s, at the end {:.3f} m/s\n",
               spec.projectile->v0, i.contact_speed, i.final_speed);
    print_drag(options.out_dir / "trajectory.csv");
  }
  fmt::print("  {:.1f} s wall time, {:.3g} particle-steps/s; wrote {}/summary.json{}\n",
             s["wall_time"].get<double>(), s["particle_steps_per_second"].get<double>(),
             options.out_dir.string(), r.impact ? ", trajectory.csv/.json" : "");
  for (const auto& checkpoint : r.checkpoints)
    fmt::print("  checkpoint {} (start later runs with --from)\n", checkpoint.string());
}

}  // namespace gdrag::cli
