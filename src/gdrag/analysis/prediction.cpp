#include "gdrag/analysis/prediction.hpp"

#include <cmath>
#include <numbers>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"

namespace gdrag::analysis {
namespace {

void require_positive(double value, const char* option) {
  if (!(std::isfinite(value) && value > 0.0)) fail("{} must be positive (got {})", option, value);
}

}  // namespace

Prediction predict_impact(const PredictionInput& in) {
  require_positive(in.bulk_density, "--bulk-density");
  require_positive(in.diameter, "--diameter");
  require_positive(in.mass, "--mass");
  require_positive(in.v0, "--v0");
  if (!(std::isfinite(in.gravity) && in.gravity >= 0.0))
    fail("--gravity must be zero or positive (got {})", in.gravity);
  const bool microgravity = in.gravity / in.earth_gravity < in.microgravity_g_tilde;
  Prediction p;
  if (in.cgd) {
    require_positive(*in.cgd, "--cgd");
    p.cgd = *in.cgd;
    p.cgd_law = "given";
  } else if (in.measured) {
    const double k = in.k.value_or(in.measured->k), c_inf = in.c_inf.value_or(in.measured->c_inf);
    p.cgd = k / in.v0 + c_inf;
    p.cgd_law = fmt::format("{}: C'_gd = k/v0 + C_inf = {:.4g}/{} + {:.4g}",
                            in.measured->description, k, in.v0, c_inf);
  } else if (microgravity) {
    p.cgd = 1.2;
    p.cgd_law = "paper, microgravity: C_gd = 1.2";
  } else {
    const double k = in.k.value_or(2.1), c_inf = in.c_inf.value_or(1.3);
    p.cgd = k / in.v0 + c_inf;
    p.cgd_law =
        fmt::format("paper, with gravity: C'_gd = k/v0 + C_inf = {}/{} + {}", k, in.v0, c_inf);
  }
  if (in.kappa) {
    if (!(std::isfinite(*in.kappa) && *in.kappa >= 0.0))
      fail("--kappa must be zero or positive (got {})", *in.kappa);
    p.kappa = *in.kappa;
  } else if (in.measured) {
    p.kappa = in.measured->kappa;
  } else if (!microgravity) {
    fail(
        "--kappa is needed at g = {} m/s²: the paper publishes no value for the depth term "
        "(fit one with `gdrag fit` on a run at this gravity, or give --kappa 0 for none)",
        in.gravity);
  }
  const double area = std::numbers::pi * in.diameter * in.diameter / 4.0;
  p.gamma = p.cgd * in.bulk_density * area;
  const DragLaw law{in.mass, p.gamma, p.kappa, in.gravity};
  const double time_scale = in.mass / (p.gamma * in.v0);
  const double interval = in.interval.value_or(time_scale / 200.0);
  require_positive(interval, "--dt");
  const std::optional<double> stop = stopping_depth(law, in.v0, 0.0);
  double horizon = in.depth.value_or(3.0 * in.mass / p.gamma);
  if (stop) horizon = std::max(horizon, *stop);
  p.motion = integrate_drag_motion(law, in.v0, 0.0, interval, 1e4 * time_scale, horizon);
  if (!stop && in.gravity > 0.0) p.terminal_speed = std::sqrt(in.mass * in.gravity / p.gamma);
  if (in.depth) {
    const auto& s = p.motion.samples;
    for (std::size_t i = 1; i < s.size(); ++i) {
      if (s[i].depth < *in.depth) continue;
      const double f = (*in.depth - s[i - 1].depth) / (s[i].depth - s[i - 1].depth);
      p.time_to_depth = s[i - 1].time + f * (s[i].time - s[i - 1].time);
      break;
    }
  }
  return p;
}

void write_prediction(const std::filesystem::path& csv, const Prediction& p) {
  io::write_file_atomically(csv, [&](std::ostream& out) {
    io::CsvWriter writer(out, {"time", "depth", "speed", "acceleration"});
    for (const MotionSample& s : p.motion.samples)
      writer.row(s.time, s.depth, s.speed, s.acceleration);
    if (p.motion.stop_time) writer.row(*p.motion.stop_time, *p.motion.stop_depth, 0.0, 0.0);
  });
}

}  // namespace gdrag::analysis
