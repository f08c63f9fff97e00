#include "gdrag/scenario/impact_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "gdrag/core/error.hpp"
#include "gdrag/core/interrupt.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/deposition.hpp"
#include "gdrag/scenario/rank_agreement.hpp"

namespace gdrag::scenario {
namespace {

using Clock = std::chrono::steady_clock;

// Finds the projectile after grain sorting has moved it, checking the last index first (spread
// over ranks, a rebuild may leave fewer particles here than that index).
class ProjectileHandle {
 public:
  ProjectileHandle(const dem::Engine& engine, std::int64_t id)
      : engine_(engine), id_(id), index_(engine.index_of(id)) {}
  std::size_t index() {
    const dem::ParticleStore& p = engine_.particles();
    if (index_ >= p.size() || p.id[index_] != id_) index_ = engine_.index_of(id_);
    return index_;
  }

 private:
  const dem::Engine& engine_;
  std::int64_t id_;
  std::size_t index_;
};

io::TrajectorySample sample_of(const dem::Engine& engine, std::size_t k, double time) {
  const dem::ParticleStore& p = engine.particles();
  io::TrajectorySample s;
  s.time = time;
  s.position = p.position[k];
  s.velocity = p.velocity[k];
  s.acceleration = engine.force_on(k) / p.mass[k];
  s.force = engine.contact_force_on(k);
  s.angular_velocity = p.angular_velocity[k];
  s.orientation = p.orientation[k];
  return s;
}

}  // namespace

// Doubles go through JSON unchanged: nlohmann writes the shortest text that reads back to the
// same double.
io::Json ImpactProgress::to_json() const {
  io::Json samples_json = io::Json::array();
  for (const io::TrajectorySample& s : samples)
    samples_json.push_back({s.time, io::vec3_json(s.position), io::vec3_json(s.velocity),
                            io::vec3_json(s.acceleration), io::vec3_json(s.force),
                            io::vec3_json(s.angular_velocity),
                            io::Json::array({s.orientation.w(), s.orientation.x(),
                                             s.orientation.y(), s.orientation.z()})});
  io::Json snapshots_json = io::Json::array();
  for (const auto& [time, name] : snapshots) snapshots_json.push_back({time, name});
  return {{"projectile_id", projectile_id},
          {"launch_time", launch_time},
          {"steps", steps},
          {"rebuilds_before", rebuilds_before},
          {"wall_time", wall_time},
          {"touched", touched},
          {"rest_since", rest_since ? io::Json(*rest_since) : io::Json(nullptr)},
          {"max_depth", max_depth},
          {"contact_speed", contact_speed},
          {"frozen_sum", frozen_sum},
          {"frozen_samples", frozen_samples},
          {"samples", samples_json},
          {"snapshots", snapshots_json}};
}

ImpactProgress ImpactProgress::from_json(const io::Json& j) {
  ImpactProgress p;
  p.projectile_id = j.at("projectile_id").get<std::int64_t>();
  p.launch_time = j.at("launch_time").get<double>();
  p.steps = j.at("steps").get<std::uint64_t>();
  p.rebuilds_before = j.at("rebuilds_before").get<std::uint64_t>();
  p.wall_time = j.at("wall_time").get<double>();
  p.touched = j.at("touched").get<bool>();
  if (!j.at("rest_since").is_null()) p.rest_since = j.at("rest_since").get<double>();
  p.max_depth = j.at("max_depth").get<double>();
  p.contact_speed = j.at("contact_speed").get<double>();
  p.frozen_sum = j.value("frozen_sum", 0.0);  // absent in checkpoints of exact runs before it
  p.frozen_samples = j.value("frozen_samples", std::uint64_t{0});
  for (const io::Json& s : j.at("samples")) {
    io::TrajectorySample sample;
    sample.time = s.at(0).get<double>();
    sample.position = io::vec3_from_json(s.at(1));
    sample.velocity = io::vec3_from_json(s.at(2));
    sample.acceleration = io::vec3_from_json(s.at(3));
    sample.force = io::vec3_from_json(s.at(4));
    sample.angular_velocity = io::vec3_from_json(s.at(5));
    const io::Json& q = s.at(6);
    sample.orientation = Quat(q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(),
                              q.at(3).get<double>());
    p.samples.push_back(sample);
  }
  for (const io::Json& s : j.at("snapshots"))
    p.snapshots.emplace_back(s.at(0).get<double>(), s.at(1).get<std::string>());
  return p;
}

std::string stop_reason_text(StopReason reason) {
  switch (reason) {
    case StopReason::rest:
      return "the projectile came to rest";
    case StopReason::floor:
      return "the projectile reached d/2 above the floor";
    case StopReason::time_limit:
      return "time limit";
  }
  return "";
}

std::string stop_reason_key(StopReason reason) {
  switch (reason) {
    case StopReason::rest:
      return "rest";
    case StopReason::floor:
      return "floor";
    case StopReason::time_limit:
      return "time_limit";
  }
  return "";
}

dem::ActivitySettings activity_at_launch(const ImpactSpec& spec) {
  dem::ActivitySettings activity = spec.simulation.activity;
  const double scaled = spec.simulation.quiet_fraction * spec.projectile->v0;
  if (scaled > 0) activity.quiet_speed = std::min(activity.quiet_speed, scaled);
  return activity;
}

std::int64_t launch_projectile(dem::Engine& engine, const ImpactSpec& spec,
                               const BedRegion& region) {
  const ProjectileSpec& projectile = *spec.projectile;
  if (spec.simulation.impact_skin) engine.set_skin(*spec.simulation.impact_skin);
  engine.set_activity(activity_at_launch(spec));
  const dem::ParticleStore& p = engine.particles();
  // Spread over ranks, the highest id and the clearance are maxima over every rank's grains.
  const parallel::Communicator& world = parallel::Communicator::world();
  std::int64_t id = 0;
  for (std::int64_t existing : p.id) id = std::max(id, existing + 1);
  if (world.distributed()) {
    constexpr double kExact = 9007199254740992.0;  // 2^53: larger ids would not pass as doubles
    if (static_cast<double>(id) >= kExact) fail("particle ids reach 2^53: no id left to give");
    id = static_cast<std::int64_t>(world.max(static_cast<double>(id)));
  }
  const Vec3 at = projectile.horizontal_position.value_or(region.axis_point);
  const double r = projectile.diameter / 2;
  const double z =
      world.max(clearance_height(p, at.x(), at.y(), r, region.floor_z + r)) + projectile.gap;
  engine.add_particle(Vec3(at.x(), at.y(), z), projectile.v0 * projectile.direction,
                      projectile.angular_velocity, r, projectile.mass, projectile.material, id);
  return id;
}

io::Snapshot snapshot_of(const dem::Engine& engine, std::optional<std::int64_t> projectile_id,
                         bool with_contacts) {
  const dem::AllParticles all(engine);
  const dem::ParticleStore& p = *all;
  io::Snapshot s;
  s.time = engine.time();
  s.ids = p.id;
  s.positions = p.position;
  s.velocities = p.velocity;
  s.angular_velocities = p.angular_velocity;
  s.radii = p.radius;
  s.masses = p.mass;
  s.kinds.resize(p.size(), io::ParticleKind::grain);
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.id[k] == projectile_id) s.kinds[k] = io::ParticleKind::projectile;
  s.has_contacts = with_contacts;
  if (with_contacts)
    for (const dem::ContactRecord& c : engine.contacts())
      s.contacts.push_back({c.i, c.j, c.point, c.force});
  return s;
}

ImpactOutcome run_impact_stage(dem::Engine& engine, const ImpactContext& context,
                               Progress& progress, const ImpactProgress* resume,
                               const ImpactCheckpointWriter& write_checkpoint) {
  const ImpactSpec& spec = context.spec;
  const ProjectileSpec& projectile = *spec.projectile;
  ImpactOutcome out;
  out.stage.stage = "impact";
  const auto start = Clock::now();
  const double wall_before = resume ? resume->wall_time : 0.0;
  const std::uint64_t rebuilds_before =
      resume ? resume->rebuilds_before : engine.neighbor_stats().rebuilds;
  const std::int64_t id =
      resume ? resume->projectile_id : launch_projectile(engine, spec, context.region);
  ProjectileHandle handle(engine, id);
  out.stage.particles = engine.total_particles();
  const double dt = engine.settings().dt;
  const double t0 = resume ? resume->launch_time : engine.time();
  const double r = projectile.diameter / 2;

  io::Trajectory& trajectory = out.trajectory;
  if (resume) {
    trajectory.samples = resume->samples;
    out.snapshots = resume->snapshots;
    out.max_depth = resume->max_depth;
    out.contact_speed = resume->contact_speed;
  } else {
    io::TrajectorySample first = sample_of(engine, handle.index(), 0.0);
    // Forces are evaluated at the first step; at launch the projectile touches nothing.
    first.force = Vec3::Zero();
    first.acceleration = engine.settings().gravity;
    trajectory.samples.push_back(first);
  }

  const std::uint64_t sample_every = steps_for(spec.output.trajectory_interval, dt);
  const std::uint64_t snapshot_every =
      spec.output.snapshot_interval > 0 ? steps_for(spec.output.snapshot_interval, dt) : 0;
  // Spread over ranks, every rank takes part in a frame and rank 0 writes it.
  auto write_frame = [&] {
    const std::string name = fmt::format("snapshots/impact_{:05d}.vtp", out.snapshots.size());
    const io::Snapshot frame = snapshot_of(engine, id, spec.output.contacts);
    if (engine.writes_files()) io::write_snapshot(context.out_dir / name, frame);
    out.snapshots.emplace_back(engine.time() - t0, name);
  };
  if (snapshot_every > 0) {
    if (engine.writes_files()) io::ensure_directory(context.out_dir / "snapshots");
    if (!resume) write_frame();
  }

  // The line tells the projectile's depth and speed, and when it would reach the floor's stop
  // at its present speed (an early guess: drag slows it further).
  auto status = [&]() {
    const std::size_t k = handle.index();
    const dem::ParticleStore& p = engine.particles();
    StageStatus s;
    const double depth = context.bed.surface_z - (p.position[k].z() - r);
    s.note = fmt::format("depth {:.4f} m, {:.3f} m/s", depth, p.velocity[k].norm());
    const double down = -p.velocity[k].z();
    if (spec.floor_z && down > 0) {
      const double left = p.position[k].z() - r - (*spec.floor_z + projectile.diameter / 2);
      s.expected_end = engine.time() - t0 + std::max(left, 0.0) / down;
    }
    return s;
  };
  progress.begin("impact", spec.simulation.duration, out.stage.particles, status);
  std::optional<double> rest_since = resume ? resume->rest_since : std::nullopt;
  bool touched = resume ? resume->touched : false;
  std::uint64_t n = resume ? resume->steps : 0;
  double frozen_sum = resume ? resume->frozen_sum : 0.0;
  std::uint64_t frozen_samples = resume ? resume->frozen_samples : 0;
  std::optional<StopReason> stop;
  const bool checkpoints = write_checkpoint && spec.output.checkpoint_interval > 0;
  auto last_checkpoint = Clock::now();
  StopRequests asked;  // a checkpoint due, a signal (rank_agreement.hpp)
  // After each step: the projectile, the clock and the forces are up to date (the grains are
  // only between runs, see Engine::run_watching).
  auto after_step = [&] {
    ++n;
    const std::size_t k = handle.index();
    const double t = engine.time() - t0;
    const dem::ParticleStore& p = engine.particles();
    const double speed = p.velocity[k].norm();
    if (!touched && engine.contact_force_on(k).squaredNorm() > 0) {
      touched = true;
      out.contact_speed = speed;
    }
    out.max_depth = std::max(out.max_depth, context.bed.surface_z - (p.position[k].z() - r));
    rest_since = speed < projectile.rest_speed ? rest_since.value_or(t) : std::optional<double>{};
    if (spec.floor_z && p.position[k].z() - r <= *spec.floor_z + projectile.diameter / 2)
      stop = StopReason::floor;
    else if (rest_since && t - *rest_since >= projectile.rest_time)
      stop = StopReason::rest;
    else if (t >= spec.simulation.duration - 0.5 * dt)
      stop = StopReason::time_limit;
    if (n % sample_every == 0 || stop) {
      trajectory.samples.push_back(sample_of(engine, k, t));
      frozen_sum += static_cast<double>(engine.frozen_count());
      ++frozen_samples;
    }
    progress.update(t, n);
    if (stop) {
      out.reason = *stop;
      out.final_speed = speed;
      out.final_depth = context.bed.surface_z - (p.position[k].z() - r);
    }
    // A checkpoint that is due ends the run (the grains' velocities are then whole).
    const bool look = n % kStepsBetweenLooks == 0;
    const bool due = checkpoints && !stop && look &&
                     std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                         spec.output.checkpoint_interval;
    // An interrupt ends the run between steps; the loop below then throws. Spread over ranks,
    // they agree at each look (the stop itself is the same on every rank).
    const StopRequests mine{asked.checkpoint || due, interrupt_requested()};
    if (!engine.distributed())
      asked = mine;
    else if (look)
      asked = agreed(mine);
    return stop.has_value() || asked.checkpoint || asked.interrupt;
  };
  auto progress_now = [&] {
    ImpactProgress now;
    now.projectile_id = id;
    now.launch_time = t0;
    now.steps = n;
    now.rebuilds_before = rebuilds_before;
    now.wall_time = wall_before + std::chrono::duration<double>(Clock::now() - start).count();
    now.touched = touched;
    now.rest_since = rest_since;
    now.max_depth = out.max_depth;
    now.contact_speed = out.contact_speed;
    now.frozen_sum = frozen_sum;
    now.frozen_samples = frozen_samples;
    now.samples = trajectory.samples;
    now.snapshots = out.snapshots;
    return now;
  };
  while (!stop) {
    // A run ends at each snapshot, so that the frame has the grains' whole velocities. Where a
    // run ends changes no result.
    const std::uint64_t steps = snapshot_every > 0 ? snapshot_every - n % snapshot_every
                                                   : std::numeric_limits<std::uint64_t>::max();
    engine.run_watching(steps, after_step);
    if (snapshot_every > 0 && (n % snapshot_every == 0 || stop)) write_frame();
    // Stopped by a signal: a checkpoint of this very step, then the stop.
    if (asked.interrupt && write_checkpoint && !stop) asked.checkpoint = true;
    if (asked.checkpoint) {
      write_checkpoint(engine, progress_now());
      asked.checkpoint = false;
      last_checkpoint = Clock::now();
    }
    stop_if_interrupted(asked);
  }
  out.stage.steps = n;
  out.stage.simulated_time = engine.time() - t0;
  out.stage.wall_time = wall_before + std::chrono::duration<double>(Clock::now() - start).count();
  out.stage.ended_by = stop_reason_text(out.reason);
  // How often the grains' neighbor list was rebuilt: the cost that `[neighbor] impact_skin`
  // trades against the pairs a larger skin adds.
  out.stage.details["neighbor_rebuilds"] = engine.neighbor_stats().rebuilds - rebuilds_before;
  const dem::ActivitySettings& activity = engine.settings().activity;
  out.stage.details["activity"] = activity.adaptive() ? "adaptive" : "exact";
  if (activity.adaptive()) {
    // Over all ranks (a rank holds its own grains and its ghosts).
    const double grains = static_cast<double>(engine.total_particles() -
                                              (engine.particles().size() - engine.grain_count()));
    out.stage.details["frozen_fraction"] =
        frozen_samples > 0 && grains > 0 ? frozen_sum / frozen_samples / grains : 0.0;
    out.stage.details["classifications"] = engine.classifications();
    out.stage.details["wake_rounds"] = engine.wake_rounds();
    out.stage.details["activity_quiet_speed"] = activity.quiet_speed;  // the one in force
    out.stage.details["activity_quiet_fraction"] = spec.simulation.quiet_fraction;
    out.stage.details["activity_buffer_layers"] = activity.buffer_layers;
    out.stage.details["activity_interval"] = activity.interval;
  }
  progress.end(out.stage.ended_by);

  io::TrajectoryMeta& meta = trajectory.meta;
  meta.mass = projectile.mass;
  meta.diameter = projectile.diameter;
  meta.bulk_density = context.bed.bulk_density;
  meta.gravity = engine.settings().gravity.norm();
  meta.surface_z = context.bed.surface_z;
  meta.floor_z = spec.floor_z;
  meta.v0 = projectile.v0;
  meta.extra = {{"source", "gdrag run (DEM)"},
                {"config_hash", spec.simulation.config_hash},
                {"packing_fraction", context.bed.packing_fraction},
                {"stop_reason", stop_reason_key(out.reason)},
                {"launch_time", t0}};
  return out;
}

}  // namespace gdrag::scenario
