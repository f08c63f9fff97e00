#pragma once
// Frames for the tracker, one at a time (a high-speed record does not fit in memory): either a
// video file OpenCV can decode or a directory of numbered images in any format OpenCV reads.
//
// A directory must hold exactly one numbered sequence: files NAME<digits>.EXT with an image
// extension (other files and images without a trailing number are ignored). The number is the
// frame number; numbers absent between the first and the last are missing frames, reported and
// otherwise skipped (times come from the frame numbers, so the others stay right). An unreadable
// image, an image of another size than the first and two files with the same number are errors
// that name the file. Video frames are numbered 0, 1, ... in decoding order.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace gdrag::vision {

struct Frame {
  long number = 0;
  std::string name;  // the file, or "VIDEO frame N", for messages
  cv::Mat gray;      // CV_32F, 0 = black, 1 = white (8- and 16-bit images are rescaled)
};

class FrameSource {
 public:
  // Opens a directory of numbered images or a video file, or fails with a message naming it.
  static std::unique_ptr<FrameSource> open(const std::filesystem::path& frames);
  virtual ~FrameSource() = default;

  // The next frame in frame-number order, or nothing at the end.
  virtual std::optional<Frame> next() = 0;
  // Frame numbers absent from a numbered sequence (always empty for a video).
  virtual std::vector<long> missing_frames() const = 0;
  // "N images NAME<n>.png in DIR" or "video FILE", for the summary.
  virtual std::string description() const = 0;
};

// Any image OpenCV decodes (grey, colour or with alpha; 8 or 16 bit, or float in [0, 1]) as
// CV_32F grey in [0, 1]; `name` is for the message when the pixel type is not supported.
cv::Mat to_gray_float(const cv::Mat& image, const std::string& name);

}  // namespace gdrag::vision
