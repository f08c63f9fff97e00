#include "gdrag/scenario/progress.hpp"

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gdrag::scenario {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string written(std::FILE* file) {
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text += static_cast<char>(c);
  return text;
}

// The terminal mode redraws every 0.25 s: wait past that so that the update draws a line.
TEST(Progress, ALineCarriesTheStagesNoteAndItsExpectedEnd) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  Progress progress(Progress::Mode::terminal, file);
  int asked = 0;
  progress.begin("impact", 1.0, 1000, [&] {
    ++asked;
    return StageStatus{"depth 0.0500 m, 1.200 m/s", 0.2};
  });
  progress.update(0.01, 10);  // too soon: nothing drawn, the status not asked
  EXPECT_EQ(asked, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  progress.update(0.1, 100);
  EXPECT_EQ(asked, 1);
  progress.end("done");
  const std::string text = written(file);
  EXPECT_THAT(text, HasSubstr("depth 0.0500 m, 1.200 m/s"));
  EXPECT_THAT(text, HasSubstr(", end in ~"));  // 0.1 s of 0.2 s simulated
  EXPECT_THAT(text, HasSubstr("impact   done in"));
  std::fclose(file);
}

TEST(Progress, WithoutAStatusTheLineIsThePlainOne) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  Progress progress(Progress::Mode::terminal, file);
  progress.begin("settle", 2.0, 1000);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  progress.update(0.5, 100);
  const std::string text = written(file);
  EXPECT_THAT(text, HasSubstr("t = 0.5 / 2 s"));
  EXPECT_THAT(text, Not(HasSubstr("end in")));
  std::fclose(file);
}

TEST(Progress, DurationsRoundToWholeSecondsBeforeSplittingIntoMinutes) {
  EXPECT_EQ(duration_text(119.7), "2 min 00 s");  // not "1 min 60 s"
  EXPECT_EQ(duration_text(59.6), "1 min 00 s");
  EXPECT_EQ(duration_text(125.2), "2 min 05 s");
  EXPECT_EQ(duration_text(42.0), "42 s");
  EXPECT_EQ(duration_text(5400.0), "1.5 h");
  EXPECT_EQ(duration_text(INFINITY), "?");
}

}  // namespace
}  // namespace gdrag::scenario
