#pragma once
// A campaign runner for tests: a bed's "checkpoint" is a text file, and a run writes a synthetic
// trajectory with a known drag law (C_gd = 1.2 at g = 0, 2.1/v0 + 1.3 with gravity, as in the
// paper) and a summary.json. It counts what it was asked to do, can fail chosen jobs, and can
// hold the first runs until several are running at once, to prove they overlap.
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "gdrag/analysis/synthetic.hpp"
#include "gdrag/campaign/campaign_runner.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "support/test_support.hpp"

namespace gdrag::campaign::test_support {

inline double synthetic_cgd(double g_tilde, double v0) {
  return g_tilde > 0.0 ? 2.1 / v0 + 1.3 : 1.2;
}

class SyntheticRunner : public CampaignRunner {
 public:
  std::map<std::string, double> bulk_density = {{"P9230", 30.0}, {"P9270", 70.0}};
  std::set<std::string> fail;  // bed names or run labels that fail
  int rendezvous = 0;          // hold runs until this many run at once (0: do not)

  void prepare_bed(const BedJob& bed) override {
    count(prepared, bed.name);
    if (fail.contains(bed.name)) gdrag::fail("bed {}: preparation failed (as asked)", bed.name);
    io::ensure_directory(bed.dir);
    test::write_text(bed.checkpoint, "synthetic checkpoint\n");
  }

  void run_impact(const RunJob& run) override {
    count(ran, run.label);
    const Running running(*this);
    if (fail.contains(run.label)) gdrag::fail("run {}: failed (as asked)", run.label);
    if (!std::filesystem::exists(std::filesystem::path(argument_after(run, "--from"))))
      gdrag::fail("run {}: its checkpoint is missing", run.label);
    analysis::SyntheticImpact spec;
    spec.bulk_density = bulk_density.at(run.bed);
    spec.gravity = run.gravity;
    spec.v0 = run.v0;
    spec.gamma = analysis::gamma_from_cgd(synthetic_cgd(run.g_tilde, run.v0), spec.bulk_density,
                                          spec.diameter);
    spec.kappa = run.g_tilde > 0.0 ? 3.0 : 0.0;
    spec.noise = {1e-5, 0.002, 0.05};
    spec.seed = std::hash<std::string>{}(run.label);
    io::write_trajectory(run.dir / "trajectory.csv", analysis::synthesize_drag_trajectory(spec));
    io::write_json(run.dir / "summary.json", {{"stop_reason", "rest"}});
  }

  std::map<std::string, int> prepared, ran;
  int most_at_once = 0;

 private:
  static std::string argument_after(const RunJob& run, const std::string& option) {
    for (std::size_t i = 0; i + 1 < run.arguments.size(); ++i)
      if (run.arguments[i] == option) return run.arguments[i + 1];
    return "";
  }

  void count(std::map<std::string, int>& counter, const std::string& name) {
    const std::lock_guard lock(mutex_);
    ++counter[name];
  }

  // Counts a run as running while it lives; the first runs wait at the rendezvous.
  class Running {
   public:
    explicit Running(SyntheticRunner& runner) : runner_(runner) {
      std::unique_lock lock(runner_.mutex_);
      runner_.most_at_once = std::max(runner_.most_at_once, ++runner_.active_);
      if (runner_.active_ >= runner_.rendezvous) runner_.met_ = true;
      runner_.changed_.notify_all();
      runner_.changed_.wait_for(lock, std::chrono::seconds(5), [&] { return runner_.met_; });
    }
    ~Running() {
      const std::lock_guard lock(runner_.mutex_);
      --runner_.active_;
    }
    Running(const Running&) = delete;
    Running& operator=(const Running&) = delete;

   private:
    SyntheticRunner& runner_;
  };

  std::mutex mutex_;
  std::condition_variable changed_;
  int active_ = 0;
  bool met_ = false;
};

}  // namespace gdrag::campaign::test_support
