#pragma once
// The gnuplot scripts behind gdrag's figures; data travel inline as datablocks and each figure is
// rendered through io::render_gnuplot (so it appears whole or not at all).
#include <filesystem>
#include <string>
#include <vector>

#include "gdrag/analysis/drag_law.hpp"
#include "gdrag/analysis/trajectory_analysis.hpp"

namespace gdrag::analysis {

// The fitted law's v(z) over [from, to], `count` points.
std::vector<std::vector<double>> model_curve(const DragLaw& law, double v0, double entry_depth,
                                             double from, double to, std::size_t count = 200);

// One fit: v against z with the fitted curve above, residuals below.
void plot_fit(const TrajectoryAnalysis& analysis,
              const std::vector<std::filesystem::path>& outputs);

// The prediction: v(z) and z(t).
void plot_prediction(const DragMotion& motion, const std::string& title,
                     const std::vector<std::filesystem::path>& outputs);

}  // namespace gdrag::analysis
