#pragma once
// The Hertz–Mindlin contact law with tangential history, as LIGGGHTS' `pair gran model hertz
// tangential history` states it (reference §2): one pure function of a contact's geometry and
// its history, shared by particle–particle, particle–wall and projectile contacts.
#include <cmath>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/material.hpp"

namespace gdrag::dem {

enum class RollingModel { none, cdt, epsd };

// What a contact remembers from one step to the next.
struct ContactHistory {
  Vec3 shear = Vec3::Zero();    // tangential spring ξ (displacement of i relative to j)
  Vec3 rolling = Vec3::Zero();  // rolling spring (EPSD only)
};

// One contact seen from particle i; j is the other particle or a wall.
struct ContactGeometry {
  Vec3 normal;              // unit vector from j towards i
  double overlap;           // δ > 0
  Vec3 relative_velocity;   // v_i − v_j of the centres
  Vec3 surface_spin;        // a_i ω_i + a_j ω_j, a_k the lever from centre k to the contact point
  Vec3 relative_spin;       // ω_i − ω_j, for rolling resistance
  double effective_radius;  // R* = R_i R_j / (R_i + R_j); a wall: R_i
  double effective_mass;    // m* = m_i m_j / (m_i + m_j); a wall: m_i
  double stiffness_root;    // sqrt(R* δ), which both stiffnesses and the damping scale with
};

struct ContactForce {
  Vec3 force;           // on i (j gets −force)
  Vec3 lever_torque;    // n × F_t: particle k gets −a_k · lever_torque (a_k its lever arm)
  Vec3 rolling_torque;  // on i (j gets −rolling_torque)
  double normal_force;  // signed normal magnitude (slightly negative at the end of a contact)
};

// v − (v·n) n, the part of v normal to the unit vector n. Written out: GCC declines to inline
// Eigen's loop for `v -= (v·n) n`, and a call inside the contact loop spills every register.
[[gnu::always_inline]] inline Vec3 tangential_part(const Vec3& v, const Vec3& n) {
  const double along = v.dot(n);
  return {v.x() - along * n.x(), v.y() - along * n.y(), v.z() - along * n.z()};
}

// Always inlined: it is the innermost loop body of every force evaluation.
template <RollingModel kRolling>
[[gnu::always_inline]] inline ContactForce hertz_mindlin(const PairConstants& p,
                                                         const ContactGeometry& g, double dt,
                                                         ContactHistory& history,
                                                         bool advance_springs = true) {
  const Vec3& n = g.normal;
  const double sqrt_rd = g.stiffness_root;
  const double k_n = (4.0 / 3.0) * p.e_star * sqrt_rd;
  const double k_t = 8.0 * p.g_star * sqrt_rd;
  // γ_n = −2 sqrt(5/6) β sqrt(S_n m*), S_n = 2E* sqrt(R*δ); γ_t = γ_n sqrt(S_t/S_n).
  const double gamma_n = p.damping_factor * std::sqrt(g.effective_mass * sqrt_rd);
  const double gamma_t = gamma_n * p.tangential_ratio;

  const double v_n = g.relative_velocity.dot(n);
  // No clipping at zero: the small pull at the end of a contact keeps the restitution equal to e.
  const double f_n = k_n * g.overlap - gamma_n * v_n;

  const Vec3 v_t = g.relative_velocity - v_n * n - g.surface_spin.cross(n);
  Vec3 shear = tangential_part(history.shear + v_t * dt, n);
  Vec3 f_t;
  // Coulomb's limit: μ |k_n δ − w γ_n v_n|. With w = 0 (the default, CoulombLimit::elastic) it
  // is the elastic force alone; as γ_n depends on δ only, the damping's impulse over a whole
  // contact is zero and gross sliding transfers exactly μ (1 + e) m v_n (Chung–Ooi tests 4–8).
  // With w = 1 it is LIGGGHTS' μ|F_n|, which at e = 0.5 transfers 17 % more.
  const double limit =
      p.friction * std::abs(k_n * g.overlap - p.coulomb_damping_weight * gamma_n * v_n);
  // Compared squared: a sticking contact, the common case, then needs no square root (whose
  // latency sits on the contact's critical path).
  const double spring_squared = k_t * k_t * shear.squaredNorm();
  if (spring_squared > limit * limit) {
    // Gross sliding: the spring is shortened to carry exactly the Coulomb force, no damping.
    const double spring = k_t * shear.norm();
    const double ratio = spring > 0 ? limit / spring : 0.0;
    shear *= ratio;
    f_t = -k_t * shear;
  } else {
    f_t = -k_t * shear - gamma_t * v_t;
  }
  if (advance_springs) history.shear = shear;

  ContactForce out;
  out.force = f_n * n + f_t;
  out.lever_torque = n.cross(f_t);
  out.normal_force = f_n;
  out.rolling_torque = Vec3::Zero();
  if constexpr (kRolling == RollingModel::cdt) {
    // Constant directional torque: μ_r k_n δ R* against the relative spin.
    const double spin = g.relative_spin.norm();
    if (spin > 0)
      out.rolling_torque =
          -(p.rolling_friction * k_n * g.overlap * g.effective_radius / spin) * g.relative_spin;
  } else if constexpr (kRolling == RollingModel::epsd) {
    // Elastic-plastic spring: k_r = 2.25 k_n μ_r² R*², capped at μ_r R* |F_n|.
    const Vec3 rolling_spin = tangential_part(g.relative_spin, n);
    const double k_r = 2.25 * k_n * p.rolling_friction * p.rolling_friction * g.effective_radius *
                       g.effective_radius;
    Vec3 torque = tangential_part(-k_r * (history.rolling + rolling_spin * dt), n);
    const double cap = p.rolling_friction * g.effective_radius * std::abs(f_n);
    const double magnitude = torque.norm();
    if (magnitude > cap) torque *= cap / magnitude;
    if (advance_springs) history.rolling = k_r > 0 ? (-torque / k_r).eval() : Vec3::Zero().eval();
    out.rolling_torque = torque;
  }
  return out;
}

}  // namespace gdrag::dem
