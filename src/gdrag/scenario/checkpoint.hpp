#pragma once
// Checkpoints of a prepared bed: the engine's whole state (Engine::save, contact history
// included) plus the scenario's own state (stage reached, bed metrics, gravity), so that one bed
// serves a whole sweep of impacts and a resumed run continues bit-identically.
//
// Layout (little-endian): 8 bytes "GDRGCKPT", u32 format version, u64 length + the scenario state
// as JSON text, u64 length + the engine state, u64 FNV-1a checksum of everything before it.
#include <filesystem>

#include "gdrag/dem/engine.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::scenario {

inline constexpr std::uint32_t kCheckpointVersion = 1;

struct Checkpoint {
  io::Json state;  // the scenario's state (see impact_run.cpp)
  dem::Engine engine;
};

// Writes atomically.
void write_checkpoint(const std::filesystem::path& file, const io::Json& state,
                      const dem::Engine& engine);
// Refuses, naming the file, anything that is not a complete, undamaged checkpoint of this
// format version.
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace gdrag::scenario
