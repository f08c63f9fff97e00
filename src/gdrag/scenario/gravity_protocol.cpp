#include "gdrag/scenario/gravity_protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "gdrag/core/error.hpp"
#include "gdrag/core/interrupt.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/deposition.hpp"
#include "gdrag/scenario/rank_agreement.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::scenario {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The criterion must hold at this many checks in a row: a grain at the top of a bounce has no
// kinetic energy for an instant.
constexpr int kCalmChecks = 2;

// The settle criterion under gravity g: after the time to fall one mean grain diameter, the mean
// kinetic energy per grain is below settle_energy × m̄ g d̄ (the work of lifting a grain by its
// diameter).
class SettleCriterion {
 public:
  // Collective over ranks.
  SettleCriterion(const dem::Engine& engine, double g) {
    const double mass =
        engine.ordered_sum([](const dem::ParticleStore& p, std::size_t k) { return p.mass[k]; });
    const double diameter = engine.ordered_sum(
        [](const dem::ParticleStore& p, std::size_t k) { return 2 * p.radius[k]; });
    const double n = static_cast<double>(std::max<std::uint64_t>(engine.total_particles(), 1));
    mean_diameter_ = diameter / n;
    energy_scale_ = (mass / n) * g * mean_diameter_;
    earliest_ = g > 0 ? std::sqrt(2 * mean_diameter_ / g) : INFINITY;
  }
  // As to_json() wrote it (a resumed stage: the sums over the particles depend on their order).
  explicit SettleCriterion(const io::Json& j)
      : mean_diameter_(j.at(0).get<double>()),
        energy_scale_(j.at(1).get<double>()),
        earliest_(j.at(2).is_null() ? INFINITY : j.at(2).get<double>()) {}
  io::Json to_json() const {
    return {mean_diameter_, energy_scale_,
            std::isfinite(earliest_) ? io::Json(earliest_) : io::Json(nullptr)};
  }
  bool possible() const { return std::isfinite(earliest_); }
  double mean_diameter() const { return mean_diameter_; }
  double earliest() const { return earliest_; }
  // Mean kinetic energy per grain over m̄ g d̄ (collective over ranks).
  double kinetic_ratio(const dem::Engine& engine) const {
    const dem::EnergyReport energy = engine.energy();
    const double per_grain =
        (energy.translational + energy.rotational) / static_cast<double>(engine.total_particles());
    return per_grain / energy_scale_;
  }

 private:
  double mean_diameter_ = 0.0;
  double energy_scale_ = 0.0;
  double earliest_ = INFINITY;
};

// Whether a bed has stopped settling though its grains still move: over the last `window` s its
// mean height moved by less than `height_tolerance` m, and its kinetic energy has stopped
// falling (the median of the window's second half is at least kEnergyHold of its first half's;
// a bed still settling loses kinetic energy by factors within a window). Such a bed — grains
// sliding or rattling in place — meets no energy threshold, yet its structure no longer changes.
class SteadinessWatch {
 public:
  static constexpr double kEnergyHold = 0.7;  // *assumed*
  SteadinessWatch(double window, double height_tolerance)
      : window_(window), height_tolerance_(height_tolerance) {}

  void add(double t, double kinetic_ratio, double height) {
    samples_.push_back({t, kinetic_ratio, height});
    while (samples_.size() > 2 && samples_[1].time <= t - window_) samples_.pop_front();
  }
  io::Json to_json() const {
    io::Json out = io::Json::array();
    for (const Sample& s : samples_) out.push_back({s.time, s.kinetic_ratio, s.height});
    return out;
  }
  void restore(const io::Json& j) {
    samples_.clear();
    for (const io::Json& s : j)
      samples_.push_back({s.at(0).get<double>(), s.at(1).get<double>(), s.at(2).get<double>()});
  }
  bool steady() const { return energy_stopped_falling() && height_range() < height_tolerance_; }
  // The kinetic energy no longer falls, yet the mean height moves by `compaction` m or more:
  // energy that no settling bed has, which a step too long for its contacts feeds in.
  bool compacting_without_losing_energy(double compaction) const {
    return energy_stopped_falling() && height_range() >= compaction;
  }
  bool energy_stopped_falling() const {
    if (samples_.size() < 4 || samples_.front().time > samples_.back().time - window_) return false;
    const std::size_t half = samples_.size() / 2;
    return median_energy(half, samples_.size()) >= kEnergyHold * median_energy(0, half);
  }
  double height_range() const {
    const auto [lo, hi] =
        std::minmax_element(samples_.begin(), samples_.end(),
                            [](const Sample& a, const Sample& b) { return a.height < b.height; });
    return hi->height - lo->height;
  }

 private:
  struct Sample {
    double time, kinetic_ratio, height;
  };
  double median_energy(std::size_t from, std::size_t to) const {
    std::vector<double> values;
    for (std::size_t k = from; k < to; ++k) values.push_back(samples_[k].kinetic_ratio);
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return values[values.size() / 2];
  }
  double window_, height_tolerance_;
  std::deque<Sample> samples_;
};

// Collective over ranks.
double mean_height(const dem::Engine& engine, double floor_z) {
  const double sum = engine.ordered_sum([floor_z](const dem::ParticleStore& p, std::size_t k) {
    return p.position[k].z() - floor_z;
  });
  return sum / static_cast<double>(engine.total_particles());
}

std::uint64_t steps_per_check(const dem::Engine& engine) {
  return steps_for(kCheckInterval, engine.settings().dt);
}

// Numerical heating of a settling bed: after the collapse (kinetic energy below kCollapseEnergy
// m g d per grain; it is of order 1 while the deposit falls into place), its kinetic energy has
// stopped falling while its mean height still moves by kHeatingCompaction d̄ or more per settle
// window, for kHeatingHold windows in a row (a bed at rest moves by 1e-5 d̄). Measured on a
// full-depth column of the full-size P9270 bed (27,320 grains, radius 40 mm): with e = 0.3 at a
// step of 0.47 t_R the energy held at 1e-3 m g d and the bed crept 4 mm/s denser; at 0.24 t_R it
// fell to 2e-6 and the bed stood still. The explicit integration of damped, loaded contacts (their
// tangential and rolling modes are faster than the Rayleigh time says) is then unstable. Both
// thresholds *assumed*.
constexpr double kCollapseEnergy = 0.01;
constexpr double kHeatingCompaction = 1e-3;
constexpr double kHeatingHold = 2.0;
constexpr double kAdvisedStepFraction = 0.25;  // of t_R: the measured column settles at 0.24

std::string heating_message(const dem::Engine& engine, double ratio, double window,
                            double height_range, double diameter) {
  const double rayleigh = parallel::Communicator::world().min(
      smallest_rayleigh_time(engine.particles(), engine.materials()));
  const double dt = engine.settings().dt;
  const double bound = kAdvisedStepFraction * rayleigh;
  const double advised = dt > bound ? bound : 0.5 * dt;
  return fmt::format(
      "settling: the bed heats numerically: for {:.2g} s its kinetic energy has stayed near "
      "{:.3g} m g d per grain while it kept compacting ({:.2g} d over {} s); a settling bed loses "
      "energy. The step {:.3g} s is {:.2f} of the grains' Rayleigh time ({:.3g} s), too long for "
      "these loaded, damped contacts: set simulation.preparation_dt to at most {:.3g} s",
      kHeatingHold * window, ratio, height_range / diameter, window, dt, dt / rayleigh, rayleigh,
      advised);
}

// Calls the stage's checkpoint writer when its interval has passed or a signal asks to stop;
// says what the ranks agreed (rank_agreement.hpp), so that the caller stops when asked to.
class CheckpointPacer {
 public:
  explicit CheckpointPacer(const StageCheckpoints& checkpoints) : checkpoints_(checkpoints) {}
  template <class State>
  StopRequests between_checks(const dem::Engine& engine, State&& state) {
    const bool writes = static_cast<bool>(checkpoints_.write);
    const StopRequests asked = agreed(
        {writes && checkpoints_.interval > 0 && seconds_since(last_) >= checkpoints_.interval,
         interrupt_requested()});
    if (writes && (asked.checkpoint || asked.interrupt)) {
      checkpoints_.write(engine, state());
      last_ = Clock::now();
    }
    return asked;
  }

 private:
  const StageCheckpoints& checkpoints_;
  Clock::time_point last_ = Clock::now();
};

}  // namespace

std::uint64_t steps_for(double interval, double dt) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt)));
}

io::Json stage_json(const StageReport& r) {
  io::Json j{{"stage", r.stage},
             {"ended_by", r.ended_by},
             {"steps", r.steps},
             {"simulated_time", r.simulated_time},
             {"wall_time", r.wall_time},
             {"particles", r.particles},
             {"particle_steps_per_second",
              r.wall_time > 0 ? static_cast<double>(r.steps * r.particles) / r.wall_time : 0.0}};
  for (const auto& [key, value] : r.details.items()) j[key] = value;
  return j;
}

StageReport stage_from_json(const io::Json& j) {
  StageReport r;
  r.stage = j.at("stage").get<std::string>();
  r.ended_by = j.at("ended_by").get<std::string>();
  r.steps = j.at("steps").get<std::uint64_t>();
  r.simulated_time = j.at("simulated_time").get<double>();
  r.wall_time = j.at("wall_time").get<double>();
  r.particles = j.at("particles").get<std::size_t>();
  for (const auto& [key, value] : j.items())
    if (key != "stage" && key != "ended_by" && key != "steps" && key != "simulated_time" &&
        key != "wall_time" && key != "particles" && key != "particle_steps_per_second")
      r.details[key] = value;
  return r;
}

dem::Engine build_bed(const ImpactSpec& spec, InitialOverlap* deepest) {
  if (spec.bed.source == BedSpec::Source::checkpoint)
    fail("build_bed: a bed from a checkpoint is loaded, not built");
  // Spread over ranks, rank 0 alone places (or takes the file's) grains and checks them, and
  // sends each rank its piece: no rank but 0 ever holds the whole bed. A refusal here ends
  // every rank from rank 0, as any error of one rank does (cli_support.cpp).
  const parallel::Communicator& world = parallel::Communicator::world();
  dem::ParticleStore grains;
  InitialOverlap overlap;
  if (world.root()) {
    grains = spec.simulation.particles;
    if (spec.bed.source == BedSpec::Source::deposition) {
      const double density = spec.simulation.materials.material(spec.bed.material).density;
      std::int64_t id = 0;
      for (const DepositedGrain& g : deposit_grains(spec.bed.deposition, spec.simulation.seed))
        grains.add(g.position, Vec3::Zero(), Vec3::Zero(), g.radius, density, spec.bed.material,
                   id++);
    }
    const double tolerated = spec.bed.source == BedSpec::Source::file ? kSettledOverlap : 0.0;
    overlap = check_initial_overlaps(grains, spec.simulation.walls, tolerated);
  }
  if (world.distributed()) {
    overlap.fraction = world.broadcast_value(overlap.fraction);
    overlap.between = world.broadcast(overlap.between);
  }
  if (deepest != nullptr) *deepest = overlap;
  dem::EngineSettings settings = spec.simulation.engine;
  settings.gravity = -spec.bed.preparation_gravity * Vec3::UnitZ();
  return dem::Engine::spread_from(std::move(grains), spec.simulation.walls,
                                  spec.simulation.materials, settings, world);
}

StageReport settle_bed(dem::Engine& engine, const BedSpec& bed, Progress& progress,
                       const StageCheckpoints& checkpoints) {
  StageReport report;
  report.stage = "settle";
  report.particles = engine.total_particles();
  engine.set_gravity(-bed.preparation_gravity * Vec3::UnitZ());
  const io::Json* resume = checkpoints.resume;
  const SettleCriterion criterion = resume ? SettleCriterion(resume->at("criterion"))
                                           : SettleCriterion(engine, bed.preparation_gravity);
  if (!criterion.possible()) {
    report.ended_by = "no preparation gravity: the bed is used as placed";
    return report;
  }
  const auto start = Clock::now();
  const double wall_before = resume ? resume->at("wall_time").get<double>() : 0.0;
  const std::uint64_t rebuilds_before = resume ? resume->at("rebuilds_before").get<std::uint64_t>()
                                               : engine.neighbor_stats().rebuilds;
  const double t0 = resume ? resume->at("t0").get<double>() : engine.time();
  const std::uint64_t check = steps_per_check(engine);
  progress.begin("settle", bed.settle_time_limit, report.particles);
  double ratio = INFINITY;
  int calm_checks = 0;
  const double diameter = criterion.mean_diameter();
  SteadinessWatch steadiness(bed.settle_window, bed.settle_height_change * diameter);
  double heating_since = INFINITY;  // when the bed began to compact without losing energy
  std::string settled_by;
  io::Json history = {{"time", io::Json::array()},
                      {"kinetic_energy_per_grain_over_mgd", io::Json::array()},
                      {"mean_z", io::Json::array()}};
  if (resume) {
    report.steps = resume->at("steps").get<std::uint64_t>();
    ratio = resume->at("ratio").is_null() ? INFINITY : resume->at("ratio").get<double>();
    calm_checks = resume->at("calm_checks").get<int>();
    steadiness.restore(resume->at("steadiness"));
    if (const auto& since = resume->value("heating_since", io::Json()); !since.is_null())
      heating_since = since.get<double>();
    history = resume->at("history");
  }
  CheckpointPacer pacer(checkpoints);
  auto state = [&] {
    return io::Json{{"stage", "settle"},
                    {"criterion", criterion.to_json()},
                    {"wall_time", wall_before + seconds_since(start)},
                    {"rebuilds_before", rebuilds_before},
                    {"t0", t0},
                    {"steps", report.steps},
                    {"ratio", std::isfinite(ratio) ? io::Json(ratio) : io::Json(nullptr)},
                    {"calm_checks", calm_checks},
                    {"steadiness", steadiness.to_json()},
                    {"heating_since",
                     std::isfinite(heating_since) ? io::Json(heating_since) : io::Json(nullptr)},
                    {"history", history}};
  };
  while (true) {
    engine.run(check);
    report.steps += check;
    const double t = engine.time() - t0;
    progress.update(t, report.steps);
    const double now = criterion.kinetic_ratio(engine);
    history["time"].push_back(t);
    history["kinetic_energy_per_grain_over_mgd"].push_back(now);
    const double height = mean_height(engine, 0.0);
    history["mean_z"].push_back(height);
    if (t >= criterion.earliest()) {
      ratio = now;
      calm_checks = ratio < bed.settle_energy ? calm_checks + 1 : 0;
      steadiness.add(t, now, height);
      const bool heating = ratio < kCollapseEnergy && steadiness.compacting_without_losing_energy(
                                                          kHeatingCompaction * diameter);
      heating_since = heating ? std::min(heating_since, t) : INFINITY;
    }
    if (calm_checks == kCalmChecks) {
      report.ended_by = fmt::format("settled (kinetic energy {:.3g} m g d per grain)", ratio);
      settled_by = "kinetic_energy";
      break;
    }
    if (steadiness.steady()) {
      report.ended_by = fmt::format(
          "stopped settling (mean height within {:.2g} d over the last {} s, kinetic energy "
          "{:.3g} m g d per grain and no longer falling)",
          steadiness.height_range() / diameter, bed.settle_window, ratio);
      settled_by = "steady";
      break;
    }
    if (t - heating_since >= kHeatingHold * bed.settle_window)
      fail("{}",
           heating_message(engine, ratio, bed.settle_window, steadiness.height_range(), diameter));
    if (t >= bed.settle_time_limit) {
      ratio = criterion.kinetic_ratio(engine);
      report.ended_by = fmt::format(
          "time limit {} s (not settled: kinetic energy {:.3g} m g d per grain, criterion {:.3g})",
          bed.settle_time_limit, ratio, bed.settle_energy);
      break;
    }
    stop_if_interrupted(pacer.between_checks(engine, state));
  }
  report.simulated_time = engine.time() - t0;
  report.wall_time = wall_before + seconds_since(start);
  report.details = {{"gravity", bed.preparation_gravity},
                    {"neighbor_rebuilds", engine.neighbor_stats().rebuilds - rebuilds_before},
                    {"dt", engine.settings().dt},
                    {"kinetic_energy_per_grain_over_mgd", ratio},
                    {"settled", !settled_by.empty()},
                    {"settled_by", settled_by.empty() ? io::Json() : io::Json(settled_by)},
                    {"history", history}};
  progress.end(report.ended_by);
  return report;
}

StageReport relax_bed(dem::Engine& engine, const RelaxationSpec& relaxation, const BedSpec& bed,
                      const BedRegion& region, const Vec3& gravity, Progress& progress,
                      const StageCheckpoints& checkpoints) {
  StageReport report;
  report.stage = "relax";
  report.particles = engine.total_particles();
  engine.set_gravity(gravity);
  const io::Json* resume = checkpoints.resume;
  const SettleCriterion criterion =
      resume ? SettleCriterion(resume->at("criterion")) : SettleCriterion(engine, gravity.norm());
  const auto start = Clock::now();
  const double wall_before = resume ? resume->at("wall_time").get<double>() : 0.0;
  const std::uint64_t rebuilds_before = resume ? resume->at("rebuilds_before").get<std::uint64_t>()
                                               : engine.neighbor_stats().rebuilds;
  const double t0 = resume ? resume->at("t0").get<double>() : engine.time();
  const double h0 = resume ? resume->at("h0").get<double>() : mean_height(engine, region.floor_z);
  const std::uint64_t check = steps_per_check(engine);
  double expansion = resume ? resume->at("expansion").get<double>() : 0.0;
  int calm_checks = resume ? resume->at("calm_checks").get<int>() : 0;
  if (resume) report.steps = resume->at("steps").get<std::uint64_t>();
  report.ended_by = "no relaxation (duration 0)";
  CheckpointPacer pacer(checkpoints);
  auto state = [&] {
    return io::Json{{"stage", "relax"},
                    {"criterion", criterion.to_json()},
                    {"wall_time", wall_before + seconds_since(start)},
                    {"rebuilds_before", rebuilds_before},
                    {"t0", t0},
                    {"h0", h0},
                    {"steps", report.steps},
                    {"expansion", expansion},
                    {"calm_checks", calm_checks}};
  };
  progress.begin("relax", relaxation.duration, report.particles);
  // Counted in steps, so that the stage lasts its duration to the step (a sum of dt's falls
  // short of it by rounding and would take one check more).
  const std::uint64_t total =
      relaxation.duration > 0.0 ? steps_for(relaxation.duration, engine.settings().dt) : 0;
  while (report.steps < total) {
    const std::uint64_t steps = std::min(check, total - report.steps);
    engine.run(steps);
    report.steps += steps;
    const double t = engine.time() - t0;
    progress.update(t, report.steps);
    expansion = mean_height(engine, region.floor_z) / h0 - 1;
    if (expansion >= relaxation.expansion) {
      report.ended_by = fmt::format("expanded by {:.2f} %", 100 * expansion);
      break;
    }
    if (criterion.possible() && t >= criterion.earliest())
      calm_checks = criterion.kinetic_ratio(engine) < bed.settle_energy ? calm_checks + 1 : 0;
    if (calm_checks == kCalmChecks) {
      report.ended_by = "settled at the impact's gravity";
      break;
    }
    if (report.steps == total) {
      report.ended_by =
          fmt::format("duration {} s (expanded by {:.2f} %)", relaxation.duration, 100 * expansion);
      break;
    }
    stop_if_interrupted(pacer.between_checks(engine, state));
  }
  if (relaxation.quench) engine.zero_velocities();
  report.simulated_time = engine.time() - t0;
  report.wall_time = wall_before + seconds_since(start);
  report.details = {{"gravity", gravity.norm()},
                    {"neighbor_rebuilds", engine.neighbor_stats().rebuilds - rebuilds_before},
                    {"dt", engine.settings().dt},
                    {"expansion", expansion},
                    {"quenched", relaxation.quench},
                    {"contacts_at_end", engine.contact_count()}};
  progress.end(report.ended_by + (relaxation.quench ? "; quenched" : ""));
  return report;
}

}  // namespace gdrag::scenario
