// What the engine reports about its state: contacts, energy, momentum.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "gdrag/core/bytes.hpp"

#include "gdrag/dem/contact_models.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag::dem {

std::vector<ContactRecord> Engine::contacts() const {
  // Kind by kind, as one process lists them: the grain pairs by row, each large particle's
  // list, each wall's list (both by grain), then the large particles' other contacts. Spread
  // over ranks, each rank lists its owned grains' and rank 0 lays the ranks' end to end.
  const std::uint32_t begin = owned_begin(), end = owned_end();
  const bool root = !distributed() || decomposition_.comm->root();
  std::vector<std::vector<ContactRecord>> kinds(2 + large_lists_.size() + walls_.size());
  auto pair_record = [&](std::vector<ContactRecord>& out, std::uint32_t i, std::uint32_t j,
                         const Vec3& force, double overlap) {
    const Vec3 d = p_.position[i] - p_.position[j];
    const Vec3 n = d.normalized();
    ContactRecord r;
    r.i = p_.id[i];
    r.j = p_.id[j];
    r.point = p_.position[i] - lever_arm(p_.radius[i], overlap) * n;
    r.force = force;
    r.overlap = overlap;
    r.normal_force = force.dot(n);
    out.push_back(r);
  };
  for (std::uint32_t i = begin; i < end; ++i)
    for (std::uint32_t k = pairs_.row_start[i]; k < pairs_.row_start[i + 1]; ++k)
      if (pairs_.overlap[k] > 0)
        pair_record(kinds[0], i, pairs_.partner[k], pairs_.force[k], pairs_.overlap[k]);
  for (std::size_t q = 0; q < large_lists_.size(); ++q) {  // these hold owned grains only
    const LargeList& list = large_lists_[q];
    for (std::size_t entry = 0; entry < list.size(); ++entry)
      if (list.overlap[entry] > 0)
        pair_record(kinds[1 + q], list.owner, list.grain[entry], list.force[entry],
                    list.overlap[entry]);
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const ContactList& list = wall_lists_[w];
    for (std::size_t entry = 0; entry < list.size(); ++entry) {
      const std::uint32_t k = list.grain[entry];
      if (list.overlap[entry] <= 0 || k < begin || k >= end) continue;
      Vec3 normal;
      const double gap = walls_[w].gap(p_.position[k], normal);
      ContactRecord r;
      r.i = p_.id[k];
      r.j = -1 - static_cast<std::int64_t>(w);
      r.point = p_.position[k] - gap * normal;
      r.force = list.force[entry];
      r.overlap = list.overlap[entry];
      r.normal_force = list.force[entry].dot(normal);
      kinds[1 + large_lists_.size() + w].push_back(r);
    }
  }
  // Large particles against walls or each other (the same on every rank): recomputed
  // geometry, force not kept.
  if (root)
    for (const auto& [key, history] : large_extra_history_) {
      (void)history;
      ContactRecord r;
      r.i = key.first;
      r.j = key.second;
      const std::size_t i = index_of(key.first);
      Vec3 normal;
      if (key.second < 0) {
        const double gap = walls_[-1 - key.second].gap(p_.position[i], normal);
        r.overlap = p_.radius[i] - gap;
        r.point = p_.position[i] - gap * normal;
      } else {
        const std::size_t j = index_of(key.second);
        const Vec3 d = p_.position[i] - p_.position[j];
        r.overlap = p_.radius[i] + p_.radius[j] - d.norm();
        r.point = p_.position[i] - lever_arm(p_.radius[i], r.overlap) * d.normalized();
      }
      kinds.back().push_back(r);
    }
  if (distributed()) kinds = gather_in_rank_order(*decomposition_.comm, kinds);
  std::vector<ContactRecord> out;
  for (const std::vector<ContactRecord>& kind : kinds)
    out.insert(out.end(), kind.begin(), kind.end());
  return out;
}

std::size_t Engine::contact_count() const {
  if (distributed()) {
    // Each contact once: a pair in its row grain's rank, a wall contact in its grain's.
    const Decomposition& d = decomposition_;
    std::uint64_t count = d.comm->root() ? large_extra_history_.size() : 0;
    for (std::uint32_t q = pairs_.row_start[d.owned_begin]; q < pairs_.row_start[d.owned_end]; ++q)
      count += pairs_.overlap[q] > 0;
    for (const ContactList& list : wall_lists_)
      for (std::size_t entry = 0; entry < list.size(); ++entry)
        count += list.overlap[entry] > 0 && list.grain[entry] >= d.owned_begin &&
                 list.grain[entry] < d.owned_end;
    for (const LargeList& list : large_lists_)  // these hold owned grains only
      for (double overlap : list.overlap) count += overlap > 0;
    return d.comm->sum(count);
  }
  std::size_t count = large_extra_history_.size();
  for (double d : pairs_.overlap) count += d > 0;
  for (const LargeList& list : large_lists_)
    for (double d : list.overlap) count += d > 0;
  for (const ContactList& list : wall_lists_)
    for (double d : list.overlap) count += d > 0;
  return count;
}

std::size_t Engine::resting_count() const {
  return activity_.resting();
}

// The terms of energy() of the grains [begin, end) (their pair rows and wall contacts) and,
// with `large`, of the large particles (their lists too), each kind in the order one process
// adds it.
Engine::EnergyTerms Engine::energy_terms(std::uint32_t begin, std::uint32_t end, bool large) const {
  EnergyTerms terms;
  terms.walls.resize(walls_.size());
  auto particle = [&](std::size_t k) {
    if (p_.inv_mass[k] == 0) return;
    terms.particles.push_back(0.5 * p_.mass[k] * p_.velocity[k].squaredNorm());
    terms.particles.push_back(0.5 / p_.inv_inertia[k] * p_.angular_velocity[k].squaredNorm());
    terms.particles.push_back(-(p_.mass[k] * settings_.gravity.dot(p_.position[k])));
  };
  for (std::uint32_t k = begin; k < end; ++k) particle(k);
  if (large)
    for (std::size_t k = grain_count_; k < p_.size(); ++k) particle(k);
  // Stored in the contacts' springs, as the contact model counts it.
  with_contact_model(settings_.contact, [&](const auto& model) {
    auto pair_spring = [&](std::uint32_t i, std::uint32_t j, const ContactHistory& history,
                           std::vector<double>& to) {
      const double overlap = p_.radius[i] + p_.radius[j] - (p_.position[i] - p_.position[j]).norm();
      if (overlap <= 0 || p_.inv_mass[i] + p_.inv_mass[j] == 0) return;  // fixed pairs: no contact
      const double effective_radius = p_.radius[i] * p_.radius[j] / (p_.radius[i] + p_.radius[j]);
      const double effective_mass = 1.0 / (p_.inv_mass[i] + p_.inv_mass[j]);
      to.push_back(model.elastic_energy(materials_.pair(p_.material[i], p_.material[j]),
                                        effective_radius, effective_mass, overlap, history));
    };
    for (std::uint32_t i = begin; i < end; ++i)
      for (std::uint32_t k = pairs_.row_start[i]; k < pairs_.row_start[i + 1]; ++k)
        pair_spring(i, pairs_.partner[k], ContactHistory{pairs_.shear[k], Vec3::Zero()},
                    terms.pairs);
    terms.large.resize(large_lists_.size());
    if (large)
      for (std::size_t q = 0; q < large_lists_.size(); ++q) {
        const LargeList& list = large_lists_[q];
        for (std::size_t entry = 0; entry < list.size(); ++entry)
          pair_spring(list.owner, list.grain[entry], list.history[entry], terms.large[q]);
      }
    for (std::size_t w = 0; w < walls_.size(); ++w)
      for (std::size_t entry = 0; entry < wall_lists_[w].size(); ++entry) {
        const std::uint32_t k = wall_lists_[w].grain[entry];
        if (k < begin || k >= end) continue;
        Vec3 normal;
        const double overlap = p_.radius[k] - walls_[w].gap(p_.position[k], normal);
        if (overlap <= 0 || p_.inv_mass[k] == 0) continue;
        terms.walls[w].push_back(
            model.elastic_energy(materials_.pair(p_.material[k], walls_[w].material), p_.radius[k],
                                 1.0 / p_.inv_mass[k], overlap, wall_lists_[w].history[entry]));
      }
  });
  return terms;
}

EnergyReport Engine::EnergyTerms::sum() const {
  EnergyReport report;
  for (std::size_t t = 0; t + 2 < particles.size(); t += 3) {
    report.translational += particles[t];
    report.rotational += particles[t + 1];
    report.gravitational += particles[t + 2];
  }
  for (double e : pairs) report.elastic += e;
  for (const std::vector<std::vector<double>>* lists : {&large, &walls})
    for (const std::vector<double>& list : *lists)
      for (double e : list) report.elastic += e;
  return report;
}

EnergyReport Engine::energy() const {
  if (!distributed()) return energy_terms(0, grain_count_, true).sum();
  // Spread over ranks: every rank's terms go to rank 0, which lays each kind end to end in rank
  // order (the global order) and adds them as one process does; a large particle's own come
  // after every grain's. A large particle's list holds the grains its rank owns.
  const Decomposition& d = decomposition_;
  EnergyTerms mine = energy_terms(d.owned_begin, d.owned_end, false);
  mine.large = energy_terms(0, 0, true).large;
  std::vector<std::vector<double>> lists{std::move(mine.particles), std::move(mine.pairs)};
  for (std::vector<std::vector<double>>* kind : {&mine.large, &mine.walls})
    for (std::vector<double>& list : *kind) lists.push_back(std::move(list));
  std::vector<std::vector<double>> all = gather_in_rank_order(*d.comm, lists);
  EnergyReport report;
  if (d.comm->root()) {
    EnergyTerms terms;
    terms.particles = std::move(all[0]);
    const std::vector<double> large_own = energy_terms(0, 0, true).particles;
    terms.particles.insert(terms.particles.end(), large_own.begin(), large_own.end());
    terms.pairs = std::move(all[1]);
    auto next = all.begin() + 2;
    for (std::vector<std::vector<double>>* kind : {&terms.large, &terms.walls}) {
      const std::size_t n = kind == &terms.large ? large_lists_.size() : walls_.size();
      for (std::size_t q = 0; q < n; ++q) kind->push_back(std::move(*next++));
    }
    report = terms.sum();
  }
  return d.comm->broadcast_value(report);
}

std::uint64_t Engine::total_particles() const {
  if (!distributed()) return p_.size();
  const std::uint64_t owned = owned_end() - owned_begin();
  return decomposition_.comm->sum(owned) + (p_.size() - grain_count_);
}

double Engine::ordered_sum(const ParticleTerm& term) const {
  double sum = 0.0;
  if (!distributed()) {
    for (std::size_t k = 0; k < p_.size(); ++k) sum += term(p_, k);
    return sum;
  }
  std::vector<double> mine;
  mine.reserve(owned_end() - owned_begin());
  for (std::uint32_t k = owned_begin(); k < owned_end(); ++k) mine.push_back(term(p_, k));
  const std::vector<std::vector<double>> all =
      gather_in_rank_order(*decomposition_.comm, std::vector<std::vector<double>>{std::move(mine)});
  if (decomposition_.comm->root()) {
    for (double t : all[0]) sum += t;
    for (std::size_t k = grain_count_; k < p_.size(); ++k) sum += term(p_, k);
  }
  return decomposition_.comm->broadcast_value(sum);
}

Vec3 Engine::momentum() const {
  Vec3 total = Vec3::Zero();
  for (std::size_t k = 0; k < p_.size(); ++k)
    if (p_.inv_mass[k] > 0) total += p_.mass[k] * p_.velocity[k];
  return total;
}

}  // namespace gdrag::dem
