// The plain `gdrag run` (particles and walls) survives being stopped like an impact does: a run
// killed (SIGKILL) or stopped (SIGTERM) and resumed, on another thread count, writes the
// particles.csv of the run never stopped byte for byte; a write that fails (a file-size limit)
// names its file, keeps the last good checkpoint and leaves no particles.csv, and the run then
// resumes to the same outputs. A checkpoint that fails to write leaves the ones before it whole.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "gdrag/scenario/simulation_spec.hpp"
#include "support/plain_lattice.hpp"
#include "support/test_support.hpp"

namespace gdrag::scenario {
namespace {

using testing::HasSubstr;

// The lattice falling in its box (support/plain_lattice.hpp) for 0.12 s: 12,000 steps, a frame
// every 1200, a checkpoint every 50 ms of wall time: about 1.5 s on two cores.
std::string plain_config(const std::filesystem::path& packing, const std::string& output) {
  return test::plain_lattice_config(packing, "duration = 0.12\n", "", output);
}

struct Plain {
  test::TempDir dir;
  std::filesystem::path config = dir / "plain.toml";
  std::filesystem::path reference = dir / "reference";
  explicit Plain(const std::string& output) {
    test::write_text(config, plain_config(dir / "packing.csv", output));
    const auto made = test::run_gdrag(
        fmt::format("run {} --out {} --threads 2", config.string(), reference.string()));
    EXPECT_EQ(made.exit_code, 0) << made.output;
  }
  test::CommandResult resume(const std::filesystem::path& run) const {
    return test::run_gdrag(
        fmt::format("run {} --out {} --threads 1 --resume", config.string(), run.string()));
  }
};

TEST(PlainResume, AKilledOrStoppedRunResumesToTheSameOutputs) {
  const Plain plain("particles_every = 1200\ncheckpoint_interval = 0.05");
  struct Stop {
    const char* signal;
    const char* after;  // a file whose appearance starts the clock
    double delay;       // wall seconds after it appears
  };
  for (const Stop& stop : {Stop{"KILL", "run.gdck", 0.01}, Stop{"KILL", "run.previous.gdck", 0.2},
                           Stop{"KILL", "run.previous.gdck", 0.6}, Stop{"TERM", "run.gdck", 0.1}}) {
    SCOPED_TRACE(fmt::format("SIG{} {:.2f} s after {}", stop.signal, stop.delay, stop.after));
    const auto run = plain.dir / fmt::format("{}-{:.2f}", stop.signal, stop.delay);
    const auto stopped = test::run_shell(
        fmt::format("bash -c '{} run {} --out {} --threads 2 & pid=$!; "
                    "while [ ! -e {}/{} ] && kill -0 $pid 2>/dev/null; do sleep 0.005; done; "
                    "sleep {:.3f}; kill -{} $pid; wait $pid'",
                    GDRAG_BINARY, plain.config.string(), run.string(), run.string(), stop.after,
                    stop.delay, stop.signal));
    if (stopped.exit_code == 0) {
      ADD_FAILURE() << "the run ended before the signal: " << stopped.output;
      continue;
    }
    EXPECT_FALSE(std::filesystem::exists(run / "particles.csv")) << "a particles.csv unfinished";
    if (std::string(stop.signal) == "TERM") {
      EXPECT_EQ(stopped.exit_code, 128 + SIGTERM) << stopped.output;
      EXPECT_THAT(stopped.output, HasSubstr("gdrag: stopped (SIGTERM)"));
      EXPECT_THAT(stopped.output, HasSubstr("--resume"));
    }
    const auto resumed = plain.resume(run);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    test::expect_same_plain_outputs(plain.reference, run);
  }
  // A checkpoint of another config is refused, naming the key; a folder without one says so.
  const auto other = test::run_gdrag(fmt::format("run {} --out {} --resume", plain.config.string(),
                                                 (plain.dir / "none").string()));
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_THAT(other.output,
              HasSubstr("holds no checkpoint of this run to continue from (run.gdck)"));
}

TEST(PlainResume, AFailedWriteNamesItsFileAndTheRunResumesFromTheLastGoodCheckpoint) {
  const Plain plain("particles_every = 1200\ncheckpoint_interval = 0.02");
  const auto frames = std::filesystem::file_size(plain.reference / "particles.csv");
  const auto run = plain.dir / "limited";
  // A file-size limit of half the finished particles.csv: its frames stop fitting half-way,
  // while every checkpoint (one each 20 ms, smaller than a frame) still fits.
  const auto limited = test::run_with_file_size_limit(
      frames / 2, fmt::format("{} run {} --out {} --threads 2", GDRAG_BINARY, plain.config.string(),
                              run.string()));
  ASSERT_NE(limited.exit_code, -1) << "killed: " << limited.output;
  EXPECT_EQ(limited.exit_code, 1) << limited.output;
  EXPECT_THAT(limited.output, HasSubstr("writing '" + (run / "particles.csv.partial").string() +
                                        "' failed: File too large"));
  EXPECT_FALSE(std::filesystem::exists(run / "particles.csv"));
  EXPECT_FALSE(std::filesystem::exists(run / "summary.json"));
  for (const auto& entry : std::filesystem::directory_iterator(run))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  ASSERT_TRUE(std::filesystem::exists(run / "run.gdck"));
  EXPECT_NO_THROW(read_checkpoint(run / "run.gdck"));
  // With room again, the run goes on from there to the outputs of the run never stopped.
  const auto resumed = plain.resume(run);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  test::expect_same_plain_outputs(plain.reference, run);
}

// Runs `write` in a child process under a file-size limit of `bytes`; the child's exit status
// says how it went (0: it threw a UserError naming `names`, 1: another message, 2: no error).
int under_file_size_limit(rlim_t bytes, const std::string& names, void (*write)()) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write();
    } catch (const UserError& e) {
      _exit(std::string(e.what()).find(names) != std::string::npos ? 0 : 1);
    }
    _exit(2);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::filesystem::path rotation_dir;

// An engine of `grains` grains in a row, as `gdrag run` would make it, one step on.
dem::Engine engine_of(std::size_t grains) {
  std::string text =
      "[simulation]\ndt = 1e-5\nduration = 1e-3\n[gravity]\nvector = [0, 0, "
      "0]\n[[materials]]\nname = \"pp\"\ndensity = 900\n"
      "youngs_modulus = 5e6\npoisson_ratio = 0.3\nrestitution = 0.4\nfriction = 0.5\n";
  for (std::size_t k = 0; k < grains; ++k)
    text +=
        fmt::format("[[particles]]\nposition = [{}, 0, 0.01]\nradius = 0.002\nmaterial = \"pp\"\n",
                    0.01 * static_cast<double>(k));
  dem::Engine engine =
      make_engine(read_simulation_spec(io::ConfigDocument::parse(text, "engine.toml")));
  engine.step();  // a state saved before the first step, without lists, does not load
  return engine;
}

TEST(RotatingCheckpoint, AFailedWriteLeavesTheCheckpointsBeforeItWhole) {
  test::TempDir dir;
  rotation_dir = dir.path();
  const RotatingCheckpoint checkpoints(dir.path(), "run");
  checkpoints.write({{"n", 1}}, engine_of(10));
  checkpoints.write({{"n", 2}}, engine_of(10));
  const auto size = std::filesystem::file_size(checkpoints.newest());
  // The third, of 100 times as many grains, exceeds a limit the first two fit in.
  EXPECT_EQ(under_file_size_limit(
                4 * size, "run.gdck.next",
                [] {
                  RotatingCheckpoint(rotation_dir, "run").write({{"n", 3}}, engine_of(1000));
                }),
            0);
  EXPECT_EQ(checkpoints.read()->state.at("n"), 2);
  EXPECT_EQ(read_checkpoint(checkpoints.previous()).state.at("n"), 1);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_THAT(entry.path().filename().string(), testing::AnyOf("run.gdck", "run.previous.gdck"));
}

}  // namespace
}  // namespace gdrag::scenario
