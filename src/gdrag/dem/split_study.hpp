#pragma once
// How a bed would split over many ranks, computed from its grains without running it, for
// planning a cluster run: the engine's slabs (whole cell planes across the grid's slowest axis,
// decomposition.hpp) and, for comparison, columns (each slab cut again across the next axis)
// and blocks (cut along all three axes), each part holding one cell layer of ghosts around it,
// as a slab does. Every cut is a cut_planes() of the grains in the layers across it, so a part
// is as even as whole cell layers allow. Only slabs are what the engine runs today.
//
// With a per-step cost model (compute at a rate per core, a ghost update to each neighbor over
// a network of given latency and bandwidth, and the step's reductions), a split also gives the
// step time one should expect: the busiest rank's compute plus the busiest rank's messages
// (the engine does not overlap the two).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gdrag/core/vec.hpp"

namespace gdrag::dem {

// The grains in each cell of the grid a rebuild would bin them in (cells as wide as the
// largest grain's diameter plus the skin; the axis with most cells slowest).
struct CellCounts {
  std::array<std::int64_t, 3> cells{};  // along the grid's axes, fastest first
  std::vector<std::uint32_t> grains;    // cell (x, y, z) at x + cells[0] (y + cells[1] z)
  std::uint64_t total = 0;
  double cell_size = 0.0;
};
CellCounts count_cells(const std::vector<Vec3>& positions, double largest_grain_radius,
                       double skin);

enum class SplitLayout { slabs, columns, blocks };
const char* layout_name(SplitLayout layout);

struct SplitStudy {
  SplitLayout layout = SplitLayout::slabs;
  int ranks = 0;
  std::array<int, 3> parts{1, 1, 1};  // along the grid's axes, fastest first
  std::uint64_t most_owned = 0, fewest_owned = 0;
  double mean_owned = 0.0;
  std::uint64_t most_ghosts = 0, total_ghosts = 0;
  double most_ghosts_per_owned = 0.0;  // the largest ratio of any rank (empty ranks left out)
  int empty_ranks = 0;
  // Ranks whose ghosts a rank holds or that hold its grains: the most messages a rank
  // receives in a step's ghost update.
  int most_neighbors = 0;
  // The busiest rank's work in owned grains' worth: its grains, and its ghosts at
  // kGhostWork each (pairs across a boundary are evaluated on both sides).
  double most_work = 0.0;
  double most_bytes = 0.0;  // the most bytes a rank receives in a step's ghost update
  double imbalance() const { return mean_owned > 0 ? most_owned / mean_owned : 0.0; }
  double ghosts_per_owned() const {
    return mean_owned > 0 ? total_ghosts / (mean_owned * ranks) : 0.0;
  }
};

// What a ghost costs its rank in a step, in owned grains' worth (*assumed*): it is updated
// (nine doubles) and half its pairs, those with owned grains, are evaluated here too.
inline constexpr double kGhostWork = 0.5;
// Bytes of one ghost in a step's update: position, velocity and spin.
inline constexpr double kGhostBytes = 9 * sizeof(double);

// The split of `counts` over `ranks` in `layout` with the fewest ghosts in all (over every way
// to factor the ranks into parts along the axes the layout cuts; slabs cut the slowest alone).
SplitStudy study_split(const CellCounts& counts, SplitLayout layout, int ranks);
// The same for each of `ranks`, the grains' sums over boxes of cells computed once.
std::vector<SplitStudy> study_splits(const CellCounts& counts, SplitLayout layout,
                                     const std::vector<int>& ranks);

struct Network {
  double rate_per_core = 1.6e7;  // particle-steps/s of one core (measured: docs/parallel.md)
  double latency = 1.5e-6;       // s a message (*assumed*: an InfiniBand HDR cluster)
  double bandwidth = 20e9;       // bytes/s (*assumed*: HDR's 25 GB/s line rate, less overhead)
};

struct StepCost {
  double compute = 0.0, communication = 0.0;
  double total() const { return compute + communication; }
};
// The busiest rank's compute, the busiest rank's ghost update and the step's reductions (the
// drift bounds, the projectile's contact forces: two trees of log2(ranks) messages).
StepCost step_cost(const SplitStudy& split, const Network& network);

}  // namespace gdrag::dem
