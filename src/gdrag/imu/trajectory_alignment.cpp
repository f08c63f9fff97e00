#include "gdrag/imu/trajectory_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/signal.hpp"

namespace gdrag::imu {
namespace {

// A camera track must move at least this much to pin the time offset down.
constexpr double kSmallestMotion = 0.001;  // m

struct Heights {
  std::vector<double> time, z;
};

Heights heights(const io::Trajectory& trajectory) {
  Heights h;
  for (const auto& s : trajectory.samples) {
    h.time.push_back(s.time);
    h.z.push_back(s.position.z());
  }
  return h;
}

TrajectoryAlignment compare(const Heights& imu, const Heights& camera, double offset) {
  TrajectoryAlignment a;
  a.time_offset = offset;
  a.compared_samples = camera.time.size();
  std::vector<double> difference(camera.time.size());
  for (std::size_t k = 0; k < camera.time.size(); ++k)
    difference[k] = camera.z[k] - interpolate(imu.time, imu.z, camera.time[k] + offset);
  a.height_offset = mean_and_spread(difference, 0, difference.size()).mean;
  double squares = 0.0;
  for (double d : difference) {
    const double residual = d - a.height_offset;
    squares += residual * residual;
    a.largest_disagreement = std::max(a.largest_disagreement, std::abs(residual));
  }
  a.rms_disagreement = std::sqrt(squares / static_cast<double>(difference.size()));
  return a;
}

}  // namespace

TrajectoryAlignment align_trajectories(const io::Trajectory& imu_trajectory,
                                       const io::Trajectory& camera_trajectory) {
  const Heights imu = heights(imu_trajectory);
  const Heights camera = heights(camera_trajectory);
  if (imu.time.size() < 2 || camera.time.size() < 2)
    fail("align: both trajectories need at least 2 samples");
  const auto [lowest, highest] = std::minmax_element(camera.z.begin(), camera.z.end());
  if (*highest - *lowest < kSmallestMotion)
    fail("align: the camera track moves {:.2g} m in z; too little to find the time offset",
         *highest - *lowest);
  const double earliest = imu.time.front() - camera.time.front();
  const double latest = imu.time.back() - camera.time.back();
  if (latest < earliest)
    fail("align: the camera track ({:.3f} s) is longer than the IMU record ({:.3f} s)",
         camera.time.back() - camera.time.front(), imu.time.back() - imu.time.front());

  const double step =
      (imu.time.back() - imu.time.front()) / static_cast<double>(imu.time.size() - 1);
  TrajectoryAlignment best = compare(imu, camera, earliest);
  for (double offset = earliest + step; offset <= latest; offset += step) {
    const TrajectoryAlignment candidate = compare(imu, camera, offset);
    if (candidate.rms_disagreement < best.rms_disagreement) best = candidate;
  }
  double lo = std::max(earliest, best.time_offset - step);
  double hi = std::min(latest, best.time_offset + step);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int iteration = 0; iteration < 60 && hi - lo > 1e-9; ++iteration) {
    const double a = hi - ratio * (hi - lo);
    const double b = lo + ratio * (hi - lo);
    if (compare(imu, camera, a).rms_disagreement < compare(imu, camera, b).rms_disagreement)
      hi = b;
    else
      lo = a;
  }
  const TrajectoryAlignment refined = compare(imu, camera, 0.5 * (lo + hi));
  return refined.rms_disagreement < best.rms_disagreement ? refined : best;
}

io::Json to_json(const TrajectoryAlignment& a) {
  return io::Json{{"time_offset", a.time_offset},
                  {"height_offset", a.height_offset},
                  {"rms_disagreement", a.rms_disagreement},
                  {"largest_disagreement", a.largest_disagreement},
                  {"compared_samples", a.compared_samples}};
}

}  // namespace gdrag::imu
