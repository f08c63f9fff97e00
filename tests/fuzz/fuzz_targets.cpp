#include "fuzz_targets.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/metawear_file.hpp"
#include "gdrag/imu/sample_clock.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/io/snapshot.hpp"
#include "gdrag/io/trajectory.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/packing_file.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::fuzz {
namespace {

// One scratch folder per process: the readers take paths.
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("gdrag-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::filesystem::path write(const std::string& name, std::string_view bytes) {
  const std::filesystem::path file = scratch() / name;
  std::ofstream(file, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return file;
}

template <class Read>
int expecting_user_errors(Read read) {
  try {
    read();
  } catch (const UserError&) {
    // The answer to bad input.
  }
  return 0;
}

std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace

int config(const std::uint8_t* data, std::size_t size) {
  return expecting_user_errors([&] {
    const auto document =
        io::ConfigDocument::parse(std::string(text_of(data, size)), scratch() / "config.toml");
    if (scenario::is_impact_config(document)) {
      (void)scenario::read_impact_spec(document);
      document.root().reject_unknown_keys();
    } else {
      // As `gdrag run` goes on: the engine is built and takes a step (a config lists its
      // particles one by one, so this stays small).
      const scenario::SimulationSpec spec = scenario::read_simulation_spec(document);
      document.root().reject_unknown_keys();
      if (spec.particles.size() <= 64) scenario::make_engine(spec).run(1);
    }
  });
}

int trajectory(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = text_of(data, size);
  const std::size_t split = text.find('\0');
  std::filesystem::remove(scratch() / "trajectory.json");
  write("trajectory.csv", text.substr(0, split));
  if (split != std::string_view::npos) write("trajectory.json", text.substr(split + 1));
  return expecting_user_errors([] { (void)io::read_trajectory(scratch() / "trajectory.csv"); });
}

int metawear(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto kind = data[0] % 2 == 0 ? imu::SensorKind::accelerometer : imu::SensorKind::gyroscope;
  const auto file = write("sensor.csv", text_of(data + 1, size - 1));
  return expecting_user_errors([&] {
    imu::MetaWearRecord record = imu::read_metawear(file, kind);
    imu::ClockOptions options;
    options.fill_gaps = 0.05;
    (void)imu::bridge_gaps(record, options);
    (void)imu::rebuild_clock(record, options);
  });
}

int packing(const std::uint8_t* data, std::size_t size) {
  const auto file = write("packing.csv", text_of(data, size));
  return expecting_user_errors([&] {
    dem::ParticleStore store;
    scenario::read_packing_csv(file, 0, 100.0, 0, store);
  });
}

int snapshot(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool vtp = data[0] == 'v';
  std::filesystem::remove(scratch() / "snapshot_contacts.vtp");
  const auto file = write(vtp ? "snapshot.vtp" : "snapshot.csv", text_of(data + 1, size - 1));
  return expecting_user_errors([&] { (void)io::read_snapshot(file, 50.0); });
}

int checkpoint(const std::uint8_t* data, std::size_t size) {
  const auto file = write("bed.gdck", text_of(data, size));
  return expecting_user_errors([&] { (void)scenario::read_checkpoint(file); });
}

Target target_named(std::string_view name) {
  if (name == "config") return config;
  if (name == "trajectory") return trajectory;
  if (name == "metawear") return metawear;
  if (name == "packing") return packing;
  if (name == "snapshot") return snapshot;
  if (name == "checkpoint") return checkpoint;
  return nullptr;
}

}  // namespace gdrag::fuzz
