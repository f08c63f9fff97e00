#pragma once
// Force blocks and the threads' share of them. The grains, in cell order, are cut into blocks
// whose pairs reach no further than the next block (so a pair's force can go straight to both
// grains, see the pair pass), and each thread runs one run of consecutive blocks of equal work.
// Every loop over grains gives a thread the same run, so its data stays in its core's cache.
// How the blocks are cut and shared changes no result.
#include <algorithm>
#include <cstdint>
#include <vector>

#include <omp.h>

#include "gdrag/dem/grain_activity.hpp"
#include "gdrag/dem/grain_pairs.hpp"
#include "gdrag/dem/threads.hpp"

namespace gdrag::dem {

class ForceBlocks {
 public:
  // About this many grains per block: enough blocks to share among threads and to follow where
  // the work is, few enough that a block's pairs rarely force a longer next block.
  static constexpr std::uint32_t kGrainsPerBlock = 1024;
  static constexpr std::uint32_t kMostBlocks = 256;

  // Blocks of about `grains` grains from the next split on (kGrainsPerBlock unless set): where
  // they are cut changes no result, which the engine's tests check by cutting them otherwise.
  void set_grains_per_block(std::uint32_t grains) { grains_per_block_ = std::max(grains, 1u); }

  // Cuts the grains [0, grains) into blocks from the pair list, of about equal work, and
  // spreads the old blocks' measured times over the new ones (by the grains they share: a
  // rebuild moves grains little in the order), so that the next balance is a measured one.
  void split(const GrainPairList& pairs, std::uint32_t grains);
  // Shares the blocks among `threads`: by the time each block's loops took since the last
  // balance when known (it knows contacts, resting grains and caches), else by a model (a
  // moving grain costs its update and its pairs, a resting one a glance at its partners).
  void balance(std::uint64_t step, int threads, const GrainPairList& pairs,
               const GrainActivity& activity);

  std::uint32_t count() const { return static_cast<std::uint32_t>(start_.size() - 1); }
  std::uint32_t begin(std::uint32_t b) const { return start_[b]; }  // first grain of block b
  std::uint32_t end(std::uint32_t b) const { return start_[b + 1]; }
  // The block that holds `grain`.
  std::uint32_t block_of(std::uint32_t grain) const {
    return static_cast<std::uint32_t>(std::upper_bound(start_.begin(), start_.end(), grain) -
                                      start_.begin()) -
           1;
  }
  int threads() const { return static_cast<int>(thread_start_.size()) - 1; }
  // Thread t runs the blocks [first_of(t), first_of(t + 1)).
  std::uint32_t first_of(int t) const { return thread_start_[t]; }
  std::uint64_t balanced_at_step() const { return balanced_at_step_; }
  void add_seconds(std::uint32_t b, double seconds) {
    seconds_[b] += seconds;
    seconds_since_split_[b] += seconds;
  }
  // The measured work of each grain in [0, grains) since the last split: the time its block's
  // loops took, shared evenly by the block's grains (zero before any was measured). A spread
  // engine cuts its slabs by it.
  std::vector<double> grain_seconds(std::uint32_t grains) const;

  // Runs body(thread, block) on each thread's blocks, threads in parallel, and times each block.
  template <class Body>
  void for_each_run(Body&& body) {
    for_each_block(threads(), [&](int t) {
      for (std::uint32_t b = thread_start_[t]; b < thread_start_[t + 1]; ++b) {
        const double start = omp_get_wtime();
        body(t, b);
        add_seconds(b, omp_get_wtime() - start);
      }
    });
  }

 private:
  std::uint32_t grains_per_block_ = kGrainsPerBlock;
  std::vector<std::uint32_t> start_{0};  // block b: grains [start_[b], start_[b + 1])
  std::vector<std::uint32_t> thread_start_;
  std::vector<double> seconds_;              // time each block's loops took since the last balance
  std::vector<double> seconds_since_split_;  // and since the last split
  std::uint64_t balanced_at_step_ = 0;
};

}  // namespace gdrag::dem
