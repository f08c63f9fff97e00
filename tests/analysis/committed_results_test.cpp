// The committed results of the paper's campaign (docs/paper-campaign/) are what `gdrag summarize`
// makes of the committed runs today. A change to the analysis that moves any number of the table
// fails here until the table is made again with the command in docs/paper-campaign/README.md.
#include <filesystem>

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace gdrag {
namespace {

class WorkingDirectory {
 public:
  explicit WorkingDirectory(const std::filesystem::path& dir)
      : previous_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~WorkingDirectory() { std::filesystem::current_path(previous_); }

 private:
  std::filesystem::path previous_;
};

TEST(CommittedResults, SummarizeRebuildsThePaperCampaignsTables) {
  const std::filesystem::path committed = test::source_dir() / "docs" / "paper-campaign";
  ASSERT_TRUE(std::filesystem::exists(committed / "summary.csv"));
  test::TempDir dir;
  test::CommandResult result;
  {
    // The committed tables name each run's trajectory relative to the repository's root.
    WorkingDirectory root(test::source_dir());
    result = test::run_gdrag("summarize docs/paper-campaign/runs/* --no-figures --out '" +
                             (dir / "out").string() + "'");
  }
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* name : {"summary.csv", "summary.md", "summary.json"})
    EXPECT_EQ(test::read_text(dir / "out" / name), test::read_text(committed / name)) << name;
}

}  // namespace
}  // namespace gdrag
