#pragma once
// The outputs of an impact run against a reference run's: the trajectory, the snapshots and
// their series byte for byte, the checkpoints' engine states byte for byte, and summary.json and
// the checkpoints' scenario state equal but for what the clock and the machine decide.
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "support/test_support.hpp"

namespace gdrag::test {

// JSON without what the wall clock, the thread count and the rank count decide.
inline io::Json without_clock(io::Json j) {
  if (j.is_object()) {
    for (const char* key : {"wall_time", "particle_steps_per_second", "threads", "ranks"})
      j.erase(key);
    for (auto& [key, value] : j.items()) value = without_clock(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_clock(value);
  }
  return j;
}

inline std::string engine_bytes(const scenario::Checkpoint& c) {
  std::ostringstream out(std::ios::binary);
  c.engine.save(out);
  return out.str();
}

// `least_frames`: the reference's snapshots must be at least that many (a run whose snapshots
// went missing compares nothing).
inline void expect_same_impact_outputs(const std::filesystem::path& reference,
                                       const std::filesystem::path& run, std::size_t least_frames) {
  for (const char* name : {"trajectory.csv", "trajectory.json", "impact.pvd"})
    EXPECT_TRUE(read_text(run / name) == read_text(reference / name)) << name << " differs";
  std::size_t frames = 0;
  for (const auto& entry : std::filesystem::directory_iterator(reference / "snapshots")) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(read_text(run / "snapshots" / name) == read_text(entry.path()))
        << name << " differs";
    ++frames;
  }
  EXPECT_GE(frames, least_frames);
  for (const char* name : {"prepared.gdck", "relaxed.gdck"}) {
    if (!std::filesystem::exists(reference / name)) continue;  // started from a bed
    const scenario::Checkpoint a = scenario::read_checkpoint(reference / name),
                               b = scenario::read_checkpoint(run / name);
    EXPECT_TRUE(engine_bytes(b) == engine_bytes(a)) << name << ": the engine states differ";
    EXPECT_EQ(without_clock(b.state).dump(), without_clock(a.state).dump()) << name;
  }
  EXPECT_EQ(without_clock(io::read_json(run / "summary.json")).dump(1),
            without_clock(io::read_json(reference / "summary.json")).dump(1));
  for (const char* name : {"impact.gdck", "impact.previous.gdck", "impact.gdck.next", "stage.gdck",
                           "stage.previous.gdck", "stage.gdck.next"})
    EXPECT_FALSE(std::filesystem::exists(run / name)) << name << " left after the run ended";
}

}  // namespace gdrag::test
