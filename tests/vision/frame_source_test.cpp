#include "gdrag/vision/frame_source.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "gdrag/core/error.hpp"
#include "support/test_support.hpp"

using namespace gdrag;
using namespace gdrag::vision;
using ::testing::HasSubstr;

namespace {

void write_gray_png(const std::filesystem::path& file, int value, cv::Size size = {16, 12}) {
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(size, CV_8U, cv::Scalar(value))));
}

std::string open_error(const std::filesystem::path& frames) {
  try {
    auto source = FrameSource::open(frames);
    while (source->next()) {
    }
  } catch (const UserError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(FrameSource, NumberedImagesComeInOrderAndGapsAreReported) {
  test::TempDir dir;
  write_gray_png(dir / "shot_10.png", 10);
  write_gray_png(dir / "shot_8.png", 8);
  write_gray_png(dir / "shot_7.png", 7);
  write_gray_png(dir / "background.png", 0);  // no number: not a frame
  test::write_text(dir / "notes.txt", "not an image");
  auto source = FrameSource::open(dir.path());
  std::vector<long> numbers;
  while (auto frame = source->next()) {
    numbers.push_back(frame->number);
    EXPECT_EQ(frame->gray.type(), CV_32F);
    EXPECT_NEAR(frame->gray.at<float>(0, 0), frame->number / 255.0, 1e-6);
  }
  EXPECT_EQ(numbers, (std::vector<long>{7, 8, 10}));
  EXPECT_EQ(source->missing_frames(), (std::vector<long>{9}));
  EXPECT_THAT(source->description(), HasSubstr("3 images shot_<n>.png"));
}

TEST(FrameSource, SixteenBitAndColourImagesBecomeGreyInZeroToOne) {
  EXPECT_NEAR(to_gray_float(cv::Mat(2, 2, CV_16U, cv::Scalar(65535)), "a").at<float>(1, 1), 1.0,
              1e-6);
  EXPECT_NEAR(to_gray_float(cv::Mat(2, 2, CV_8UC3, cv::Scalar(51, 51, 51)), "b").at<float>(0, 0),
              0.2, 1e-6);
  EXPECT_THROW((void)to_gray_float(cv::Mat(2, 2, CV_8UC2), "c"), UserError);
}

TEST(FrameSource, DamagedImageIsAnErrorNamingTheFile) {
  test::TempDir dir;
  write_gray_png(dir / "f0.png", 1);
  test::write_text(dir / "f1.png", "\x89PNG truncated");
  EXPECT_THAT(open_error(dir.path()), HasSubstr("f1.png' (frame 1): damaged or not an image"));
}

TEST(FrameSource, InconsistentDirectoriesAreErrors) {
  test::TempDir empty;
  EXPECT_THAT(open_error(empty.path()), HasSubstr("holds no numbered images"));

  test::TempDir two;
  write_gray_png(two / "a1.png", 1);
  write_gray_png(two / "b1.png", 1);
  EXPECT_THAT(open_error(two.path()), HasSubstr("more than one numbered image sequence"));

  test::TempDir twice;
  write_gray_png(twice / "f01.png", 1);
  write_gray_png(twice / "f1.png", 1);
  EXPECT_THAT(open_error(twice.path()), HasSubstr("both hold frame 1"));

  test::TempDir sizes;
  write_gray_png(sizes / "f1.png", 1);
  write_gray_png(sizes / "f2.png", 1, {8, 8});
  EXPECT_THAT(open_error(sizes.path()), HasSubstr("is 8x8 px but the sequence's first image is"));

  EXPECT_THAT(open_error(empty / "nowhere"), HasSubstr("do not exist"));
}

TEST(FrameSource, VideoFramesAreNumberedFromZero) {
  test::TempDir dir;
  const std::string file = (dir / "clip.avi").string();
  {
    // Motion-JPEG in AVI: OpenCV writes and reads it without any external codec.
    cv::VideoWriter writer(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 100, {32, 24}, false);
    if (!writer.isOpened()) GTEST_SKIP() << "this OpenCV cannot write MJPG video";
    for (int i = 0; i < 4; ++i) writer.write(cv::Mat(24, 32, CV_8U, cv::Scalar(40 * i)));
  }
  auto source = FrameSource::open(file);
  std::vector<long> numbers;
  while (auto frame = source->next()) {
    numbers.push_back(frame->number);
    EXPECT_NEAR(frame->gray.at<float>(12, 16), 40 * frame->number / 255.0, 0.02);  // JPEG loss
  }
  EXPECT_EQ(numbers, (std::vector<long>{0, 1, 2, 3}));
}

TEST(FrameSource, FileThatIsNoVideoIsAnError) {
  test::TempDir dir;
  test::write_text(dir / "clip.mp4", "not a video");
  EXPECT_THAT(open_error(dir / "clip.mp4"), HasSubstr("cannot open"));
}
