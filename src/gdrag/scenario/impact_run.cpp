#include "gdrag/scenario/impact_run.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "gdrag/core/error.hpp"
#include "gdrag/core/version.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/snapshot.hpp"
#include "gdrag/io/trajectory.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/checkpoint.hpp"

namespace gdrag::scenario {
namespace {

using Clock = std::chrono::steady_clock;

// How far a bed has come through the gravity protocol.
enum class BedStage { settled, relaxed };

// A bed and what the scenario knows about it: what checkpoints carry beside the engine.
struct PreparedBed {
  explicit PreparedBed(dem::Engine prepared) : engine(std::move(prepared)) {}
  dem::Engine engine;
  BedStage stage = BedStage::settled;
  BedRegion region;
  std::optional<double> floor_z;
  std::string origin_config_hash;
  std::uint64_t seed = 0;
  io::Json history = io::Json::array();  // the stages that made it, oldest first

  io::Json state() const {
    return {{"format", "gdrag bed"},
            {"stage", stage == BedStage::settled ? "settled" : "relaxed"},
            {"gravity", io::vec3_json(engine.settings().gravity)},
            {"region",
             {{"axis_point", io::vec3_json(region.axis_point)},
              {"radius", region.radius},
              {"floor_z", region.floor_z}}},
            {"floor_z", floor_z ? io::Json(*floor_z) : io::Json(nullptr)},
            {"config_hash", origin_config_hash},
            {"config", config_values},
            {"seed", seed},
            {"stages", history}};
  }
  std::map<std::string, std::string> config_values;  // of the run that wrote the checkpoint
};

PreparedBed bed_from_state(const io::Json& s, dem::Engine engine,
                           const std::filesystem::path& file) {
  try {
    if (s.at("format") != "gdrag bed") fail("{}: not a bed checkpoint", file.string());
    PreparedBed bed(std::move(engine));
    bed.stage = s.at("stage") == "relaxed" ? BedStage::relaxed : BedStage::settled;
    const io::Json& region = s.at("region");
    bed.region = {io::vec3_from_json(region.at("axis_point")), region.at("radius").get<double>(),
                  region.at("floor_z").get<double>()};
    if (!s.at("floor_z").is_null()) bed.floor_z = s.at("floor_z").get<double>();
    bed.origin_config_hash = s.at("config_hash").get<std::string>();
    bed.seed = s.at("seed").get<std::uint64_t>();
    bed.history = s.at("stages");
    if (s.contains("config"))
      bed.config_values = s.at("config").get<std::map<std::string, std::string>>();
    return bed;
  } catch (const io::Json::exception& e) {
    fail("{}: the checkpoint's scenario state is incomplete ({})", file.string(), e.what());
  }
}

PreparedBed bed_from_checkpoint(const std::filesystem::path& file) {
  Checkpoint c = read_checkpoint(file);
  return bed_from_state(c.state, std::move(c.engine), file);
}

bool same_material(const dem::Material& a, const dem::Material& b) {
  return a.name == b.name && a.density == b.density && a.youngs_modulus == b.youngs_modulus &&
         a.poisson_ratio == b.poisson_ratio && a.restitution == b.restitution &&
         a.friction == b.friction && a.rolling_friction == b.rolling_friction;
}

// A checkpoint serves a config whose materials and time step are its own.
void check_compatible(const PreparedBed& bed, const ImpactSpec& spec,
                      const std::filesystem::path& file) {
  const auto& mine = spec.simulation.materials.materials();
  const auto& theirs = bed.engine.materials().materials();
  if (mine.size() != theirs.size())
    fail("{}: the checkpoint has {} materials, the config {}", file.string(), theirs.size(),
         mine.size());
  for (std::size_t k = 0; k < mine.size(); ++k)
    if (!same_material(mine[k], theirs[k]))
      fail("{}: material {} ('{}') differs between the checkpoint and the config", file.string(), k,
           mine[k].name);
  const double dt = bed.engine.settings().dt;
  if (spec.simulation.engine.dt > 0 && spec.simulation.engine.dt != dt)
    fail("{}: the checkpoint's time step is {} s, the config's {} s", file.string(), dt,
         spec.simulation.engine.dt);
}

std::filesystem::path checkpoint_source(const ImpactSpec& spec,
                                        const std::optional<std::filesystem::path>& from) {
  if (from) return *from;
  if (spec.bed.source == BedSpec::Source::checkpoint) return spec.bed.file;
  return {};
}

// Launched on several ranks, the engine spreads over them before it takes a step (a loaded
// bed is whole on every rank; a built one comes spread); the stages then see one process's
// bits.
void spread(dem::Engine& engine) {
  const parallel::Communicator& world = parallel::Communicator::world();
  if (world.distributed() && !engine.distributed()) engine.distribute(world);
}

RotatingCheckpoint impact_checkpoints(const std::filesystem::path& dir) {
  return {dir, "impact"};
}
// Inside a bed stage (settling or relaxation).
RotatingCheckpoint stage_checkpoints_in(const std::filesystem::path& dir) {
  return {dir, "stage"};
}

// Brings a bed to the relaxed stage at the impact's gravity: loads or builds it, settles,
// relaxes, and (with an out_dir) saves a checkpoint after each stage it did. With `resume`, a
// bed checkpoint the interrupted run left in out_dir takes the place of the stages it ended.
PreparedBed prepare_bed(const ImpactSpec& spec, const std::optional<std::filesystem::path>& from,
                        const std::filesystem::path& out_dir, Progress& progress,
                        std::vector<StageReport>& stages,
                        std::vector<std::filesystem::path>& checkpoints, bool resume = false) {
  const std::filesystem::path source = checkpoint_source(spec, from);
  std::optional<PreparedBed> bed;
  if (!source.empty()) {
    bed.emplace(bed_from_checkpoint(source));
    check_compatible(*bed, spec, source);
  }
  double impact_dt = bed ? bed->engine.settings().dt : spec.simulation.engine.dt;
  // On --resume: a bed stage under way (stage.gdck) goes on from its checkpoint; else the
  // run's last bed checkpoint takes the place of the stages it ended.
  io::Json stage_under_way;                   // the stage's loop state, or null
  io::Json stage_extra = io::Json::object();  // details of its report known before it began
  if (resume) {
    const bool built_here = source.empty();
    if (std::optional<Checkpoint> c =
            stage_checkpoints_in(out_dir).resume("gdrag stage", spec.simulation.config_values)) {
      const std::filesystem::path file = stage_checkpoints_in(out_dir).newest();
      try {
        const io::Json& state = c->state;
        bed.emplace(bed_from_state(state.at("bed"), std::move(c->engine), file));
        impact_dt = state.at("impact_dt").get<double>();
        for (const io::Json& done : state.at("stages_done"))
          stages.push_back(stage_from_json(done));
        for (const io::Json& name : state.at("checkpoints"))
          checkpoints.push_back(out_dir / name.get<std::string>());
        stage_under_way = state.at("loop");
        stage_extra = state.at("extra");
      } catch (const io::Json::exception& e) {
        fail("{}: the checkpoint's scenario state is incomplete ({})", file.string(), e.what());
      }
    } else {
      // This run's own stages: settling when it built the bed, relaxing unless it began relaxed.
      const bool relaxed_here = !bed || bed->stage == BedStage::settled;
      std::optional<std::filesystem::path> left;
      if (relaxed_here && std::filesystem::exists(out_dir / "relaxed.gdck"))
        left = out_dir / "relaxed.gdck";
      else if (built_here && std::filesystem::exists(out_dir / "prepared.gdck"))
        left = out_dir / "prepared.gdck";
      if (left) {
        bed.emplace(bed_from_checkpoint(*left));
        check_compatible(*bed, spec, *left);
        check_same_config(bed->config_values, spec.simulation.config_values, *left);
        const std::size_t done = (built_here ? 1 : 0) + (bed->stage == BedStage::relaxed ? 1 : 0);
        if (done > bed->history.size()) fail("{}: its stage history is incomplete", left->string());
        for (std::size_t k = bed->history.size() - done; k < bed->history.size(); ++k)
          stages.push_back(stage_from_json(bed->history[k]));
        if (built_here) checkpoints.push_back(out_dir / "prepared.gdck");
        if (bed->stage == BedStage::relaxed) checkpoints.push_back(out_dir / "relaxed.gdck");
      } else if (!std::filesystem::exists(impact_checkpoints(out_dir).newest())) {
        fail(
            "--resume: {} holds no checkpoint of this run to continue from (stage.gdck, "
            "prepared.gdck, relaxed.gdck or impact.gdck); run it without --resume",
            out_dir.string());
      }
    }
  }
  // What this run writes carries its own config.
  if (bed) bed->config_values = spec.simulation.config_values;
  const double preparation_dt = spec.preparation_dt.value_or(impact_dt);
  // A bed stage's checkpoints: the bed, the run's stages so far and the stage's loop state.
  auto stage_checkpoints = [&](const io::Json* resume_state, const io::Json& extra) {
    StageCheckpoints c;
    if (out_dir.empty()) return c;
    c.interval = spec.output.checkpoint_interval;
    c.resume = resume_state;
    c.write = [&, extra](const dem::Engine& engine, const io::Json& loop) {
      io::Json done = io::Json::array(), names = io::Json::array();
      for (const StageReport& r : stages) done.push_back(stage_json(r));
      for (const auto& file : checkpoints) names.push_back(file.filename().string());
      stage_checkpoints_in(out_dir).write({{"format", "gdrag stage"},
                                           {"config", spec.simulation.config_values},
                                           {"bed", bed->state()},
                                           {"impact_dt", impact_dt},
                                           {"stages_done", done},
                                           {"checkpoints", names},
                                           {"extra", extra},
                                           {"loop", loop}},
                                          engine);
    };
    return c;
  };
  const bool settling_under_way =
      !stage_under_way.is_null() && stage_under_way.at("stage") == "settle";
  if (!bed || settling_under_way) {
    if (!bed) {
      if (!spec.region) fail("the bed has no region to measure");
      InitialOverlap overlap;
      bed.emplace(build_bed(spec, &overlap));
      bed->region = *spec.region;
      bed->floor_z = spec.floor_z;
      bed->origin_config_hash = spec.simulation.config_hash;
      bed->config_values = spec.simulation.config_values;
      bed->seed = spec.simulation.seed;
      if (spec.bed.source == BedSpec::Source::file)
        stage_extra["largest_initial_overlap"] = {
            {"fraction_of_radius", overlap.fraction},
            {"between", overlap.between.empty() ? io::Json() : io::Json(overlap.between)}};
      bed->engine.set_time_step(preparation_dt);
    }
    spread(bed->engine);
    stages.push_back(settle_bed(
        bed->engine, spec.bed, progress,
        stage_checkpoints(settling_under_way ? &stage_under_way : nullptr, stage_extra)));
    for (const auto& [key, value] : stage_extra.items()) stages.back().details[key] = value;
    bed->engine.set_time_step(impact_dt);
    bed->history.push_back(stage_json(stages.back()));
    if (!out_dir.empty()) {
      checkpoints.push_back(out_dir / "prepared.gdck");
      write_checkpoint(checkpoints.back(), bed->state(), bed->engine);
      stage_checkpoints_in(out_dir).remove();
    }
  }
  const Vec3 gravity = spec.simulation.engine.gravity;
  if (bed->stage == BedStage::relaxed) {
    if (bed->engine.settings().gravity != gravity)
      fail(
          "{}: the bed was relaxed at gravity [{}] m/s², the config's impact gravity is [{}]; "
          "start from the bed's prepared.gdck instead",
          source.string(), fmt::join(bed->engine.settings().gravity, ", "),
          fmt::join(gravity, ", "));
    spread(bed->engine);
    return std::move(*bed);
  }
  const bool relaxing_under_way =
      !stage_under_way.is_null() && stage_under_way.at("stage") == "relax";
  bed->engine.set_time_step(preparation_dt);
  spread(bed->engine);
  stages.push_back(relax_bed(
      bed->engine, spec.relaxation, spec.bed, bed->region, gravity, progress,
      stage_checkpoints(relaxing_under_way ? &stage_under_way : nullptr, io::Json::object())));
  bed->engine.set_time_step(impact_dt);
  bed->history.push_back(stage_json(stages.back()));
  bed->stage = BedStage::relaxed;
  if (!out_dir.empty()) {
    checkpoints.push_back(out_dir / "relaxed.gdck");
    write_checkpoint(checkpoints.back(), bed->state(), bed->engine);
    stage_checkpoints_in(out_dir).remove();
  }
  return std::move(*bed);
}

// Collective over ranks: rank 0 measures every grain, in one process's order.
BedMetrics measure(const PreparedBed& bed) {
  const dem::AllParticles all(bed.engine);
  BedMetrics m;
  if (all.here()) m = measure_bed(*all, bed.region);
  m = parallel::Communicator::world().broadcast_value(m);
  m.contacts = bed.engine.contact_count();
  return m;
}

}  // namespace

ImpactRunResult run_impact(const ImpactSpec& spec, const ImpactRunOptions& options) {
  ImpactRunResult result;
  result.threads = use_threads(options.threads);
  const parallel::Communicator& world = parallel::Communicator::world();
  // Spread over ranks, rank 0 writes the files and draws the progress.
  if (world.root()) io::ensure_directory(options.out_dir);
  Progress progress(world.root() ? options.progress : Progress::Mode::off);
  const auto start = Clock::now();
  PreparedBed bed = prepare_bed(spec, options.from_checkpoint, options.out_dir, progress,
                                result.stages, result.checkpoints, options.resume);
  result.bed = measure(bed);
  // On --resume, an impact checkpoint of the run continues its impact stage.
  std::optional<ImpactProgress> resumed;
  if (options.resume && spec.projectile) {
    if (std::optional<Checkpoint> c = impact_checkpoints(options.out_dir)
                                          .resume("gdrag impact", spec.simulation.config_values)) {
      const std::filesystem::path file = impact_checkpoints(options.out_dir).newest();
      try {
        resumed = ImpactProgress::from_json(c->state.at("impact"));
      } catch (const io::Json::exception& e) {
        fail("{}: the checkpoint's scenario state is incomplete ({})", file.string(), e.what());
      }
      bed.engine = std::move(c->engine);
      spread(bed.engine);
    }
  }

  io::Json summary{{"version", kVersion},   {"config_hash", spec.simulation.config_hash},
                   {"seed", bed.seed},      {"threads", result.threads},
                   {"ranks", world.size()}, {"dt", bed.engine.settings().dt}};
  if (const auto source = checkpoint_source(spec, options.from_checkpoint); !source.empty())
    summary["from_checkpoint"] = io::relative_to(source, options.out_dir);
  if (spec.projectile) {
    ImpactContext context{spec, bed.region, result.bed, options.out_dir};
    // The newest checkpoint is written whole before the one before it gives way.
    auto write_impact_checkpoint = [&](const dem::Engine& engine, const ImpactProgress& now) {
      impact_checkpoints(options.out_dir)
          .write({{"format", "gdrag impact"},
                  {"config", spec.simulation.config_values},
                  {"impact", now.to_json()}},
                 engine);
    };
    ImpactOutcome& impact = result.impact.emplace(run_impact_stage(
        bed.engine, context, progress, resumed ? &*resumed : nullptr, write_impact_checkpoint));
    result.stages.push_back(impact.stage);
    if (world.root()) {
      io::write_trajectory(options.out_dir / "trajectory.csv", impact.trajectory);
      if (!impact.snapshots.empty())
        io::write_pvd(options.out_dir / "impact.pvd", impact.snapshots);
    }
    // The run is complete: its impact checkpoints have served.
    impact_checkpoints(options.out_dir).remove();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();

  std::uint64_t steps = 0;
  double particle_steps = 0.0;
  io::Json stages = io::Json::array();
  for (const StageReport& s : result.stages) {
    steps += s.steps;
    particle_steps += static_cast<double>(s.steps * s.particles);
    stages.push_back(stage_json(s));
  }
  summary["steps"] = steps;
  summary["wall_time"] = wall;
  summary["particle_steps_per_second"] = wall > 0 ? particle_steps / wall : 0.0;
  summary["stop_reason"] = result.impact ? stop_reason_key(result.impact->reason) : "prepared";
  summary["final_depth"] = result.impact ? io::Json(result.impact->final_depth) : io::Json(nullptr);
  summary["bed"] = bed_metrics_json(result.bed);
  summary["bed"]["floor_z"] = bed.floor_z ? io::Json(*bed.floor_z) : io::Json(nullptr);
  summary["stages"] = stages;
  summary["bed_history"] = bed.history;
  if (result.impact) {
    const ImpactOutcome& i = *result.impact;
    summary["impact"] = {
        {"v0", spec.projectile->v0},     {"contact_speed", i.contact_speed},
        {"final_speed", i.final_speed},  {"final_depth", i.final_depth},
        {"max_depth", i.max_depth},      {"stopped_because", stop_reason_text(i.reason)},
        {"trajectory", "trajectory.csv"}};
  }
  io::Json written = io::Json::array();
  for (const auto& c : result.checkpoints) written.push_back(c.filename().string());
  summary["checkpoints"] = written;
  if (world.root()) io::write_json(options.out_dir / "summary.json", summary);
  result.summary = std::move(summary);
  return result;
}

BenchResult bench_impact(const ImpactSpec& spec,
                         const std::optional<std::filesystem::path>& from_checkpoint,
                         std::uint64_t steps, std::uint64_t warmup, int threads) {
  use_threads(threads);
  if (checkpoint_source(spec, from_checkpoint).empty()) {
    // No prepared bed: the bed as built, under the preparation gravity at the preparation
    // step (the settling's first steps). A bed of millions of grains is timed so without the
    // hours its preparation takes.
    dem::Engine engine = build_bed(spec);
    engine.set_time_step(spec.preparation_dt.value_or(spec.simulation.engine.dt));
    spread(engine);
    return bench_engine(engine, steps, warmup);
  }
  Progress quiet(Progress::Mode::off);
  std::vector<StageReport> stages;
  std::vector<std::filesystem::path> none;
  // prepare_bed() leaves the engine spread over the ranks.
  PreparedBed bed = prepare_bed(spec, from_checkpoint, {}, quiet, stages, none);
  if (spec.projectile) launch_projectile(bed.engine, spec, bed.region);
  return bench_engine(bed.engine, steps, warmup);
}

}  // namespace gdrag::scenario
