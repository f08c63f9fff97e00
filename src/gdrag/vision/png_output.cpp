#include "gdrag/vision/png_output.hpp"

#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::vision {

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) fail("cannot encode '{}' as PNG", file.string());
  io::write_file_atomically(
      file,
      [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
      },
      true);
}

}  // namespace gdrag::vision
