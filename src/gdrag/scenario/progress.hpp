#pragma once
// Progress of a long run on stderr: stage, simulated time against the stage's limit, ETA and
// particle-steps/s. On a terminal one line redrawn in place; otherwise a plain line now and then,
// so that logs stay readable.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

namespace gdrag::scenario {

// What a stage can say about itself when its line is drawn: a note (the projectile's depth and
// speed) and the simulated time at which it expects to end, if sooner than its limit.
struct StageStatus {
  std::string note;
  std::optional<double> expected_end;
};

// "45 s", "2 min 05 s", "1.3 h"; "?" for a duration not known.
std::string duration_text(double seconds);

class Progress {
 public:
  enum class Mode { off, terminal, lines };
  // Mode::terminal when stderr is a terminal, Mode::lines otherwise.
  static Mode detect();
  explicit Progress(Mode mode, std::FILE* out = stderr);

  // A new stage that ends at `time_limit` simulated seconds at the latest.
  // `status`, if given, is asked only when a line is drawn.
  void begin(const std::string& stage, double time_limit, std::size_t particles,
             std::function<StageStatus()> status = {});
  // `stage_time` simulated seconds and `steps` steps into the stage; cheap when nothing is due.
  void update(double stage_time, std::uint64_t steps);
  // Ends the stage with a short note (why it ended).
  void end(const std::string& note);

 private:
  using Clock = std::chrono::steady_clock;
  std::string line(double stage_time, std::uint64_t steps) const;

  Mode mode_;
  std::FILE* out_;
  std::string stage_;
  double time_limit_ = 0.0;
  std::size_t particles_ = 0;
  std::function<StageStatus()> status_;
  Clock::time_point started_, last_shown_;
  double last_time_ = 0.0;
  std::uint64_t last_steps_ = 0;
};

}  // namespace gdrag::scenario
