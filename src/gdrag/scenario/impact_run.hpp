#pragma once
// `gdrag run` of an impact config: prepare the bed (or load it from a checkpoint), relax it at
// the impact's gravity, launch the projectile, and write DIR/trajectory.csv + .json,
// DIR/prepared.gdck and DIR/relaxed.gdck, VTK snapshots (DIR/impact.pvd) and DIR/summary.json.
#include <filesystem>
#include <optional>
#include <vector>

#include "gdrag/dem/engine.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/bed_metrics.hpp"
#include "gdrag/scenario/gravity_protocol.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/impact_stage.hpp"
#include "gdrag/scenario/progress.hpp"
#include "gdrag/scenario/run.hpp"

namespace gdrag::scenario {

struct ImpactRunOptions {
  std::filesystem::path out_dir;
  int threads = 0;                                       // 0: OpenMP's default
  std::optional<std::filesystem::path> from_checkpoint;  // replaces the config's bed
  Progress::Mode progress = Progress::Mode::off;
  // Continue the interrupted run in out_dir from its newest checkpoint (impact.gdck, else the
  // last bed checkpoint it wrote): its outputs come out as the uninterrupted run's would.
  bool resume = false;
};

struct ImpactRunResult {
  int threads = 0;
  std::vector<StageReport> stages;  // the ones this run did
  BedMetrics bed;                   // at launch
  std::optional<ImpactOutcome> impact;
  std::vector<std::filesystem::path> checkpoints;  // written
  io::Json summary;
};

ImpactRunResult run_impact(const ImpactSpec& spec, const ImpactRunOptions& options);

// `gdrag bench` of an impact config: from a bed checkpoint (given, or the config's), the bed
// with the projectile launched; without one, the bed as built (deposited or read from its
// file) under the preparation gravity. Runs `warmup` steps untimed, then times `steps`.
BenchResult bench_impact(const ImpactSpec& spec,
                         const std::optional<std::filesystem::path>& from_checkpoint,
                         std::uint64_t steps, std::uint64_t warmup, int threads);

}  // namespace gdrag::scenario
