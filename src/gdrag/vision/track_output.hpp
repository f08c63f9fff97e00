#pragma once
// What `gdrag track` writes into its output directory:
//   positions.csv   frame,time,x_px,y_px,radius_px,score (OpenCV pixels, see circle_fit.hpp)
//   trajectory.csv  + trajectory.json: the track in the trajectory currency, metres, lab z up
//                   (x = (x_px − origin_x) / scale, y = 0, z = (origin_y − y_px) / scale)
#include <filesystem>

#include "gdrag/io/trajectory.hpp"
#include "gdrag/vision/tracker.hpp"

namespace gdrag::vision {

// The track as a trajectory: positions only; the sidecar has the diameter, surface_z when the
// surface row is known, and under extra: source, frames, fps, scale_px_per_m, origin_px,
// missing_frames and untracked_frames.
io::Trajectory track_trajectory(const TrackResult& result, const TrackSettings& settings);

void write_positions(const std::filesystem::path& csv, const TrackResult& result);

}  // namespace gdrag::vision
