#pragma once
// Checkpoints of a prepared bed: the engine's whole state (Engine::save, contact history
// included) plus the scenario's own state (stage reached, bed metrics, gravity), so that one bed
// serves a whole sweep of impacts and a resumed run continues bit-identically.
//
// Layout (little-endian): 8 bytes "GDRGCKPT", u32 format version, u64 length + the scenario state
// as JSON text, u64 length + the engine state, u64 FNV-1a checksum of everything before it.
#include <filesystem>
#include <map>
#include <optional>
#include <string>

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

// The periodic checkpoints of a run under way: NAME.gdck, the newest, and NAME.previous.gdck,
// the one before it. A stop while the newest is being written, or a newest one found damaged,
// still leaves one to go on from.
class RotatingCheckpoint {
 public:
  RotatingCheckpoint(std::filesystem::path dir, std::string name)
      : dir_(std::move(dir)), name_(std::move(name)) {}
  std::filesystem::path newest() const { return dir_ / (name_ + ".gdck"); }
  std::filesystem::path previous() const { return dir_ / (name_ + ".previous.gdck"); }
  // The newest of the two that reads (with a message on stderr when the newest is damaged and
  // the one before is used); nothing when neither exists; an error when neither reads.
  std::optional<Checkpoint> read() const;
  // For --resume: read(), refused (naming the newest) unless the state's "format" is `format`
  // and its "config" is `config` but for what only paces the run (check_same_config).
  std::optional<Checkpoint> resume(const std::string& format,
                                   const std::map<std::string, std::string>& config) const;
  // Writes the new newest whole (NAME.gdck.next) before the one it replaces becomes the
  // previous. A failed write leaves both as they were.
  void write(const io::Json& state, const dem::Engine& engine) const;
  void remove() const;

 private:
  std::filesystem::path dir_;
  std::string name_;
};

// A resumed run must be the interrupted one: refuses, naming the first key that differs and
// `file`, a config whose values (ConfigDocument::values()) differ from those the run was made
// with, except output.checkpoint_interval, which only paces the run.
void check_same_config(const std::map<std::string, std::string>& then,
                       const std::map<std::string, std::string>& now,
                       const std::filesystem::path& file);

}  // namespace gdrag::scenario
