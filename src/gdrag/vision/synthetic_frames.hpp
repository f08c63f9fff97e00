#pragma once
// `gdrag synth-frames`: a trajectory filmed by the side camera, as numbered PNG frames plus the
// true sphere centres, so that the tracker can be checked against known truth.
//
// Frame k is exposed around t_k = t_first + k / fps (the trajectory's first time), for as long
// as t_k stays within the trajectory; the exposure lasts `exposure` / fps and the sphere's path
// during it (linear between trajectory samples) blurs the frame. Depth (y) is not seen.
#include <filesystem>
#include <optional>

#include <opencv2/core/types.hpp>

#include "gdrag/io/trajectory.hpp"
#include "gdrag/vision/side_camera.hpp"

namespace gdrag::vision {

struct SyntheticFramesSettings {
  double fps = 0.0;
  SideCamera camera;
  cv::Size size{320, 240};          // px
  std::optional<double> radius;     // m; default: half the trajectory's diameter
  std::optional<double> surface_z;  // m; default: the trajectory's surface_z; none: no bed
  double exposure = 0.5;            // fraction of the frame interval (assumed: 180° shutter)
  double noise = 0.01;              // fraction of full scale (assumed)
  unsigned seed = 1;
};

struct SyntheticFramesSummary {
  long frames = 0;
  double radius_px = 0.0;
  std::optional<double> surface_y_px;
};

// Writes OUT/frame_000000.png, ... and OUT/truth.csv (frame,time,x_px,y_px: the centre averaged
// over the exposure, in the tracker's pixel convention). Bad settings are a UserError.
SyntheticFramesSummary write_synthetic_frames(const io::Trajectory& trajectory,
                                              const SyntheticFramesSettings& settings,
                                              const std::filesystem::path& out_dir);

}  // namespace gdrag::vision
