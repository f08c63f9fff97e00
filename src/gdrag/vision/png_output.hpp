#pragma once
// Images written by gdrag go out as PNG through the atomic-output path like every other file.
#include <filesystem>

#include <opencv2/core/mat.hpp>

namespace gdrag::vision {

// Encodes `image` (8- or 16-bit, grey or BGR) as PNG and writes it atomically.
void write_png(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace gdrag::vision
