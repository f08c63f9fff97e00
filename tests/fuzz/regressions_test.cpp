// Every committed fuzz input, in the default suite: the seed corpora (tests/fuzz/corpus/TARGET)
// and every input that once crashed a reader (tests/fuzz/regressions/TARGET, each named for what
// it found). Each must come back as a clear UserError or a read, never a crash or another
// exception (which fails the test with its message).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.hpp"

namespace gdrag::fuzz {
namespace {

const std::filesystem::path kFuzzDir = std::filesystem::path(GDRAG_SOURCE_DIR) / "tests" / "fuzz";

std::vector<std::filesystem::path> inputs_of(const std::string& kind, const std::string& target) {
  std::vector<std::filesystem::path> files;
  const auto dir = kFuzzDir / kind / target;
  if (std::filesystem::exists(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  return files;
}

class FuzzInputs : public ::testing::TestWithParam<const char*> {};

TEST_P(FuzzInputs, EverySeedAndRegressionIsReadOrRefusedClearly) {
  const Target target = target_named(GetParam());
  ASSERT_NE(target, nullptr);
  std::size_t count = 0;
  for (const char* kind : {"corpus", "regressions"})
    for (const auto& file : inputs_of(kind, GetParam())) {
      std::ifstream in(file, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      SCOPED_TRACE(file.string());
      EXPECT_EQ(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
      ++count;
    }
  EXPECT_GT(count, 0u) << "no committed inputs for " << GetParam();
}

INSTANTIATE_TEST_SUITE_P(AllTargets, FuzzInputs,
                         ::testing::Values("config", "trajectory", "metawear", "packing",
                                           "snapshot", "checkpoint"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace gdrag::fuzz
