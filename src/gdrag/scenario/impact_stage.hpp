#pragma once
// The impact: the projectile is added just above the bed and launched, then the run goes on
// until it rests, reaches d/2 above the floor, or the time limit. Observers record its
// trajectory (the project's trajectory currency) and VTK snapshots of the whole state.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gdrag/dem/engine.hpp"
#include "gdrag/io/snapshot.hpp"
#include "gdrag/io/trajectory.hpp"
#include "gdrag/scenario/bed_metrics.hpp"
#include "gdrag/scenario/gravity_protocol.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/progress.hpp"

namespace gdrag::scenario {

// Why the impact stage ended.
enum class StopReason { rest, floor, time_limit };
std::string stop_reason_text(StopReason reason);
// Short names for summary.json: "rest", "floor", "time_limit".
std::string stop_reason_key(StopReason reason);

// The activity settings from the launch on: the config's, with the quiet speed at most
// `quiet_fraction` of the launch speed (a slow impact's disturbance is slow too).
dem::ActivitySettings activity_at_launch(const ImpactSpec& spec);

// Adds the spec's projectile to the prepared bed, `gap` above the highest grain under it,
// moving with v0 along its direction (and sets the impact's skin, if any); returns its id.
std::int64_t launch_projectile(dem::Engine& engine, const ImpactSpec& spec,
                               const BedRegion& region);

struct ImpactOutcome {
  StopReason reason = StopReason::time_limit;
  StageReport stage;
  io::Trajectory trajectory;
  double final_depth = 0.0;  // depth of the projectile's lowest point below the surface, m
  double max_depth = 0.0;
  double contact_speed = 0.0;  // speed when it first touched a grain, m/s
  double final_speed = 0.0;
  std::vector<std::pair<double, std::string>> snapshots;  // (time, file relative to out_dir)
};

// How far the impact stage has come: what a checkpoint holds beside the engine, so that the
// stage continues from it exactly as it would have gone on.
struct ImpactProgress {
  std::int64_t projectile_id = 0;
  double launch_time = 0.0;  // the engine's clock at launch, s
  std::uint64_t steps = 0;
  std::uint64_t rebuilds_before = 0;  // the engine's rebuild count at launch
  double wall_time = 0.0;             // wall seconds of the stage so far
  bool touched = false;               // the projectile has touched a grain
  std::optional<double> rest_since;   // slower than rest_speed since then (stage time)
  double max_depth = 0.0, contact_speed = 0.0;
  // Adaptive activity: frozen grains summed over the trajectory's samples, and their number.
  double frozen_sum = 0.0;
  std::uint64_t frozen_samples = 0;
  std::vector<io::TrajectorySample> samples;
  std::vector<std::pair<double, std::string>> snapshots;

  io::Json to_json() const;
  // Throws io::Json's exceptions on a missing or mistyped key.
  static ImpactProgress from_json(const io::Json& json);
};

// Called between steps when a checkpoint is due (the grains' velocities are whole then).
using ImpactCheckpointWriter = std::function<void(const dem::Engine&, const ImpactProgress&)>;

struct ImpactContext {
  const ImpactSpec& spec;
  BedRegion region;
  BedMetrics bed;  // at launch
  std::filesystem::path out_dir;
};

// Runs the impact stage on an engine holding the prepared bed; writes snapshots under
// out_dir/snapshots (when asked) but not the trajectory (the caller writes it).
// With `resume`, the engine holds the stage's state at that progress (a checkpoint's) and the
// stage goes on from there. With a writer and output.checkpoint_interval > 0, it is called
// each time that many wall seconds have passed since the last call (or the start).
ImpactOutcome run_impact_stage(dem::Engine& engine, const ImpactContext& context,
                               Progress& progress, const ImpactProgress* resume = nullptr,
                               const ImpactCheckpointWriter& write_checkpoint = {});

// One snapshot of the engine's state (the particle `projectile_id` marked as the projectile).
io::Snapshot snapshot_of(const dem::Engine& engine, std::optional<std::int64_t> projectile_id,
                         bool with_contacts);

}  // namespace gdrag::scenario
