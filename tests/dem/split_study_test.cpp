// The split study on beds whose answer is known by hand: a uniform block of cells, and the
// engine's own slabs of a real grid.
#include <gtest/gtest.h>

#include "gdrag/dem/decomposition.hpp"
#include "gdrag/dem/split_study.hpp"

namespace gdrag::dem {
namespace {

// n × n × n cells with `per_cell` grains each.
CellCounts uniform(std::int64_t n, std::uint32_t per_cell) {
  CellCounts c;
  c.cells = {n, n, n};
  c.grains.assign(n * n * n, per_cell);
  c.total = static_cast<std::uint64_t>(n * n * n) * per_cell;
  c.cell_size = 1.0;
  return c;
}

TEST(SplitStudy, SlabsOfAUniformBlockHoldOnePlaneOfGhostsOnEitherSide) {
  const SplitStudy s = study_split(uniform(12, 2), SplitLayout::slabs, 4);
  EXPECT_EQ(s.parts, (std::array<int, 3>{1, 1, 4}));
  EXPECT_EQ(s.most_owned, 3u * 144 * 2);  // 3 planes of 12 × 12 cells
  EXPECT_EQ(s.fewest_owned, s.most_owned);
  EXPECT_DOUBLE_EQ(s.imbalance(), 1.0);
  // The inner slabs hold two planes of ghosts, the outer ones one: 6 planes over 12 owned.
  EXPECT_EQ(s.most_ghosts, 2u * 144 * 2);
  EXPECT_DOUBLE_EQ(s.ghosts_per_owned(), 6.0 / 12.0);
  EXPECT_EQ(s.most_neighbors, 2);
}

TEST(SplitStudy, BlocksOfAUniformCubeAreCubes) {
  const SplitStudy s = study_split(uniform(8, 1), SplitLayout::blocks, 8);
  EXPECT_EQ(s.parts, (std::array<int, 3>{2, 2, 2}));
  EXPECT_DOUBLE_EQ(s.imbalance(), 1.0);
  // A 4³ cube in a corner holds the layer of 4 × 4 cells beyond each of its three inner faces,
  // the 4 cells along each of its three inner edges and the one cell at its inner corner.
  EXPECT_EQ(s.most_ghosts, 3u * 16 + 3u * 4 + 1);
  EXPECT_EQ(s.most_neighbors, 7);
}

TEST(SplitStudy, ColumnsOfAUniformCubeCutTheTwoSlowestAxes) {
  const SplitStudy s = study_split(uniform(8, 1), SplitLayout::columns, 4);
  EXPECT_EQ(s.parts, (std::array<int, 3>{1, 2, 2}));
  EXPECT_DOUBLE_EQ(s.imbalance(), 1.0);
  EXPECT_EQ(s.most_ghosts, 2u * 4 * 8 + 8);  // two faces of 4 × 8 cells and one edge of 8
}

// The study's slabs are the engine's: cut_planes() of the grains in each plane.
TEST(SplitStudy, SlabsAreCutWhereTheEngineCutsThem) {
  CellCounts c;
  c.cells = {1, 1, 6};
  c.grains = {5, 1, 1, 1, 1, 5};
  c.total = 14;
  const SplitStudy s = study_split(c, SplitLayout::slabs, 2);
  const std::vector<std::int64_t> first = cut_planes({5, 1, 1, 1, 1, 5}, 2);
  ASSERT_EQ(first, (std::vector<std::int64_t>{0, 3, 6}));
  EXPECT_EQ(s.most_owned, 7u);
  EXPECT_EQ(s.most_ghosts, 1u);
}

TEST(SplitStudy, TheStepCostIsTheBusiestRanksComputeAndMessages) {
  const SplitStudy s = study_split(uniform(12, 2), SplitLayout::slabs, 4);
  Network n;
  n.rate_per_core = 1e6;
  n.latency = 1e-6;
  n.bandwidth = 1e9;
  const StepCost cost = step_cost(s, n);
  EXPECT_DOUBLE_EQ(cost.compute, (864 + kGhostWork * 576) / 1e6);
  // Two ghost updates received, 576 ghosts of 72 bytes, and two reductions of log2(4) steps.
  EXPECT_DOUBLE_EQ(cost.communication, 2e-6 + 576 * kGhostBytes / 1e9 + 2 * 2 * 1e-6);
}

}  // namespace
}  // namespace gdrag::dem
