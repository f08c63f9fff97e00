#include "gdrag/scenario/checkpoint.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <sstream>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::scenario {
namespace {

constexpr char kMagic[8] = {'G', 'D', 'R', 'G', 'C', 'K', 'P', 'T'};

template <class T>
void append_value(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

void append_block(std::string& out, const std::string& block) {
  append_value<std::uint64_t>(out, block.size());
  out += block;
}

// Reads fields from the checkpoint's bytes, failing with the file's name when they run out.
class ByteReader {
 public:
  ByteReader(const std::string& bytes, const std::filesystem::path& file)
      : bytes_(bytes), file_(file) {}
  template <class T>
  T value() {
    need(sizeof(T));
    T v{};
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string block() {
    const auto n = value<std::uint64_t>();
    need(n);
    std::string out = bytes_.substr(at_, n);
    at_ += n;
    return out;
  }
  std::size_t offset() const { return at_; }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) fail("{}: the checkpoint is truncated", file_.string());
  }
  const std::string& bytes_;
  const std::filesystem::path& file_;
  std::size_t at_ = 0;
};

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const io::Json& state,
                      const dem::Engine& engine) {
  std::ostringstream engine_bytes(std::ios::binary);
  engine.save(engine_bytes);
  std::string out(kMagic, sizeof kMagic);
  append_value(out, kCheckpointVersion);
  append_block(out, state.dump());
  append_block(out, engine_bytes.str());
  append_value(out, fnv1a64(out));
  io::write_file_atomically(
      file, [&](std::ostream& s) { s.write(out.data(), static_cast<std::streamsize>(out.size())); },
      true);
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("{}: cannot open the checkpoint", file.string());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    fail("{}: not a gdrag checkpoint (it does not start with GDRGCKPT)", file.string());
  ByteReader reader(bytes, file);
  reader.value<std::array<char, sizeof kMagic>>();
  const auto version = reader.value<std::uint32_t>();
  if (version != kCheckpointVersion)
    fail("{}: checkpoint format version {}; this gdrag reads version {}", file.string(), version,
         kCheckpointVersion);
  const std::string state_text = reader.block();
  const std::string engine_bytes = reader.block();
  const std::size_t checked = reader.offset();
  const auto checksum = reader.value<std::uint64_t>();
  if (reader.offset() != bytes.size())
    fail("{}: the checkpoint has {} unexpected bytes at its end", file.string(),
         bytes.size() - reader.offset());
  if (checksum != fnv1a64(std::string_view(bytes).substr(0, checked)))
    fail("{}: the checkpoint is damaged (checksum mismatch)", file.string());
  io::Json state = io::Json::parse(state_text, nullptr, false);
  if (state.is_discarded() || !state.is_object())
    fail("{}: the checkpoint's scenario state is not a JSON object", file.string());
  std::istringstream engine_in(engine_bytes, std::ios::binary);
  try {
    return Checkpoint{std::move(state), dem::Engine::load(engine_in)};
  } catch (const UserError& e) {
    fail("{}: {}", file.string(), e.what());
  }
}

}  // namespace gdrag::scenario
