#include "gdrag/dem/force_blocks.hpp"

#include <algorithm>
#include <numeric>

namespace gdrag::dem {

void ForceBlocks::split(const GrainPairList& pairs, std::uint32_t grains) {
  const std::vector<std::uint32_t> old_start = std::move(start_);
  const std::vector<double> old_seconds = std::move(seconds_);
  const std::uint32_t grains_per_block = grains_per_block_;
  const std::vector<std::uint32_t>& row_start = pairs.row_start;
  start_.assign(1, 0);
  const std::uint32_t wanted = std::clamp<std::uint32_t>(grains / grains_per_block, 1, kMostBlocks);
  auto work_before = [&](std::uint32_t i) {
    return static_cast<std::uint64_t>(row_start[i]) + 4 * static_cast<std::uint64_t>(i);
  };
  const std::uint64_t total = work_before(grains);
  std::uint32_t begin = 0;
  std::uint32_t reach = 0;  // one past the last partner of the rows so far
  for (std::uint32_t b = 1; begin < grains; ++b) {
    // The end that gives equal work, or later: the block before must not reach past this one.
    std::uint32_t lo = begin + 1, hi = grains;
    const std::uint64_t target = total * std::min(b, wanted) / wanted;
    while (lo < hi) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      if (work_before(mid) < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    const std::uint32_t end = std::max(lo, reach);
    for (std::uint32_t i = begin; i < end; ++i)
      if (row_start[i + 1] > row_start[i])
        reach = std::max(reach, pairs.partner[row_start[i + 1] - 1] + 1);
    start_.push_back(end);
    begin = end;
  }
  // The old blocks' times, spread by shared grains.
  const std::uint32_t blocks = count();
  seconds_.assign(blocks, 0.0);
  seconds_since_split_.assign(blocks, 0.0);
  if (old_seconds.size() + 1 != old_start.size()) return;
  std::uint32_t o = 0;
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const std::uint32_t first = start_[b], last = start_[b + 1];
    while (o < old_seconds.size() && old_start[o + 1] <= first) ++o;
    for (std::uint32_t q = o; q < old_seconds.size() && old_start[q] < last; ++q) {
      const std::uint32_t shared = std::min(last, old_start[q + 1]) - std::max(first, old_start[q]);
      const std::uint32_t size = old_start[q + 1] - old_start[q];
      if (size > 0) seconds_[b] += old_seconds[q] * shared / size;
    }
  }
}

std::vector<double> ForceBlocks::grain_seconds(std::uint32_t grains) const {
  std::vector<double> seconds(grains, 0.0);
  if (seconds_since_split_.size() != count()) return seconds;
  for (std::uint32_t b = 0; b < count(); ++b) {
    const std::uint32_t first = std::min(start_[b], grains), end = std::min(start_[b + 1], grains);
    const double each = seconds_since_split_[b] / std::max<std::uint32_t>(end - first, 1);
    std::fill(seconds.begin() + first, seconds.begin() + end, each);
  }
  return seconds;
}

void ForceBlocks::balance(std::uint64_t step, int threads, const GrainPairList& pairs,
                          const GrainActivity& activity) {
  balanced_at_step_ = step;
  const std::uint32_t blocks = count();
  std::vector<double> cost_before(blocks + 1, 0.0);
  const bool measured =
      seconds_.size() == blocks && std::accumulate(seconds_.begin(), seconds_.end(), 0.0) > 0;
  for (std::uint32_t b = 0; b < blocks; ++b) {
    double cost = 0;
    if (measured) {
      cost = seconds_[b];
    } else {
      for (std::uint32_t i = start_[b]; i < start_[b + 1]; ++i) {
        const double partners = pairs.row_start[i + 1] - pairs.row_start[i];
        cost += activity.awake[i] ? 16 + 4 * partners : 1 + partners / 4;
      }
    }
    cost_before[b + 1] = cost_before[b] + cost;
  }
  seconds_.assign(blocks, 0.0);
  // Runs of blocks with equal shares of the total: each run ends at the block boundary nearest
  // its share (the first boundary past it would leave the later threads up to a block short).
  thread_start_.assign(threads + 1, blocks);
  thread_start_[0] = 0;
  for (int t = 1; t < threads; ++t) {
    const double target = cost_before[blocks] * t / threads;
    std::uint32_t end = static_cast<std::uint32_t>(
        std::lower_bound(cost_before.begin() + thread_start_[t - 1], cost_before.end(), target) -
        cost_before.begin());
    end = std::min(end, blocks);
    if (end > thread_start_[t - 1] && target - cost_before[end - 1] < cost_before[end] - target)
      --end;
    thread_start_[t] = end;
  }
}

}  // namespace gdrag::dem
