// `gdrag run --resume`: a run killed (SIGKILL) or stopped (SIGTERM) in any stage and resumed,
// on another thread count, gives the outputs of the run never stopped: the trajectory, the
// snapshots and their series byte for byte, the checkpoints' engine states byte for byte, and
// summary.json and the checkpoints' scenario state equal but for wall-clock fields.
#include <csignal>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "scenario/impact_test_support.hpp"
#include "support/impact_outputs.hpp"

namespace gdrag::scenario {
namespace {

using testing::HasSubstr;

// A bed of 2000 grains, relaxed at g = 0, hit at 1.5 m/s for 0.04 s, a snapshot every 2 ms and
// a checkpoint every 50 ms of wall time in every stage: a few seconds in all on two cores.
// Under the sanitizers, which run it some twenty times slower, 600 grains for 0.02 s: the
// stops are timed from the checkpoints, so they still fall in every stage.
std::string resume_config() {
  test::SmallImpact s;
#ifdef GDRAG_SANITIZED
  s.grains = 600;
  s.duration = 0.02;
#else
  s.grains = 2000;
  s.container_radius = 0.022;
  s.duration = 0.04;
#endif
  s.relax_duration = 0.01;
  s.extra = "\n[output]\nsnapshot_interval = 0.002\ncheckpoint_interval = 0.05\n";
  return test::small_impact_toml(s);
}

struct Stages {
  double settle = 0, relax = 0, impact = 0;  // wall seconds of the reference run
};
Stages stage_times(const std::filesystem::path& run) {
  const io::Json s = io::Json::parse(test::read_text(run / "summary.json"));
  Stages t;
  for (const io::Json& stage : s.at("stages")) {
    const double wall = stage.at("wall_time").get<double>();
    if (stage.at("stage") == "settle") t.settle = wall;
    if (stage.at("stage") == "relax") t.relax = wall;
    if (stage.at("stage") == "impact") t.impact = wall;
  }
  return t;
}

TEST(Resume, AKilledOrStoppedRunResumesToTheSameOutputs) {
  test::TempDir dir;
  const auto config = dir / "impact.toml";
  test::write_text(config, resume_config());
  const auto reference = dir / "reference";
  const auto made = test::run_gdrag(
      fmt::format("run {} --out {} --threads 2 --quiet", config.string(), reference.string()));
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const Stages t = stage_times(reference);
  ASSERT_GT(t.impact, 0.1) << "the impact must last long enough to be killed in";

  struct Stop {
    const char* signal;
    const char* after;  // a checkpoint whose appearance starts the clock
    double delay;       // wall seconds after it appears
    const char* stage;
  };
  // Each signal comes a given time after a checkpoint appears (every stage writes one every
  // 50 ms), whatever else shares the machine: kills in the settling, the relaxation and three
  // times in the impact, and a SIGTERM in the impact.
  for (const Stop& stop :
       {Stop{"KILL", "stage.gdck", 0.01, "settle"},
        Stop{"KILL", "prepared.gdck", 0.5 * t.relax, "relax"},
        Stop{"KILL", "relaxed.gdck", 0.001, "impact"}, Stop{"KILL", "impact.gdck", 0.01, "impact"},
        Stop{"KILL", "impact.previous.gdck", 0.03, "impact"},
        Stop{"TERM", "impact.gdck", 0.02, "impact"}}) {
    SCOPED_TRACE(fmt::format("SIG{} {:.2f} s after {}, in the {}", stop.signal, stop.delay,
                             stop.after, stop.stage));
    const auto run = dir / fmt::format("{}-{}-{:.2f}", stop.signal, stop.stage, stop.delay);
    const auto stopped = test::run_shell(
        fmt::format("bash -c '{} run {} --out {} --threads 2 --quiet & pid=$!; "
                    "while [ ! -e {}/{} ] && kill -0 $pid 2>/dev/null; do sleep 0.005; done; "
                    "sleep {:.3f}; kill -{} $pid; wait $pid'",
                    GDRAG_BINARY, config.string(), run.string(), run.string(), stop.after,
                    stop.delay, stop.signal, stop.signal));
    if (stopped.exit_code == 0) {
      ADD_FAILURE() << "the run ended before the signal: " << stopped.output;
      continue;
    }
    if (std::string(stop.signal) == "TERM") {
      EXPECT_EQ(stopped.exit_code, 128 + SIGTERM) << stopped.output;
      EXPECT_THAT(stopped.output, HasSubstr("gdrag: stopped (SIGTERM)"));
      EXPECT_THAT(stopped.output, HasSubstr("--resume"));
      EXPECT_TRUE(std::filesystem::exists(run / "impact.gdck")) << "no checkpoint at the stop";
    }
    // Resumed on one thread: the results do not depend on the thread count.
    const auto resumed = test::run_gdrag(
        fmt::format("run {} --out {} --threads 1 --quiet --resume", config.string(), run.string()));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    test::expect_same_impact_outputs(reference, run, 11);
  }
}

TEST(Resume, RefusesAnotherConfigOrNothingToResume) {
  test::TempDir dir;
  const auto config = dir / "impact.toml";
  test::write_text(config, resume_config());
  const auto empty = test::run_gdrag(
      fmt::format("run {} --out {} --quiet --resume", config.string(), (dir / "none").string()));
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_THAT(empty.output, HasSubstr("holds no checkpoint of this run to continue from"));

  const auto run = dir / "run";
  ASSERT_EQ(test::run_gdrag(fmt::format("run {} --out {} --quiet --set projectile.v0=0.2 "
                                        "--set simulation.duration=0.001",
                                        config.string(), run.string()))
                .exit_code,
            0);
  const auto other =
      test::run_gdrag(fmt::format("run {} --out {} --quiet --resume --set projectile.v0=0.3 "
                                  "--set simulation.duration=0.001",
                                  config.string(), run.string()));
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_THAT(other.output, HasSubstr("the run was made with projectile.v0 = 0.2"));
  // The checkpoint interval only paces the run: a resume may change it.
  const auto paced = test::run_gdrag(
      fmt::format("run {} --out {} --quiet --resume --set projectile.v0=0.2 "
                  "--set simulation.duration=0.001 --set output.checkpoint_interval=5",
                  config.string(), run.string()));
  EXPECT_EQ(paced.exit_code, 0) << paced.output;
}

}  // namespace
}  // namespace gdrag::scenario
