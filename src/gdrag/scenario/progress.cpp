#include "gdrag/scenario/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace gdrag::scenario {
namespace {

// How often the line is redrawn on a terminal, and written to a log otherwise (*assumed*).
constexpr double kTerminalPeriod = 0.25;
constexpr double kLinePeriod = 10.0;
constexpr int kBarWidth = 24;

}  // namespace

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  if (seconds >= 3600) return fmt::format("{:.1f} h", seconds / 3600);
  // Whole seconds first, so that 119.7 s reads 2 min 00 s, not 1 min 60 s.
  const long long whole = std::llround(std::max(seconds, 0.0));
  if (whole < 60) return fmt::format("{} s", whole);
  return fmt::format("{} min {:02} s", whole / 60, whole % 60);
}

Progress::Mode Progress::detect() {
  return isatty(fileno(stderr)) ? Mode::terminal : Mode::lines;
}

Progress::Progress(Mode mode, std::FILE* out) : mode_(mode), out_(out) {}

void Progress::begin(const std::string& stage, double time_limit, std::size_t particles,
                     std::function<StageStatus()> status) {
  stage_ = stage;
  status_ = std::move(status);
  time_limit_ = time_limit;
  particles_ = particles;
  started_ = last_shown_ = Clock::now();
  last_time_ = 0.0;
  last_steps_ = 0;
}

std::string Progress::line(double stage_time, std::uint64_t steps) const {
  const double wall = std::chrono::duration<double>(Clock::now() - started_).count();
  const double fraction = time_limit_ > 0 ? std::clamp(stage_time / time_limit_, 0.0, 1.0) : 0.0;
  const double rate = wall > 0 ? static_cast<double>(steps) * particles_ / wall : 0.0;
  const double eta = stage_time > 0 ? (time_limit_ - stage_time) * wall / stage_time : NAN;
  const int filled = static_cast<int>(fraction * kBarWidth);
  const std::string bar =
      mode_ == Mode::terminal
          ? fmt::format("[{}{}] ", std::string(filled, '#'), std::string(kBarWidth - filled, '.'))
          : "";
  std::string text =
      fmt::format("{:<8} {}{:3.0f}%  t = {:.4g} / {:.4g} s  ETA <= {}  {:.3g} particle-steps/s",
                  stage_, bar, 100 * fraction, stage_time, time_limit_, duration_text(eta), rate);
  if (!status_) return text;
  const StageStatus status = status_();
  if (!status.note.empty()) text += "  " + status.note;
  if (status.expected_end && stage_time > 0 && *status.expected_end < time_limit_)
    text += fmt::format(", end in ~{} at this pace",
                        duration_text((*status.expected_end - stage_time) * wall / stage_time));
  return text;
}

void Progress::update(double stage_time, std::uint64_t steps) {
  if (mode_ == Mode::off) return;
  last_time_ = stage_time;
  last_steps_ = steps;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_shown_).count();
  if (since < (mode_ == Mode::terminal ? kTerminalPeriod : kLinePeriod)) return;
  last_shown_ = now;
  if (mode_ == Mode::terminal)
    fmt::print(out_, "\r{}\x1b[K", line(stage_time, steps));
  else
    fmt::print(out_, "{}\n", line(stage_time, steps));
  std::fflush(out_);
}

void Progress::end(const std::string& note) {
  status_ = {};  // it may refer to the stage's locals
  if (mode_ == Mode::off) return;
  const double wall = std::chrono::duration<double>(Clock::now() - started_).count();
  fmt::print(out_, "{}{:<8} done in {} wall: {}\n", mode_ == Mode::terminal ? "\r\x1b[K" : "",
             stage_, duration_text(wall), note);
  std::fflush(out_);
}

}  // namespace gdrag::scenario
