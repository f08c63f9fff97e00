#include "gdrag/scenario/checkpoint.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "gdrag/core/bytes.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::scenario {
namespace {

constexpr char kMagic[8] = {'G', 'D', 'R', 'G', 'C', 'K', 'P', 'T'};

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const io::Json& state,
                      const dem::Engine& engine) {
  // Spread over ranks, rank 0 writes what one process would: one file, whatever the ranks.
  if (engine.distributed()) {
    const std::optional<dem::Engine> whole = engine.assembled();
    if (whole) write_checkpoint(file, state, *whole);
    return;
  }
  // One buffer for the whole file: the engine appends its state behind its length, which is
  // filled in after (a copy of a large bed's state would double the peak memory).
  std::string out(kMagic, sizeof kMagic);
  ByteWriter writer(out);
  writer.value(kCheckpointVersion);
  writer.string(state.dump());
  const std::size_t length_at = out.size();
  writer.value<std::uint64_t>(0);
  engine.save_to(out);
  const std::uint64_t length = out.size() - length_at - sizeof(std::uint64_t);
  std::memcpy(out.data() + length_at, &length, sizeof length);
  writer.value(fnv1a64(out));
  io::write_file_atomically(
      file, [&](std::ostream& s) { s.write(out.data(), static_cast<std::streamsize>(out.size())); },
      true);
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) fail("{}: cannot open the checkpoint", file.string());
  // The file in one buffer, read in place: the engine's state is parsed from a view of it.
  const std::streamoff size = in.tellg();
  if (size < 0) fail("{}: cannot read the checkpoint (not a regular file?)", file.string());
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    fail("{}: cannot read the checkpoint", file.string());
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    fail("{}: not a gdrag checkpoint (it does not start with GDRGCKPT)", file.string());
  ByteReader reader(std::string_view(bytes).substr(sizeof kMagic),
                    fmt::format("{}: the checkpoint", file.string()));
  const auto version = reader.value<std::uint32_t>();
  if (version != kCheckpointVersion)
    fail("{}: checkpoint format version {}; this gdrag reads version {}", file.string(), version,
         kCheckpointVersion);
  const std::string state_text = reader.string(bytes.size());
  const std::string_view engine_bytes = reader.view(bytes.size());
  const std::size_t checked = sizeof kMagic + reader.offset();
  const auto checksum = reader.value<std::uint64_t>();
  if (!reader.at_end())
    fail("{}: the checkpoint has {} unexpected bytes at its end", file.string(),
         bytes.size() - sizeof kMagic - reader.offset());
  if (checksum != fnv1a64(std::string_view(bytes).substr(0, checked)))
    fail("{}: the checkpoint is damaged (checksum mismatch)", file.string());
  io::Json state = io::Json::parse(state_text, nullptr, false);
  if (state.is_discarded() || !state.is_object())
    fail("{}: the checkpoint's scenario state is not a JSON object", file.string());
  try {
    return Checkpoint{std::move(state), dem::Engine::load_from(engine_bytes)};
  } catch (const UserError& e) {
    fail("{}: {}", file.string(), e.what());
  }
}

std::optional<Checkpoint> RotatingCheckpoint::read() const {
  std::optional<std::string> damaged;
  for (const std::filesystem::path& file : {newest(), previous()}) {
    if (!std::filesystem::exists(file)) continue;
    try {
      Checkpoint c = read_checkpoint(file);
      if (damaged) fmt::print(stderr, "gdrag: {}; resuming from {}\n", *damaged, file.string());
      return c;
    } catch (const UserError& e) {
      damaged = e.what();
    }
  }
  if (damaged) fail("{} (and the checkpoint before it does not read either)", *damaged);
  return std::nullopt;
}

std::optional<Checkpoint> RotatingCheckpoint::resume(
    const std::string& format, const std::map<std::string, std::string>& config) const {
  std::optional<Checkpoint> c = read();
  if (!c) return c;
  const std::filesystem::path file = newest();
  try {
    if (c->state.at("format") != format)
      fail("{}: not a '{}' checkpoint (it is '{}')", file.string(), format,
           c->state.at("format").dump());
    check_same_config(c->state.at("config").get<std::map<std::string, std::string>>(), config,
                      file);
  } catch (const io::Json::exception& e) {
    fail("{}: the checkpoint's state is incomplete ({})", file.string(), e.what());
  }
  return c;
}

void RotatingCheckpoint::write(const io::Json& state, const dem::Engine& engine) const {
  std::filesystem::path next = newest();
  next += ".next";
  write_checkpoint(next, state, engine);
  if (!engine.writes_files()) return;
  std::error_code error;
  if (std::filesystem::exists(newest())) std::filesystem::rename(newest(), previous(), error);
  if (!error) std::filesystem::rename(next, newest(), error);
  if (error) fail("cannot move the checkpoint '{}' into place: {}", next.string(), error.message());
}

void RotatingCheckpoint::remove() const {
  if (!parallel::Communicator::world().root()) return;  // rank 0 writes and removes the files
  std::error_code ignored;
  for (const std::filesystem::path& file : {newest(), previous()})
    std::filesystem::remove(file, ignored);
}

void check_same_config(const std::map<std::string, std::string>& then,
                       const std::map<std::string, std::string>& now,
                       const std::filesystem::path& file) {
  if (then.empty())
    fail("{}: the checkpoint does not record its run's config; --resume needs one that does",
         file.string());
  auto paces_only = [](const std::string& key) { return key == "output.checkpoint_interval"; };
  auto value_in = [](const std::map<std::string, std::string>& values, const std::string& key) {
    const auto it = values.find(key);
    return it == values.end() ? std::string("(absent)") : it->second;
  };
  std::set<std::string> keys;
  for (const auto& [key, value] : then) keys.insert(key);
  for (const auto& [key, value] : now) keys.insert(key);
  for (const std::string& key : keys)
    if (!paces_only(key) && value_in(then, key) != value_in(now, key))
      fail(
          "{}: the run was made with {} = {}, the config now has {}; --resume continues only the "
          "same config (use another --out for a new run)",
          file.string(), key, value_in(then, key), value_in(now, key));
}

}  // namespace gdrag::scenario
