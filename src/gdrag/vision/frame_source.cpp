#include "gdrag/vision/frame_source.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <map>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "gdrag/core/error.hpp"

namespace gdrag::vision {

namespace fs = std::filesystem;

cv::Mat to_gray_float(const cv::Mat& image, const std::string& name) {
  cv::Mat gray;
  switch (image.channels()) {
    case 1:
      gray = image;
      break;
    case 3:
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
      break;
    default:
      fail("{}: images with {} channels are not supported", name, image.channels());
  }
  double full_scale = 1.0;
  switch (gray.depth()) {
    case CV_8U:
      full_scale = 255.0;
      break;
    case CV_16U:
      full_scale = 65535.0;
      break;
    case CV_32F:
    case CV_64F:
      break;
    default:
      fail("{}: pixel type not supported (expected 8 or 16 bit, or float)", name);
  }
  cv::Mat result;
  gray.convertTo(result, CV_32F, 1.0 / full_scale);
  return result;
}

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// Extensions of the image formats OpenCV's imgcodecs can decode.
bool is_image_extension(const std::string& extension) {
  static constexpr std::array kExtensions = {
      ".png", ".tif",  ".tiff", ".pgm", ".ppm",  ".pbm", ".pnm", ".pxm", ".pfm", ".bmp", ".dib",
      ".jpg", ".jpeg", ".jpe",  ".jp2", ".webp", ".exr", ".hdr", ".pic", ".sr",  ".ras"};
  return std::find(kExtensions.begin(), kExtensions.end(), lower(extension)) != kExtensions.end();
}

struct NumberedFile {
  std::string pattern;  // e.g. "frame_<n>.png", to tell sequences apart (zero padding or not)
  long number = 0;
  fs::path path;
};

std::optional<NumberedFile> numbered_image(const fs::path& path) {
  if (!is_image_extension(path.extension().string())) return std::nullopt;
  const std::string stem = path.stem().string();
  std::size_t digits_begin = stem.size();
  while (digits_begin > 0 && std::isdigit(static_cast<unsigned char>(stem[digits_begin - 1]))) {
    --digits_begin;
  }
  const std::size_t digits = stem.size() - digits_begin;
  if (digits == 0 || digits > 12) return std::nullopt;
  return NumberedFile{stem.substr(0, digits_begin) + "<n>" + path.extension().string(),
                      std::stol(stem.substr(digits_begin)), path};
}

class ImageSequence final : public FrameSource {
 public:
  explicit ImageSequence(const fs::path& directory) : directory_(directory) {
    std::map<std::string, std::vector<NumberedFile>> sequences;
    for (const auto& entry : fs::directory_iterator(directory)) {
      if (!entry.is_regular_file()) continue;
      if (auto file = numbered_image(entry.path())) sequences[file->pattern].push_back(*file);
    }
    if (sequences.empty()) {
      fail("'{}' holds no numbered images (expected files like frame_0001.png)",
           directory.string());
    }
    if (sequences.size() > 1) {
      std::vector<std::string> patterns;
      for (const auto& [pattern, files] : sequences) patterns.push_back(pattern);
      fail("'{}' holds more than one numbered image sequence ({}); put each in its own directory",
           directory.string(), fmt::join(patterns, ", "));
    }
    pattern_ = sequences.begin()->first;
    files_ = std::move(sequences.begin()->second);
    std::sort(files_.begin(), files_.end(),
              [](const NumberedFile& a, const NumberedFile& b) { return a.number < b.number; });
    for (std::size_t i = 1; i < files_.size(); ++i) {
      if (files_[i].number == files_[i - 1].number) {
        fail("'{}' and '{}' both hold frame {}", files_[i - 1].path.string(),
             files_[i].path.string(), files_[i].number);
      }
      for (long n = files_[i - 1].number + 1; n < files_[i].number; ++n) missing_.push_back(n);
    }
  }

  std::optional<Frame> next() override {
    if (next_index_ == files_.size()) return std::nullopt;
    const NumberedFile& file = files_[next_index_++];
    const std::string name = file.path.string();
    cv::Mat image;
    try {
      image = cv::imread(name, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      image.release();  // a decoder that throws on a damaged file: same message as below
    }
    if (image.empty()) {
      fail(
          "cannot read image '{}' (frame {}): damaged or not an image; delete it to treat the "
          "frame as missing",
          name, file.number);
    }
    if (size_.empty()) size_ = image.size();
    if (image.size() != size_) {
      fail("image '{}' is {}x{} px but the sequence's first image is {}x{} px", name, image.cols,
           image.rows, size_.width, size_.height);
    }
    return Frame{file.number, name, to_gray_float(image, name)};
  }

  std::vector<long> missing_frames() const override { return missing_; }

  std::string description() const override {
    return fmt::format("{} images {} in {}", files_.size(), pattern_, directory_.string());
  }

 private:
  fs::path directory_;
  std::string pattern_;
  std::vector<NumberedFile> files_;
  std::vector<long> missing_;
  std::size_t next_index_ = 0;
  cv::Size size_;
};

class VideoFile final : public FrameSource {
 public:
  explicit VideoFile(const fs::path& file) : name_(file.string()) {
    if (!capture_.open(name_, cv::CAP_ANY) || !capture_.isOpened()) {
      fail(
          "cannot open '{}' as a video: none of OpenCV's video backends can decode it "
          "(for an image sequence, pass its directory)",
          name_);
    }
  }

  std::optional<Frame> next() override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
      if (number_ == 0) fail("video '{}' has no frame that OpenCV can decode", name_);
      return std::nullopt;
    }
    const std::string name = fmt::format("{} frame {}", name_, number_);
    return Frame{number_++, name, to_gray_float(image, name)};
  }

  std::vector<long> missing_frames() const override { return {}; }
  std::string description() const override { return fmt::format("video {}", name_); }

 private:
  std::string name_;
  cv::VideoCapture capture_;
  long number_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> FrameSource::open(const fs::path& frames) {
  std::error_code error;
  const fs::file_status status = fs::status(frames, error);
  if (error || !fs::exists(status)) fail("frames '{}' do not exist", frames.string());
  if (fs::is_directory(status)) return std::make_unique<ImageSequence>(frames);
  return std::make_unique<VideoFile>(frames);
}

}  // namespace gdrag::vision
