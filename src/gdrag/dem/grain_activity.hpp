#pragma once
// Which grains take part in a step.
//
// Exactly: a grain without velocity, spin or contacts, under zero gravity, stays exactly where
// it is until something touches it, so the step skips it; skipping changes no bit of the result.
//
// Adaptively (ActivityMode::adaptive, adaptive_activity.cpp): grains in quiet regions are frozen.
// Every `interval` steps the grains faster than `quiet_speed` (or within reach of a large
// particle) are marked mobile, the marks spread `buffer_layers` times over the neighbor list,
// and every grain left unmarked is frozen: at rest, not integrated, its contact history kept as
// it was. Its contacts with moving grains are still evaluated (for the moving grain, a frozen
// one is a fixed wall); rows of the pair list whose grains are all frozen are not swept. A frozen
// region wakes before anything reaches it: when a grain at its edge (the frontier) exceeds
// `quiet_speed`, when a large particle's list takes in a frozen grain, or at a change of
// gravity, the grains are classified again at once.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace gdrag::dem {

enum class ActivityMode : std::uint8_t { exact, adaptive };

struct ActivitySettings {
  ActivityMode mode = ActivityMode::exact;
  double quiet_speed = 0.0;         // m/s: slower grains may freeze (adaptive only)
  std::uint32_t buffer_layers = 2;  // neighbor layers kept moving around the mobile grains
  std::uint32_t interval = 50;      // steps between classifications (a trigger comes sooner)
  bool adaptive() const { return mode == ActivityMode::adaptive; }
};

struct GrainActivity {
  // Not bytes: a store through a char type may alias anything, and would make the compiler
  // reload every array's address in the pair loop after each contact.
  using Flag = std::uint16_t;
  // The states of `awake`: resting (exactly, see above), moving, frozen (adaptive mode).
  static constexpr Flag kResting = 0, kAwake = 1, kFrozen = 2;
  // Per grain: its state at the last step's end, and whether a contact touched it in the force
  // evaluation under way.
  std::vector<Flag> awake, touched;

  void reset(std::uint32_t grains) {
    awake.assign(grains, kAwake);
    touched.assign(grains, 0);
  }
  void wake_all() { std::fill(awake.begin(), awake.end(), kAwake); }
  void forget_touches() { std::fill(touched.begin(), touched.end(), 0); }
  bool frozen(std::uint32_t k) const { return awake[k] == kFrozen; }
  // Whether the next step kicks grain k (its force then bounds the next drift).
  bool kicked_next(std::uint32_t k) const {
    const Flag state = awake[k];
    return state == kAwake || (state == kResting && touched[k] != 0);
  }
  // The grains are reordered: new index k held old index order[k].
  void permute(const std::vector<std::uint32_t>& order) {
    std::vector<Flag> moved(awake.size());
    for (std::size_t k = 0; k < moved.size(); ++k) moved[k] = awake[order[k]];
    awake = std::move(moved);
  }
  std::size_t resting() const { return count(kResting); }
  std::size_t frozen_count() const { return count(kFrozen); }

 private:
  std::size_t count(Flag state) const {
    return static_cast<std::size_t>(std::count(awake.begin(), awake.end(), state));
  }
};

// Where the pair pass works in adaptive mode, derived from the frozen flags and the pair list,
// block by block (all blocks after a classification or a rebuild, the blocks around woken
// grains after a wake). Empty in exact mode: every block whole.
struct ActivityLayout {
  struct PairRange {
    std::uint32_t begin, end;  // pairs [begin, end) of the list
  };
  struct Block {
    // The rows that hold a moving grain, or a frozen grain's pair with a moving one.
    std::vector<PairRange> segments;
    // Moving grains with a frozen neighbor: the first to carry a disturbance to it.
    std::vector<std::uint32_t> frontier;
    // Nothing in the block moves or is reached by a swept pair (skipped whole).
    bool dormant = false;
  };
  std::vector<Block> blocks;
  // The pair list seen from the partner: grain j is the partner in the pairs of the rows
  // owner_of[in_start[j]] .. owner_of[in_start[j + 1] - 1] (for the neighbors i < j of j).
  std::vector<std::uint32_t> in_start, owner_of;
  std::uint64_t transposed_at_rebuild = ~std::uint64_t{0};
  std::vector<std::uint8_t> swept;  // per grain: its row is swept (see Block::segments)
  std::vector<std::uint8_t> seen;   // a wake's search (all zero between wakes)

  bool empty() const { return blocks.empty(); }
  void clear() { *this = {}; }
  bool is_dormant(std::uint32_t block) const { return !blocks.empty() && blocks[block].dormant; }
};

}  // namespace gdrag::dem
