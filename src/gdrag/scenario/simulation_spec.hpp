#pragma once
// A simulation as a config describes it ([simulation], [gravity], [[materials]], [[pairs]],
// [[walls]], [[particles]], [neighbor], [output]), validated, with the time step resolved, ready
// to become a dem::Engine.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gdrag/dem/engine.hpp"
#include "gdrag/io/config.hpp"

namespace gdrag::scenario {

// "auto" picks this fraction of the smallest Rayleigh time; a step above the stability limit
// (kStableFraction × the smallest Rayleigh time) is refused. That limit is a single contact's:
// a deep bed of damped grains can heat at 0.47 t_R, which the settling stage detects.
inline constexpr double kAutoStepFraction = 0.1;
inline constexpr double kStableFraction = 0.5;

// [simulation] activity = "adaptive": its defaults, assumed (docs/engine.md).
inline constexpr double kDefaultQuietSpeed = 0.01;  // m/s
// Of the launch speed (impact configs): at 1.5 m/s it keeps the 1 cm/s measured there, and a
// slower impact gets a quiet speed slower in proportion, as its disturbance is.
inline constexpr double kDefaultQuietFraction = 0.0067;
inline constexpr std::int64_t kDefaultBufferLayers = 2;
inline constexpr std::int64_t kDefaultActivityInterval = 20;  // steps

struct OutputSpec {
  std::uint64_t particles_every = 0;  // steps between particle frames; 0: first and last only
  // Wall seconds between the run's checkpoints (run.gdck); 0: none. 600 is assumed: at most ten
  // minutes lost to a stop, for a checkpoint that costs well under a second.
  double checkpoint_interval = 600.0;
};

struct SimulationSpec {
  double duration = 0.0;  // s
  std::uint64_t seed = 0;
  dem::EngineSettings engine;
  dem::MaterialTable materials;
  std::vector<dem::Wall> walls;
  dem::ParticleStore particles;
  OutputSpec output;
  // [neighbor] impact_skin: the grains' skin from the projectile's launch on (impact configs).
  // Grains hit at v0 move far faster than a settling or relaxing bed, so a thicker skin saves
  // neighbor-list builds there. Unset: the skin stays.
  std::optional<double> impact_skin;
  // [simulation] activity and its thresholds: the engine's from the start of a plain run, from
  // the projectile's launch in an impact (a bed is always prepared exactly).
  dem::ActivitySettings activity;
  // [simulation] activity_quiet_fraction: an impact's quiet speed is at most this fraction of
  // its launch speed (0: activity_quiet_speed alone). Plain runs refuse the key.
  double quiet_fraction = kDefaultQuietFraction;
  double rayleigh_time = 0.0;  // smallest over the particles, s
  std::string config_hash;     // of the config text
  // Every value of the config by its path (ConfigDocument::values()): a resume compares them.
  std::map<std::string, std::string> config_values;
};

// Reads what every config shares: [[materials]] (with presets), [[pairs]], [[walls]],
// [simulation] seed and laws, [gravity], [neighbor]. Particles, dt and duration stay unset.
// `simulation` is the document's [simulation] table, which the caller reads on (a table's keys
// must all be read through one ConfigTable for the unknown-key check).
SimulationSpec read_engine_setup(const io::ConfigDocument& document,
                                 const io::ConfigTable& simulation);
// Resolves [simulation] dt (against the Rayleigh time of spec.particles) and duration.
void finish_time_settings(const io::ConfigTable& simulation, SimulationSpec& spec);

// The material that `key` of `t` names, or a UserError listing the defined ones.
dem::MaterialId material_named(const io::ConfigTable& t, const std::string& key,
                               const dem::MaterialTable& materials);

// Reads the engine's part of a plain config (the plain `gdrag run`). Checks every value; leaves
// unknown-key checking to the caller (other readers may consume more tables of the same file).
SimulationSpec read_simulation_spec(const io::ConfigDocument& document);

// The smallest Rayleigh time of the particles in `spec`, and the step the config asked for.
double smallest_rayleigh_time(const dem::ParticleStore& particles,
                              const dem::MaterialTable& materials);
double resolve_time_step(const io::ConfigTable& simulation, double rayleigh_time,
                         const std::string& key = "dt");

// The deepest overlap at the start: its depth as a fraction of the smaller radius of the pair
// (a particle's own against a wall), and the pair ("particles 3 and 7", "particle 2 and wall 0").
struct InitialOverlap {
  double fraction = 0.0;
  std::string between;
};

// A packing settled by another code carries the overlaps of grains under load (up to 0.55 % of
// a radius against the floor in the shared 50k LIGGGHTS bed); a packing file may overlap this
// much. More is a placement error, not a settled bed. Assumed.
inline constexpr double kSettledOverlap = 0.05;

// Refuses particles that overlap each other or a wall by more than `tolerated` (a fraction of
// the smaller radius; 0: any overlap), naming the first such pair; returns the deepest overlap.
InitialOverlap check_initial_overlaps(const dem::ParticleStore& particles,
                                      const std::vector<dem::Wall>& walls, double tolerated = 0.0);

// FNV-1a, 64 bits: a checksum for configs and checkpoints (not a cryptographic hash).
std::uint64_t fnv1a64(std::string_view bytes);
// "fnv1a64:0123456789abcdef" of a text.
std::string content_hash(const std::string& text);

dem::Engine make_engine(const SimulationSpec& spec);

}  // namespace gdrag::scenario
