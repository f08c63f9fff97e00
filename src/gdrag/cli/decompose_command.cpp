// `gdrag decompose CONFIG --ranks 16,64,256`: how an impact config's bed would split over that
// many ranks (slabs, the engine's; columns and blocks for comparison), ghosts and imbalance,
// and the step time a cost model expects on a stated network (dem/split_study.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/cli/impact_report.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/dem/split_study.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "gdrag/scenario/deposition.hpp"
#include "gdrag/scenario/impact_spec.hpp"

namespace gdrag::cli {
namespace {

struct Grains {
  std::vector<Vec3> positions;
  double largest_radius = 0.0, smallest_radius = 0.0;
};

// The bed's grains: the checkpoint's, else as the config builds them (placed by its
// deposition or read from its file), without an engine.
Grains bed_grains(const scenario::ImpactSpec& spec, const std::optional<std::string>& from) {
  Grains g;
  g.smallest_radius = INFINITY;
  auto add = [&](const Vec3& x, double r) {
    g.positions.push_back(x);
    g.largest_radius = std::max(g.largest_radius, r);
    g.smallest_radius = std::min(g.smallest_radius, r);
  };
  if (from || spec.bed.source == scenario::BedSpec::Source::checkpoint) {
    const scenario::Checkpoint c =
        scenario::read_checkpoint(from ? std::filesystem::path(*from) : spec.bed.file);
    const dem::ParticleStore& p = c.engine.particles();
    for (std::uint32_t k = 0; k < c.engine.grain_count(); ++k) add(p.position[k], p.radius[k]);
  } else if (spec.bed.source == scenario::BedSpec::Source::deposition) {
    for (const scenario::DepositedGrain& d :
         scenario::deposit_grains(spec.bed.deposition, spec.simulation.seed))
      add(d.position, d.radius);
  } else {
    const dem::ParticleStore& p = spec.simulation.particles;
    for (std::size_t k = 0; k < p.size(); ++k) add(p.position[k], p.radius[k]);
  }
  if (g.positions.empty()) fail("the bed has no grains to split");
  return g;
}

}  // namespace

void add_decompose_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "decompose",
      "How a bed would split over MPI ranks: ghosts, imbalance and the step time to expect");
  struct Options {
    std::string config;
    std::optional<std::string> from;
    std::vector<int> ranks{16, 32, 64, 128, 256, 512, 1024};
    std::vector<std::string> layouts{"slabs", "columns", "blocks"};
    dem::Network network;
    std::uint64_t steps = 0;
    std::string json;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  command->add_option("config", o->config, "An impact config (its bed is split)")->required();
  command->add_option("--from", o->from, "A bed checkpoint to split instead of building the bed");
  command->add_option("--ranks", o->ranks, "Rank counts")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--layouts", o->layouts, "slabs (what the engine runs), columns, blocks")
      ->delimiter(',')
      ->check(CLI::IsMember({"slabs", "columns", "blocks"}))
      ->capture_default_str();
  command->add_option("--rate", o->network.rate_per_core, "Particle-steps/s of one core")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--latency", o->network.latency, "Seconds a message (assumed: InfiniBand)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--bandwidth", o->network.bandwidth, "Bytes/s (assumed: InfiniBand HDR)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--steps", o->steps,
                      "Steps of the run to time (default: the full-scale impact's 18,494)");
  command->add_option("--json", o->json, "Also write the table as JSON to this file");
  add_override_option(*command, o->overrides);
  set_action(*command, [o] {
    const io::ConfigDocument document = load_config(o->config, o->overrides);
    if (!scenario::is_impact_config(document))
      fail("{}: not an impact config (decompose splits an impact's bed)", o->config);
    const scenario::ImpactSpec spec = scenario::read_impact_spec(document);
    document.root().reject_unknown_keys();
    const Grains grains = bed_grains(spec, o->from);
    const double skin = spec.simulation.engine.skin > 0 ? spec.simulation.engine.skin
                                                        : 0.2 * grains.smallest_radius;
    const dem::CellCounts counts = dem::count_cells(grains.positions, grains.largest_radius, skin);
    // The full-scale µg impact's steps at dt = 1e-5 s (docs/parallel.md).
    const std::uint64_t steps = o->steps > 0 ? o->steps : 18'494;
    const double one_core = static_cast<double>(counts.total) / o->network.rate_per_core * steps;
    fmt::print(
        "gdrag decompose: {} grains in {} × {} × {} cells of {:.2f} mm; network {:.2g} s a "
        "message, {:.3g} GB/s; one core {:.3g} particle-steps/s ({:.0f} s for {} steps)\n",
        counts.total, counts.cells[0], counts.cells[1], counts.cells[2], 1e3 * counts.cell_size,
        o->network.latency, o->network.bandwidth / 1e9, o->network.rate_per_core, one_core, steps);
    fmt::print("{:>8} {:>6} {:>14} {:>10} {:>9} {:>9} {:>9} {:>5} {:>10} {:>10} {:>9} {:>10}\n",
               "layout", "ranks", "parts", "grains", "busiest", "ghosts", "ghosts", "msgs",
               "compute", "comm", "eff.", "run");
    fmt::print("{:>8} {:>6} {:>14} {:>10} {:>9} {:>9} {:>9} {:>5} {:>10} {:>10} {:>9} {:>10}\n", "",
               "", "", "a rank", "/ mean", "/ owned", "max", "max", "s/step", "s/step", "", "s");
    io::Json rows = io::Json::array();
    for (const std::string& name : o->layouts) {
      const dem::SplitLayout layout = name == "slabs"     ? dem::SplitLayout::slabs
                                      : name == "columns" ? dem::SplitLayout::columns
                                                          : dem::SplitLayout::blocks;
      for (const dem::SplitStudy& s : dem::study_splits(counts, layout, o->ranks)) {
        const int ranks = s.ranks;
        const dem::StepCost cost = dem::step_cost(s, o->network);
        const double ideal = counts.total / o->network.rate_per_core / ranks;
        const double efficiency = ideal / cost.total();
        fmt::print(
            "{:>8} {:>6} {:>14} {:>10.0f} {:>9.3f} {:>9.3f} {:>9.3f} {:>5} {:>10.3g} {:>10.3g} "
            "{:>9.2f} {:>10.1f}\n",
            name, ranks, fmt::format("{}×{}×{}", s.parts[2], s.parts[1], s.parts[0]), s.mean_owned,
            s.imbalance(), s.ghosts_per_owned(), s.most_ghosts_per_owned, s.most_neighbors,
            cost.compute, cost.communication, efficiency, cost.total() * steps);
        rows.push_back({{"layout", name},
                        {"ranks", ranks},
                        {"parts_slowest_first", {s.parts[2], s.parts[1], s.parts[0]}},
                        {"mean_owned", s.mean_owned},
                        {"most_owned", s.most_owned},
                        {"fewest_owned", s.fewest_owned},
                        {"empty_ranks", s.empty_ranks},
                        {"busiest_over_mean", s.imbalance()},
                        {"ghosts_over_owned", s.ghosts_per_owned()},
                        {"most_ghosts_over_owned", s.most_ghosts_per_owned},
                        {"most_neighbors", s.most_neighbors},
                        {"most_ghost_bytes_per_step", s.most_bytes},
                        {"compute_seconds_per_step", cost.compute},
                        {"communication_seconds_per_step", cost.communication},
                        {"efficiency", efficiency},
                        {"run_seconds", cost.total() * steps}});
      }
    }
    if (!o->json.empty())
      io::write_json(o->json, {{"grains", counts.total},
                               {"cells", {counts.cells[0], counts.cells[1], counts.cells[2]}},
                               {"cell_size", counts.cell_size},
                               {"rate_per_core", o->network.rate_per_core},
                               {"latency", o->network.latency},
                               {"bandwidth", o->network.bandwidth},
                               {"steps", steps},
                               {"ghost_work", dem::kGhostWork},
                               {"splits", rows}});
  });
}

}  // namespace gdrag::cli
