// The cross-run laws on a synthetic campaign whose answers are known.
#include "gdrag/analysis/run_summary.hpp"

#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "gdrag/analysis/synthetic.hpp"
#include "gdrag/io/gnuplot.hpp"
#include "support/test_support.hpp"

namespace gdrag::analysis {
namespace {

// One synthetic run per (g̃, v0) of P9230, with C_gd and κ as functions of them.
template <class Cgd, class Kappa>
std::vector<std::filesystem::path> write_runs(const test::TempDir& dir,
                                              const std::vector<double>& gravities,
                                              const std::vector<double>& speeds, Cgd cgd_of,
                                              Kappa kappa_of) {
  std::vector<std::filesystem::path> runs;
  int seed = 1;
  for (double g_tilde : gravities)
    for (double v0 : speeds) {
      SyntheticImpact spec;
      spec.gravity = 9.81 * g_tilde;
      spec.v0 = v0;
      spec.gamma = gamma_from_cgd(cgd_of(g_tilde, v0), spec.bulk_density, spec.diameter);
      spec.kappa = kappa_of(g_tilde);
      spec.noise = {1e-5, 0.002, 0.05};
      spec.seed = seed++;
      const auto run = dir / fmt::format("g{}_v{}", g_tilde, v0);
      std::filesystem::create_directories(run);
      io::write_trajectory(run / "trajectory.csv", synthesize_drag_trajectory(spec));
      test::write_text(run / "run.json",
                       fmt::format(R"({{"g_tilde": {}, "material": "P9230"}})", g_tilde));
      runs.push_back(run);
    }
  return runs;
}

// Microgravity runs with C_gd = 1.2 and 1 g runs with C'_gd = 2.1/v0 + 1.3 (κ = 3 N/m).
std::vector<std::filesystem::path> write_campaign(const test::TempDir& dir) {
  return write_runs(
      dir, {0.0, 1.0}, {0.9, 1.3, 1.7, 2.1},
      [](double g_tilde, double v0) { return g_tilde > 0 ? 2.1 / v0 + 1.3 : 1.2; },
      [](double g_tilde) { return g_tilde > 0 ? 3.0 : 0.0; });
}

TEST(RunSummary, RecoversThePaperLawsFromASyntheticCampaign) {
  test::TempDir dir;
  SummaryOptions options;
  options.figures = io::gnuplot_available();
  const Summary s = summarize_runs(write_campaign(dir), options, dir / "out");
  ASSERT_EQ(s.runs.size(), 8u);
  ASSERT_EQ(s.laws.groups.size(), 2u);
  const DragGroup& micro = s.laws.groups[0];
  EXPECT_NEAR(micro.cgd.mean, 1.2, 4 * micro.cgd.error);  // 4σ of the weighted mean
  ASSERT_TRUE(s.laws.k && s.laws.c_inf);
  EXPECT_NEAR(s.laws.k->mean, 2.1, 4 * s.laws.k->error);
  EXPECT_NEAR(s.laws.c_inf->mean, 1.3, 4 * s.laws.c_inf->error);
  ASSERT_TRUE(s.laws.stress_through_zero);
  // F/A = C_gd ρ_b v² exactly at g = 0; the acceleration noise (0.05 m/s²) spreads the points.
  EXPECT_NEAR(s.laws.stress_through_zero->slope, 1.2, 4 * s.laws.stress_through_zero->slope_err);
  ASSERT_FALSE(s.laws.peaks.empty());
  // With no entry transient the peak is the entry drag C_gd ρ_b A v0²: β = 2, w = C_gd A v_b²
  // (2 % allows for the 2 ms smoothing of a force that falls ≈ 1 %/ms at v0 = 2 m/s).
  EXPECT_NEAR(s.laws.peaks[0].beta, 2.0, 0.04);
  EXPECT_NEAR(s.laws.peaks[0].w, 1.2 * 8.0425e-4, 0.02 * 1.2 * 8.0425e-4);
  for (const char* name : {"summary.csv", "summary.md", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / name)) << name;
  if (options.figures) {
    for (const char* name : {"fig2_vz.png", "fig3_cgd.svg", "fig4_stress.png", "fig5_peak.svg"})
      EXPECT_TRUE(std::filesystem::exists(dir / "out" / name)) << name;
  }
}

TEST(RunSummary, TheDepthTermAcrossGravitiesIsALineThroughZero) {
  // κ = 5 g̃ N/m at g̃ = 0.166, 0.38 and 1 (three speeds each), C_gd 1.3 throughout.
  test::TempDir dir;
  const auto runs = write_runs(
      dir, {0.166, 0.38, 1.0}, {0.9, 1.5, 2.1}, [](double, double) { return 1.3; },
      [](double g_tilde) { return 5.0 * g_tilde; });
  SummaryOptions options;
  options.figures = io::gnuplot_available();
  const Summary s = summarize_runs(runs, options, dir / "out");
  ASSERT_EQ(s.laws.kappa_laws.size(), 1u);
  const KappaLaw& law = s.laws.kappa_laws[0];
  EXPECT_EQ(law.material, "P9230");
  EXPECT_EQ(law.line.points, 9u);
  // The fits recover each κ to a few mN/m (their own tests); the slope to well under 1 %.
  EXPECT_NEAR(law.line.slope, 5.0, 0.02);
  ASSERT_EQ(s.laws.groups.size(), 3u);
  for (const DragGroup& g : s.laws.groups) {
    ASSERT_TRUE(g.kappa && g.kappa_scaled) << g.g_tilde;
    EXPECT_NEAR(g.kappa->mean, 5.0 * g.g_tilde, 0.03) << g.g_tilde;
    // κ/(ρ_b g A) with ρ_b 30 kg/m³ and A = π (0.016 m)²: the same at every gravity.
    EXPECT_NEAR(g.kappa_scaled->mean, 5.0 / (30.0 * 9.81 * 8.0425e-4), 0.05) << g.g_tilde;
  }
  if (options.figures) {
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "fig6_kappa.png"));
  }
}

// A sensitivity study's runs share one launch speed: their fitted v0 scatter by a few per cent,
// too little for a law against v0. The mean C_gd per group stays; neither law is fitted.
TEST(RunSummary, RunsOfOneLaunchSpeedGiveNoLawAgainstV0) {
  test::TempDir dir;
  const auto runs = write_runs(
      dir, {0.0, 1.0}, {1.44, 1.46, 1.48}, [](double, double) { return 1.3; },
      [](double g_tilde) { return 3.0 * g_tilde; });
  SummaryOptions options;
  options.figures = false;
  const Summary s = summarize_runs(runs, options, dir / "out");
  ASSERT_EQ(s.laws.groups.size(), 2u);
  for (const DragGroup& g : s.laws.groups) {
    EXPECT_EQ(g.runs.size(), 3u);
    EXPECT_FALSE(g.inverse_speed) << g.g_tilde;
  }
  EXPECT_FALSE(s.laws.k);
  EXPECT_TRUE(s.laws.peaks.empty());
  ASSERT_TRUE(s.laws.stress_through_zero) << "the stress line does not need a span of speeds";
}

TEST(RunSummary, AFailedRunIsReportedNotFatal) {
  test::TempDir dir;
  std::vector<std::filesystem::path> runs = write_campaign(dir);
  test::write_text(runs[0] / "trajectory.csv", "time,x,y,z\n0,0,0,1\n");
  SummaryOptions options;
  options.figures = false;
  const Summary s = summarize_runs(runs, options, dir / "out");
  EXPECT_FALSE(s.runs[0].analysis);
  EXPECT_NE(s.runs[0].error.find("too few"), std::string::npos) << s.runs[0].error;
  EXPECT_NE(test::read_text(dir / "out" / "summary.csv").find("failed"), std::string::npos);
}

// The table carries what each simulated impact cost, read from the run's own summary.json; a run
// without one (an experiment) leaves the cells empty.
TEST(RunSummary, TheTableGivesEachSimulatedRunsWallTimeAndRate) {
  test::TempDir dir;
  std::vector<std::filesystem::path> runs = write_campaign(dir);
  test::write_text(runs[1] / "summary.json", R"({"threads": 2, "stages": [
      {"stage": "impact", "steps": 18494, "wall_time": 260.25, "particle_steps_per_second": 2.9e7}]})");
  SummaryOptions options;
  options.figures = false;
  const Summary s = summarize_runs(runs, options, dir / "out");
  EXPECT_FALSE(s.runs[0].cost);
  ASSERT_TRUE(s.runs[1].cost);
  EXPECT_EQ(s.runs[1].cost->wall_time, 260.25);
  EXPECT_EQ(s.runs[1].cost->steps, 18494u);
  const std::string csv = test::read_text(dir / "out" / "summary.csv");
  EXPECT_NE(csv.find(",wall_time,particle_steps_per_second\n"), std::string::npos);
  EXPECT_NE(csv.find(",260.25,2.9e+07\n"), std::string::npos) << csv;
  EXPECT_NE(test::read_text(dir / "out" / "summary.md").find("| 260.2 | 2.9e+07 |"),
            std::string::npos);
}

// The titled series drawn from data in each `plot` command of a script: (title, linetype).
// Fits drawn as functions share their data's colour by design and are left out.
std::vector<std::vector<std::pair<std::string, int>>> panels_of(const std::string& script) {
  static const std::regex series(R"re(\$\w+ using [^,]*? lc (\d+) title "([^"]*)")re");
  std::vector<std::vector<std::pair<std::string, int>>> panels;
  std::istringstream lines(script);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("plot ", 0) != 0) continue;
    panels.emplace_back();
    for (auto it = std::sregex_iterator(line.begin(), line.end(), series);
         it != std::sregex_iterator(); ++it)
      panels.back().emplace_back((*it)[2].str(), std::stoi((*it)[1].str()));
  }
  return panels;
}

// Two beds at g = 0 and 1 hit at the paper's five launch speeds, where (as at 1 g in the DEM) the
// fitted entry speed lies below the launch speed; and in one panel two variants at one speed.
// Within a panel no two series share a colour, and a speed has one colour in every panel of
// Figs. 2 and 4.
TEST(RunSummary, EachLaunchSpeedHasOneColourAndNoPanelRepeatsOne) {
  test::TempDir dir;
  std::vector<std::filesystem::path> runs;
  int seed = 1;
  for (double rho : {30.0, 70.0})
    for (double g_tilde : {0.0, 1.0})
      for (double launch : {0.42, 0.73, 0.93, 1.5, 2.5}) {
        SyntheticImpact spec;
        spec.bulk_density = rho;
        spec.gravity = 9.81 * g_tilde;
        // 0.01–0.04 m/s below the launch speed at 1 g, as in the committed runs.
        spec.v0 = launch - (g_tilde > 0 ? 0.01 * (1 + seed % 4) : 0.0);
        spec.gamma = gamma_from_cgd(1.3, rho, spec.diameter);
        spec.kappa = 3.0 * g_tilde;
        spec.seed = seed++;
        io::Trajectory t = synthesize_drag_trajectory(spec);
        t.meta.v0 = launch;
        const auto run = dir / fmt::format("rho{}_g{}_v{}", rho, g_tilde, launch);
        std::filesystem::create_directories(run);
        io::write_trajectory(run / "trajectory.csv", t);
        test::write_text(run / "run.json", fmt::format(R"({{"g_tilde": {}, "material": "{}"}})",
                                                       g_tilde, rho < 50 ? "P9230" : "P9270"));
        runs.push_back(run);
      }
  // A second run at 1.5 m/s in the first panel (another seed): a variant of one point.
  SyntheticImpact variant;
  variant.bulk_density = 30.0;
  variant.v0 = 1.5;
  variant.gamma = gamma_from_cgd(1.25, 30.0, variant.diameter);
  variant.seed = 99;
  const auto run = dir / "rho30_g0_v1.5_variant";
  std::filesystem::create_directories(run);
  io::write_trajectory(run / "trajectory.csv", synthesize_drag_trajectory(variant));
  test::write_text(run / "run.json", R"({"g_tilde": 0, "material": "P9230"})");
  runs.push_back(run);

  SummaryOptions options;
  options.figures = false;
  const Summary s = summarize_runs(runs, options, dir / "out");
  ASSERT_EQ(s.laws.groups.size(), 4u);
  std::map<std::string, int> colour_of_speed;
  std::size_t checked = 0;
  for (const SummaryFigure& figure : summary_figure_scripts(s.runs, s.laws, options)) {
    for (const auto& panel : panels_of(figure.script)) {
      std::set<int> colours;
      for (const auto& [title, colour] : panel) {
        EXPECT_TRUE(colours.insert(colour).second)
            << figure.stem << ": colour " << colour << " twice in a panel (" << title << ")";
        if (figure.stem != "fig2_vz" && figure.stem != "fig4_stress") continue;
        ++checked;
        // A speed's own colour: "v_0 = 1.50"; the variant that shares it is named.
        if (title.rfind("v_0 = ", 0) != 0) continue;
        const auto [it, first] = colour_of_speed.emplace(title, colour);
        EXPECT_EQ(it->second, colour) << figure.stem << ": " << title;
      }
    }
  }
  EXPECT_EQ(checked, 21u + 11u);  // Fig. 2: every run; Fig. 4: the 11 runs at g = 0
  EXPECT_EQ(colour_of_speed.size(), 5u);
}

}  // namespace
}  // namespace gdrag::analysis
