// Large particles' contacts: with the grains of their lists, evaluated in parallel and applied
// in list order; with walls and with each other, few and looked at every step.
#include <algorithm>
#include <cmath>

#include "gdrag/core/bytes.hpp"
#include "gdrag/dem/contact_geometry.hpp"
#include "gdrag/dem/contact_models.hpp"
#include "gdrag/dem/engine.hpp"
#include "gdrag/dem/threads.hpp"

namespace gdrag::dem {

void Engine::large_particle_pass(bool advance_springs, double& steepest) {
  with_contact_law(settings_.contact, settings_.rolling, [&](const auto& model, auto rolling) {
    using Model = std::decay_t<decltype(model)>;
    large_grain_forces<Model, decltype(rolling)::value>(model, advance_springs, steepest);
    large_extra_forces<Model, decltype(rolling)::value>(model, advance_springs);
  });
}

// A large particle's contacts are evaluated in parallel, then applied in list order.
template <class Model, RollingModel kRolling>
void Engine::large_grain_forces(const Model& model, bool advance_springs, double& steepest) {
  const double dt = settings_.dt;
  for (LargeList& list : large_lists_) {
    const std::uint32_t o = list.owner;
    const std::int64_t count = static_cast<std::int64_t>(list.size());
#pragma omp parallel for schedule(static, 64) if (count > kParallelMinimum / 8)
    for (std::int64_t entry = 0; entry < count; ++entry) {
      const std::uint32_t j = list.grain[entry];
      const Vec3 d = p_.position[o] - p_.position[j];
      const double reach = p_.radius[o] + p_.radius[j];
      const double dist2 = d.squaredNorm();
      if (dist2 >= reach * reach || p_.inv_mass[o] + p_.inv_mass[j] == 0) {
        list.separate(entry);
        continue;
      }
      const double dist = std::sqrt(dist2);
      const ContactGeometry g = pair_geometry(p_, o, j, d * (1.0 / dist), reach - dist);
      const ContactForce c =
          model.template force<kRolling>(materials_.pair(p_.material[o], p_.material[j]), g, dt,
                                         list.history[entry], advance_springs);
      const ContactTorques<Vec3> torques = contact_torques(c, lever_arm(p_.radius[o], g.overlap),
                                                           lever_arm(p_.radius[j], g.overlap));
      list.force[entry] = c.force;
      list.owner_torque[entry] = torques.on_i;
      list.grain_torque[entry] = torques.on_j;
      list.overlap[entry] = g.overlap;
    }
    for (std::int64_t entry = 0; entry < count; ++entry) {
      if (list.overlap[entry] <= 0) continue;
      const std::uint32_t j = list.grain[entry];
      if (!distributed()) {
        p_.force[o] += list.force[entry];
        p_.torque[o] += list.owner_torque[entry];
      }
      p_.force[j] -= list.force[entry];
      p_.torque[j] += list.grain_torque[entry];
      activity_.touched[j] = 1;
      steepest = std::max(steepest, acceleration_squared(j));
    }
    if (distributed()) add_spread_contacts(list);
  }
}

// Spread over ranks, each rank's list holds the grains it owns: every rank adds the contacts of
// all of them to the large particle in rank order, the list order of one process.
void Engine::add_spread_contacts(const LargeList& list) {
  std::string mine;
  ByteWriter w(mine);
  for (std::size_t entry = 0; entry < list.size(); ++entry)
    if (list.overlap[entry] > 0) {
      w.value(list.force[entry]);
      w.value(list.owner_torque[entry]);
    }
  std::vector<std::string> all;
  decomposition_.timed([&] { all = decomposition_.comm->all_gather(mine); });
  const std::uint32_t o = list.owner;
  for (const std::string& part : all) {
    ByteReader r(part, "the large-particle contacts of a rank");
    while (!r.at_end()) {
      p_.force[o] += r.value<Vec3>();
      p_.torque[o] += r.value<Vec3>();
    }
  }
}

// Large particles against walls and against each other: few contacts, looked at every step.
template <class Model, RollingModel kRolling>
void Engine::large_extra_forces(const Model& model, bool advance_springs) {
  const double dt = settings_.dt;
  const std::uint32_t n = static_cast<std::uint32_t>(p_.size());
  auto apply = [&](std::pair<std::int64_t, std::int64_t> key, bool touching, auto&& evaluate) {
    auto it = large_extra_history_.find(key);
    if (!touching) {
      if (it != large_extra_history_.end()) large_extra_history_.erase(it);
      return;
    }
    if (it == large_extra_history_.end())
      it = large_extra_history_.emplace(key, ContactHistory{}).first;
    evaluate(it->second);
  };
  for (std::uint32_t o = grain_count_; o < n; ++o) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      Vec3 normal;
      const double overlap = p_.radius[o] - walls_[w].gap(p_.position[o], normal);
      const bool touching = overlap > 0 && p_.inv_mass[o] > 0;
      apply({p_.id[o], -1 - static_cast<std::int64_t>(w)}, touching, [&](ContactHistory& h) {
        const ContactForce c = model.template force<kRolling>(
            materials_.pair(p_.material[o], walls_[w].material),
            wall_geometry(p_, o, normal, overlap), dt, h, advance_springs);
        p_.force[o] += c.force;
        p_.torque[o] += contact_torques(c, p_.radius[o], 0.0).on_i;
      });
    }
    for (std::uint32_t j = o + 1; j < n; ++j) {
      const Vec3 d = p_.position[o] - p_.position[j];
      const double reach = p_.radius[o] + p_.radius[j];
      const double dist = d.norm();
      const bool touching = dist < reach && p_.inv_mass[o] + p_.inv_mass[j] > 0;
      apply({p_.id[o], p_.id[j]}, touching, [&](ContactHistory& h) {
        const double overlap = reach - dist;
        const ContactForce c = model.template force<kRolling>(
            materials_.pair(p_.material[o], p_.material[j]),
            pair_geometry(p_, o, j, d / dist, overlap), dt, h, advance_springs);
        const ContactTorques<Vec3> torques =
            contact_torques(c, lever_arm(p_.radius[o], overlap), lever_arm(p_.radius[j], overlap));
        p_.force[o] += c.force;
        p_.torque[o] += torques.on_i;
        p_.force[j] -= c.force;
        p_.torque[j] += torques.on_j;
      });
    }
  }
}

}  // namespace gdrag::dem
