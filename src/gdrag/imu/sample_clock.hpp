#pragma once
// The clock of one sensor stream rebuilt from its sample count. At 1600 Hz the epoch column is no
// clock: streamed packets share one host time stamp and the logger ticks every ≈ 1.465 ms. The
// samples themselves are evenly spaced, so time is index / rate, with the rate and the epoch of
// sample 0 from a least-squares line through all (index, epoch) pairs: the two-point rate
// (N − 1)/(t_last − t_first) is that line's special case, with all the jitter of two stamps.
// Streamed files often stamp a whole Bluetooth packet (three samples) with one epoch; the
// tolerance on the stamps widens by the longest such run.
#include <cstddef>
#include <optional>

#include "gdrag/imu/metawear_file.hpp"

namespace gdrag::imu {

struct ClockOptions {
  // The stamps may stray this far from the rebuilt clock (packet batching, host latency), plus
  // the samples of the longest run of equal stamps.
  double stamp_tolerance = 0.010;  // s, assumed
  // A step of more than this in the stamps' offset from the clock (and of more than 10 robust
  // spreads of all such steps, for jittery stamps) is a gap in the samples.
  double gap_threshold = 0.002;  // s, assumed (≈ 3 samples at 1600 Hz)
  // Gaps up to this long are bridged by interpolation (bridge_gaps); 0 refuses every gap.
  double fill_gaps = 0.0;  // s
};

struct SampleClock {
  double rate = 0.0;                  // Hz
  double start_epoch = 0.0;           // s, epoch of sample 0 on the fitted line
  double largest_stamp_offset = 0;    // s, largest |stamp − clock|
  std::size_t samples_per_stamp = 1;  // the longest run of samples sharing one time stamp
  double time_of(std::size_t index) const { return static_cast<double>(index) / rate; }
};

// Fits the clock; stamps that go backwards, a gap in the samples (found as a step in the
// stamps' running offset from the clock) or stamps that stray beyond the tolerance are
// UserErrors naming the file and line.
SampleClock rebuild_clock(const MetaWearRecord& record, const ClockOptions& options = {});

// Bridges every gap of up to options.fill_gaps: the missing samples are put back, their values
// and stamps interpolated linearly between the samples either side, and marked in
// record.bridged. A longer gap is a UserError naming its line and size. Returns the number of
// gaps bridged.
std::size_t bridge_gaps(MetaWearRecord& record, const ClockOptions& options);

}  // namespace gdrag::imu
