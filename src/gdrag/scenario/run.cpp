#include "gdrag/scenario/run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>

#include "gdrag/core/error.hpp"
#include "gdrag/core/interrupt.hpp"
#include "gdrag/core/version.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "gdrag/scenario/rank_agreement.hpp"

namespace gdrag::scenario {
namespace {

// One frame of particles.csv, in id order (spread over ranks: gathered, written by rank 0 into
// `out`, which the others do not have).
void write_frame(std::ostream* out, const dem::Engine& engine) {
  const dem::AllParticles all(engine);
  if (!out) return;
  const dem::ParticleStore& p = *all;
  std::vector<std::size_t> by_id(p.size());
  std::iota(by_id.begin(), by_id.end(), 0);
  std::sort(by_id.begin(), by_id.end(),
            [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  fmt::memory_buffer buffer;
  for (std::size_t k : by_id) {
    const Vec3& x = p.position[k];
    const Vec3& v = p.velocity[k];
    const Vec3& w = p.angular_velocity[k];
    fmt::format_to(std::back_inserter(buffer), "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                   engine.steps_done(), engine.time(), p.id[k], x.x(), x.y(), x.z(), v.x(), v.y(),
                   v.z(), w.x(), w.y(), w.z(), p.radius[k]);
  }
  out->write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

}  // namespace

int use_threads(int threads) {
  if (threads < 0) fail("--threads must be >= 1 (got {})", threads);
  if (threads > 0) omp_set_num_threads(threads);
  return omp_get_max_threads();
}

using RankProfile = BenchResult::RankProfile;

BenchResult bench_engine(dem::Engine& engine, std::uint64_t steps, std::uint64_t warmup) {
  BenchResult result;
  result.threads = omp_get_max_threads();
  engine.run(warmup);
  const dem::NeighborStats before = engine.neighbor_stats();
  const std::uint64_t drifts_before = engine.drifts_in_pair_pass();
  const parallel::Communicator& world = parallel::Communicator::world();
  world.barrier();  // spread over ranks, all start the clock together
  const dem::Decomposition::Traffic before_run = engine.decomposition().traffic;
  const auto start = std::chrono::steady_clock::now();
  engine.run(steps);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (engine.distributed()) {
    result.wall_time = world.max(result.wall_time);
    const dem::Decomposition& d = engine.decomposition();
    const dem::Decomposition::Traffic& after = d.traffic;
    const double n = static_cast<double>(std::max<std::uint64_t>(steps, 1));
    RankProfile mine{d.owned_end - d.owned_begin,
                     engine.grain_count() - (d.owned_end - d.owned_begin),
                     static_cast<double>(after.bytes_sent - before_run.bytes_sent) / n,
                     static_cast<double>(after.messages_sent - before_run.messages_sent) / n,
                     after.seconds_communicating - before_run.seconds_communicating};
    const std::string bytes(reinterpret_cast<const char*>(&mine), sizeof mine);
    for (const std::string& part : world.gather(bytes)) {
      RankProfile& rank = result.profile.emplace_back();
      std::memcpy(&rank, part.data(), sizeof rank);
    }
  }
  result.ranks = world.size();
  result.dt = engine.settings().dt;
  result.particles = engine.total_particles();
  result.steps = steps;
  result.particle_steps_per_second =
      static_cast<double>(steps * result.particles) / result.wall_time;
  result.neighbors = engine.neighbor_stats();
  result.neighbors.rebuilds -= before.rebuilds;
  result.neighbors.large_refreshes -= before.large_refreshes;
  result.drifts_in_pair_pass = engine.drifts_in_pair_pass() - drifts_before;
  result.contacts = engine.contact_count();
  return result;
}

BenchResult bench_simulation(const SimulationSpec& spec, std::uint64_t steps, std::uint64_t warmup,
                             int threads) {
  use_threads(threads);
  dem::Engine engine = make_engine(spec);
  const parallel::Communicator& world = parallel::Communicator::world();
  if (world.distributed()) engine.distribute(world);
  return bench_engine(engine, steps, warmup);
}

RunResult run_simulation(const SimulationSpec& spec, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const int threads = use_threads(options.threads);
  const parallel::Communicator& world = parallel::Communicator::world();
  if (world.root()) io::ensure_directory(options.out_dir);
  world.barrier();
  const RotatingCheckpoint checkpoints(options.out_dir, "run");
  const auto steps = static_cast<std::uint64_t>(std::llround(spec.duration / spec.engine.dt));
  const std::uint64_t every = spec.output.particles_every;

  // A resume goes on from the newest checkpoint: the engine, the steps done, the length of
  // particles.csv.partial then and the wall time spent so far.
  std::optional<Checkpoint> resumed;
  std::uint64_t s = 0;
  std::optional<std::uintmax_t> particles_bytes;
  double wall_before = 0.0;
  if (options.resume) {
    resumed = checkpoints.resume("gdrag run", spec.config_values);
    if (!resumed)
      fail(
          "--resume: {} holds no checkpoint of this run to continue from (run.gdck); run it "
          "without --resume",
          options.out_dir.string());
    const std::filesystem::path file = checkpoints.newest();
    try {
      const io::Json& state = resumed->state;
      s = state.at("steps").get<std::uint64_t>();
      particles_bytes = state.at("particles_bytes").get<std::uintmax_t>();
      wall_before = state.at("wall_time").get<double>();
    } catch (const io::Json::exception& e) {
      fail("{}: the checkpoint's run state is incomplete ({})", file.string(), e.what());
    }
    if (s > steps) fail("{}: the checkpoint is past the run's end", file.string());
  }
  dem::Engine engine = resumed ? std::move(resumed->engine) : make_engine(spec);
  resumed.reset();
  if (world.distributed()) engine.distribute(world);

  // Spread over ranks, rank 0 writes the files.
  std::optional<io::ResumableOutputFile> particles;
  if (world.root()) particles.emplace(options.out_dir / "particles.csv", particles_bytes);
  std::ostream* frames = particles ? &particles->stream() : nullptr;
  if (!particles_bytes) {
    if (frames) *frames << kParticleColumns << '\n';
    write_frame(frames, engine);
  }
  const auto start = Clock::now();
  auto wall_now = [&] {
    return wall_before + std::chrono::duration<double>(Clock::now() - start).count();
  };
  const bool periodic = spec.output.checkpoint_interval > 0;
  auto last_checkpoint = Clock::now();
  // The frames so far reach the disk before the checkpoint that counts them.
  auto write_run_checkpoint = [&] {
    const std::uintmax_t bytes = particles ? particles->sync() : 0;
    checkpoints.write({{"format", "gdrag run"},
                       {"config", spec.config_values},
                       {"steps", s},
                       {"particles_bytes", bytes},
                       {"wall_time", wall_now()}},
                      engine);
    last_checkpoint = Clock::now();
  };
  while (s < steps) {
    // A run ends at each frame (the engine merges its steps' kicks within a run), at a due
    // checkpoint and at a signal; where a run ends changes no result.
    const std::uint64_t chunk = every > 0 ? std::min(every - s % every, steps - s) : steps - s;
    StopRequests asked;
    std::uint64_t n = 0;
    s += engine.run_watching(chunk, [&] {
      const bool look = ++n % kStepsBetweenLooks == 0;
      if (periodic && look &&
          std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
              spec.output.checkpoint_interval)
        asked.checkpoint = true;
      asked.interrupt = interrupt_requested();
      // Spread over ranks, every rank stops at the same step: they agree at each look.
      if (world.distributed()) {
        if (!look) return false;
        asked = agreed(asked);
      }
      return asked.checkpoint || asked.interrupt;
    });
    if ((every > 0 && s % every == 0) || s == steps) write_frame(frames, engine);
    if (s == steps) break;  // complete: a late signal changes nothing
    if (asked.checkpoint || asked.interrupt) write_run_checkpoint();
    stop_if_interrupted(asked);
  }
  const double wall = wall_now();
  if (particles) particles->commit();

  RunResult result;
  result.steps = steps;
  result.simulated_time = engine.time();
  result.wall_time = wall;
  const std::uint64_t particle_total = engine.total_particles();
  result.particle_steps_per_second =
      wall > 0 ? static_cast<double>(steps * particle_total) / wall : 0.0;
  const dem::EnergyReport energy = engine.energy();
  const std::size_t contacts = engine.contact_count();
  result.summary = io::Json{{"version", kVersion},
                            {"config_hash", spec.config_hash},
                            {"seed", spec.seed},
                            {"threads", threads},
                            {"ranks", world.size()},
                            {"steps", steps},
                            {"wall_time", wall},
                            {"dt", spec.engine.dt},
                            {"simulated_time", engine.time()},
                            {"particles", particle_total},
                            {"particle_steps_per_second", result.particle_steps_per_second},
                            {"neighbor_rebuilds", engine.neighbor_stats().rebuilds},
                            {"contacts_at_end", contacts},
                            {"kinetic_energy_at_end", energy.translational + energy.rotational}};
  if (world.root()) {
    io::write_json(options.out_dir / "summary.json", result.summary);
    checkpoints.remove();  // the run is complete: its checkpoints have served
  }
  return result;
}

}  // namespace gdrag::scenario
