#pragma once
// The gravity protocol of the paper's simulations, before the impact: the deposited bed settles
// under the preparation gravity, then relaxes at the impact's gravity. Each stage ends at its
// own criterion and says which one ended it.
#include <cstdint>
#include <functional>
#include <string>

#include "gdrag/dem/engine.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/bed_metrics.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/progress.hpp"

namespace gdrag::scenario {

// Simulated time between checks of a stage's criteria (*assumed*: short next to every stage,
// long next to a step, so the checks cost nothing).
inline constexpr double kCheckInterval = 1e-3;

// The whole number of steps (at least one) that lasts `interval` seconds.
std::uint64_t steps_for(double interval, double dt);

struct StageReport {
  std::string stage;     // "settle", "relax", "impact"
  std::string ended_by;  // why it ended, in words
  std::uint64_t steps = 0;
  double simulated_time = 0.0;
  double wall_time = 0.0;
  std::size_t particles = 0;
  io::Json details = io::Json::object();
};

io::Json stage_json(const StageReport& report);
// The report that stage_json() wrote (a resumed run's earlier stages); throws io::Json's
// exceptions on a missing key.
StageReport stage_from_json(const io::Json& json);

// The engine of a freshly built bed (deposited or read from a file), under the preparation
// gravity. The deposition uses the spec's seed. A packing file may overlap by up to
// kSettledOverlap; `deepest`, if given, receives its deepest overlap. Launched on several
// ranks, rank 0 builds the bed and the engine comes back spread, each rank holding its piece
// (Engine::spread_from); every rank calls it.
dem::Engine build_bed(const ImpactSpec& spec, InitialOverlap* deepest = nullptr);

// A bed stage's checkpoints. With interval > 0 (wall seconds), write(engine, state) is called
// between two checks once that long has passed since the last call (or the start), and before
// a stop by a signal; `state` is what the stage needs to go on exactly, and given back as
// `resume` (with the engine saved with it) the stage continues from there.
struct StageCheckpoints {
  double interval = 0.0;
  std::function<void(const dem::Engine&, const io::Json&)> write;
  const io::Json* resume = nullptr;
};

// Runs under the preparation gravity until settled (BedSpec) or its time limit.
StageReport settle_bed(dem::Engine& engine, const BedSpec& bed, Progress& progress,
                       const StageCheckpoints& checkpoints = {});

// Runs at `gravity` until the relaxation's duration, or the bed's mean height above the floor
// has grown by `expansion`, or (gravity not zero) it has settled again; then quenches if asked.
StageReport relax_bed(dem::Engine& engine, const RelaxationSpec& relaxation, const BedSpec& bed,
                      const BedRegion& region, const Vec3& gravity, Progress& progress,
                      const StageCheckpoints& checkpoints = {});

}  // namespace gdrag::scenario
