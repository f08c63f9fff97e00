#pragma once
// The phases of an IMU record, found in |a| (the specific force's magnitude) with the gyroscope
// only to tell rest from coasting:
//   drop tower: still at 1 g ─ release (1 g → ≈ 0) ─ held at 0 g ─ launch ─ free flight ─ impact
//               ─ (stop) ─ capsule landing (the deceleration peak)
//   lab run:    still at 1 g ─ launch ─ free flight ─ impact ─ stop; no release, no landing.
// Each event is the onset of a departure from the level before it, on |a| smoothed over
// 9 samples; its uncertainty spans from the last sample at that level to the first clearly
// past it.
#include <cstddef>
#include <optional>

#include "gdrag/imu/imu_record.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::imu {

struct PhaseTime {
  double time = 0.0;         // s, on the record's clock
  double uncertainty = 0.0;  // s
};

// Samples [begin, end) of the record.
struct SampleRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end > begin ? end - begin : 0; }
};

struct Phases {
  std::optional<PhaseTime> release;
  std::optional<PhaseTime> launch;
  std::optional<PhaseTime> impact;
  std::optional<PhaseTime> landing;
  std::optional<PhaseTime> stop;  // the projectile comes to rest (no rotation, steady |a|)
  bool microgravity = false;      // a release was found: the capsule was dropped

  // Known states for the reconstruction.
  SampleRange still;             // at rest at lab gravity, before the first event
  SampleRange weightless_rest;   // held in the falling capsule before launch (drop tower only)
  SampleRange free_flight;       // after the launch push, before the impact
  SampleRange rest_after_stop;   // at rest after the impact (empty when it never stops)
  std::size_t launch_index = 0;  // last sample before the launch
  std::size_t impact_index = 0;  // first sample of the impact
  std::size_t end_index = 0;     // one past the last sample to reconstruct (landing or end)
};

Phases detect_phases(const ImuRecord& record);

// release, launch, impact, landing, stop and their uncertainties, null where there is none.
io::Json to_json(const Phases& phases);

}  // namespace gdrag::imu
