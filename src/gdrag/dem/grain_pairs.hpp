#pragma once
// The half list of grain pairs: row i holds every grain j > i within r_i + r_j + skin when the
// list was built, in increasing j, with the contact history of each pair. Built from the cell
// grid; a new list takes over the history of every contact the old one held.
#include <cstdint>
#include <vector>

#include "gdrag/core/bytes.hpp"
#include "gdrag/core/vec.hpp"
#include "gdrag/dem/cell_grid.hpp"
#include "gdrag/dem/contact_list.hpp"
#include "gdrag/dem/threads.hpp"

namespace gdrag::dem {

struct GrainPairList {
  // Compressed rows: pairs (i, partner[k] > i) for k in [row_start[i], row_start[i + 1]).
  std::vector<std::uint32_t> row_start, partner;
  std::vector<std::uint32_t> owner;  // the grain of each pair's row (follows from row_start)
  // Contact history, split so that a step streams only what its law uses: the tangential
  // springs always, the rolling springs only when the law keeps them (else empty).
  std::vector<Vec3> shear, rolling;
  std::vector<Vec3> force;      // on the row's grain, from the last evaluation (contacts only)
  std::vector<double> overlap;  // 0: apart (then the history and force are zero too)

  std::size_t size() const { return partner.size(); }
  bool keeps_rolling() const { return rolling.size() == partner.size() && !partner.empty(); }
  // Sets owner for the rows [begin, end) (owner sized already).
  void set_owners(std::uint32_t begin, std::uint32_t end);
  // The pair (i, j > i), or kNotFound.
  std::uint32_t find(std::uint32_t i, std::uint32_t j) const {
    return find_sorted(partner, row_start[i], row_start[i + 1], j);
  }
  template <bool kRollingHistory>
  void separate(std::uint32_t k) {
    shear[k].setZero();
    if constexpr (kRollingHistory) rolling[k].setZero();
    force[k].setZero();
    overlap[k] = 0;
  }

  void save(ByteWriter& out) const;
  // Reads what save() wrote and checks it against the number of grains.
  void load(ByteReader& in, std::uint32_t grains, bool rolling_history);
};

// Builds the list of the grains [0, grains) from the grid: sorted by cell, a grain's partners
// are the later grains of its own cell and of the 13 cells that follow it in the grid's order
// (a half stencil); unsorted, the 27 cells around it are searched. The list is the same for any
// number of threads. `search` holds the threads' buffers between builds (memory reused).
void build_grain_pairs(GrainPairList& list, const CellGrid& grid, const std::vector<Vec3>& position,
                       const std::vector<double>& radius, std::uint32_t grains, double skin,
                       bool sorted, bool rolling_history,
                       std::vector<std::vector<std::uint32_t>>& search);

// Every contact of `old` carries its history into `list` (which holds it: a contact is within
// reach), under the lower of its grains' new indices; old_of_new gives each grain's index in
// `old` (for the grains [0, grains)). Seen from the other grain (the pair's order flipped), the
// history is the contact law's reversed() of it.
template <class Law>
void carry_pair_history(GrainPairList& list, const GrainPairList& old,
                        const std::vector<std::uint32_t>& old_of_new, std::uint32_t grains) {
  if (old.partner.empty()) return;
  const bool rolling = list.keeps_rolling() && old.keeps_rolling();
  std::vector<std::uint32_t> new_of_old(grains);
  for (std::uint32_t n = 0; n < grains; ++n) new_of_old[old_of_new[n]] = n;
  const std::size_t old_total = old.partner.size();
  const int blocks = threads_for(grains);
  for_each_block(blocks, [&](int b) {
    for (std::size_t q = old_total * b / blocks; q < old_total * (b + 1) / blocks; ++q) {
      if (old.overlap[q] == 0) continue;
      const std::uint32_t a = new_of_old[old.owner[q]], c = new_of_old[old.partner[q]];
      const std::uint32_t found = list.find(std::min(a, c), std::max(a, c));
      if (found == kNotFound) continue;
      ContactHistory history{old.shear[q], rolling ? old.rolling[q] : Vec3::Zero()};
      if (a > c) history = Law::reversed(history);
      list.shear[found] = history.shear;
      if (rolling) list.rolling[found] = history.rolling;
      // The force too: a contact the pass does not sweep (frozen grains) keeps reporting it.
      list.force[found] = a > c ? Vec3(-old.force[q]) : old.force[q];
      // The overlap comes along as the marker of a contact (see the pair pass).
      list.overlap[found] = old.overlap[q];
    }
  });
}

}  // namespace gdrag::dem
