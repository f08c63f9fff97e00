#pragma once
// `gdrag run`: advances a SimulationSpec for its duration and writes DIR/particles.csv and
// DIR/summary.json. While it runs, the frames grow in DIR/particles.csv.partial and a checkpoint
// (DIR/run.gdck, the one before as run.previous.gdck) is written every
// output.checkpoint_interval wall seconds and at SIGINT/SIGTERM; a resumed run continues from
// the newest to the outputs the run would have given unstopped.
#include <cstdint>
#include <filesystem>

#include "gdrag/dem/engine.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::scenario {

struct RunOptions {
  std::filesystem::path out_dir;
  int threads = 0;      // 0: OpenMP's default
  bool resume = false;  // go on from the checkpoint in out_dir
};

struct RunResult {
  std::uint64_t steps = 0;
  double simulated_time = 0.0;
  double wall_time = 0.0;  // s
  double particle_steps_per_second = 0.0;
  io::Json summary;
};

// Columns of particles.csv; id is the particle's index in the config, from 0.
inline constexpr const char* kParticleColumns = "step,time,id,x,y,z,vx,vy,vz,wx,wy,wz,radius";

RunResult run_simulation(const SimulationSpec& spec, const RunOptions& options);

struct BenchResult {
  std::size_t particles = 0;
  std::uint64_t steps = 0;
  int threads = 0;  // per rank
  int ranks = 1;
  double dt = 0.0;         // the time step timed
  double wall_time = 0.0;  // spread over ranks: the slowest rank's
  double particle_steps_per_second = 0.0;
  dem::NeighborStats neighbors;
  std::uint64_t drifts_in_pair_pass = 0;  // timed steps that drifted the grains in the pair pass
  // Spread over ranks, each rank's part in the timed steps (at rank 0; empty on one process).
  struct RankProfile {
    std::uint64_t owned = 0, ghosts = 0;  // grains at the end
    double bytes_per_step = 0, messages_per_step = 0;
    double seconds_communicating = 0;  // waiting for the others included
  };
  std::vector<RankProfile> profile;
  std::size_t contacts = 0;
};

// Runs `warmup` steps of `engine` untimed, then times `steps` (threads: as set now).
BenchResult bench_engine(dem::Engine& engine, std::uint64_t steps, std::uint64_t warmup);

// Sets the configured state up, runs `warmup` steps untimed (as the peers' inputs do), then
// times `steps` steps.
BenchResult bench_simulation(const SimulationSpec& spec, std::uint64_t steps, std::uint64_t warmup,
                             int threads);

// Sets OpenMP's thread count (0 keeps the default) and returns the count in use.
int use_threads(int threads);

}  // namespace gdrag::scenario
