#pragma once
// The Hertz–Mindlin contact law with tangential history, as LIGGGHTS' `pair gran model hertz
// tangential history` states it (reference §2): one pure function of a contact's geometry and
// its history, shared by particle–particle, particle–wall and projectile contacts.
//
// It is written once for two kinds of 3-vector: Eigen's Vec3, and PlainVec3 for the pair pass's
// vector loop over many contacts at once (see PlainVec3).
#include <cmath>
#include <type_traits>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/material.hpp"

namespace gdrag::dem {

enum class RollingModel { none, cdt, epsd };

// A 3-vector of three doubles and nothing else, with the operations the law uses, named as
// Eigen names them. Eigen writes a Vec3's arithmetic with SSE instructions on two of its
// lanes, which GCC's loop vectorizer cannot widen into one contact per lane; with these plain
// doubles it can.
struct PlainVec3 {
  double px, py, pz;

  static PlainVec3 Zero() { return {0.0, 0.0, 0.0}; }
  double x() const { return px; }
  double y() const { return py; }
  double z() const { return pz; }
  double dot(const PlainVec3& o) const { return px * o.px + py * o.py + pz * o.pz; }
  double squaredNorm() const { return dot(*this); }
  double norm() const { return std::sqrt(squaredNorm()); }
  PlainVec3 cross(const PlainVec3& o) const {
    return {py * o.pz - pz * o.py, pz * o.px - px * o.pz, px * o.py - py * o.px};
  }
  PlainVec3& operator*=(double s) {
    px *= s;
    py *= s;
    pz *= s;
    return *this;
  }
  friend PlainVec3 operator+(const PlainVec3& a, const PlainVec3& b) {
    return {a.px + b.px, a.py + b.py, a.pz + b.pz};
  }
  friend PlainVec3 operator-(const PlainVec3& a, const PlainVec3& b) {
    return {a.px - b.px, a.py - b.py, a.pz - b.pz};
  }
  friend PlainVec3 operator-(const PlainVec3& a) { return {-a.px, -a.py, -a.pz}; }
  friend PlainVec3 operator*(double s, const PlainVec3& a) {
    return {s * a.px, s * a.py, s * a.pz};
  }
  friend PlainVec3 operator*(const PlainVec3& a, double s) {
    return {a.px * s, a.py * s, a.pz * s};
  }
  friend PlainVec3 operator/(const PlainVec3& a, double s) {
    return {a.px / s, a.py / s, a.pz / s};
  }
};

// What a contact remembers from one step to the next.
template <class V>
struct BasicContactHistory {
  V shear = V::Zero();    // tangential spring ξ (displacement of i relative to j)
  V rolling = V::Zero();  // rolling spring (EPSD only)
};
using ContactHistory = BasicContactHistory<Vec3>;

// One contact seen from particle i; j is the other particle or a wall.
template <class V>
struct BasicContactGeometry {
  V normal;                 // unit vector from j towards i
  double overlap;           // δ > 0
  V relative_velocity;      // v_i − v_j of the centres
  V surface_spin;           // a_i ω_i + a_j ω_j, a_k the lever from centre k to the contact point
  V relative_spin;          // ω_i − ω_j, for rolling resistance
  double effective_radius;  // R* = R_i R_j / (R_i + R_j); a wall: R_i
  double effective_mass;    // m* = m_i m_j / (m_i + m_j); a wall: m_i
  double stiffness_root;    // sqrt(R* δ), which both stiffnesses and the damping scale with
};
using ContactGeometry = BasicContactGeometry<Vec3>;

template <class V>
struct BasicContactForce {
  V force;              // on i (j gets −force)
  V lever_torque;       // n × F_t: particle k gets −a_k · lever_torque (a_k its lever arm)
  V rolling_torque;     // on i (j gets −rolling_torque)
  double normal_force;  // signed normal magnitude (slightly negative at the end of a contact)
};
using ContactForce = BasicContactForce<Vec3>;

// v − (v·n) n, the part of v normal to the unit vector n. Written out: GCC declines to inline
// Eigen's loop for `v -= (v·n) n`, and a call inside the contact loop spills every register.
// (V follows from n alone: v may be one of Eigen's expressions.)
template <class V>
[[gnu::always_inline]] inline V tangential_part(const std::type_identity_t<V>& v, const V& n) {
  const double along = v.dot(n);
  return {v.x() - along * n.x(), v.y() - along * n.y(), v.z() - along * n.z()};
}

// Always inlined: it is the innermost loop body of every force evaluation.
template <RollingModel kRolling, class V>
[[gnu::always_inline]] inline BasicContactForce<V> hertz_mindlin(const PairConstants& p,
                                                                 const BasicContactGeometry<V>& g,
                                                                 double dt,
                                                                 BasicContactHistory<V>& history,
                                                                 bool advance_springs = true) {
  const V& n = g.normal;
  const double sqrt_rd = g.stiffness_root;
  const double k_n = (4.0 / 3.0) * p.e_star * sqrt_rd;
  const double k_t = 8.0 * p.g_star * sqrt_rd;
  // γ_n = −2 sqrt(5/6) β sqrt(S_n m*), S_n = 2E* sqrt(R*δ); γ_t = γ_n sqrt(S_t/S_n).
  const double gamma_n = p.damping_factor * std::sqrt(g.effective_mass * sqrt_rd);
  const double gamma_t = gamma_n * p.tangential_ratio;

  const double v_n = g.relative_velocity.dot(n);
  // No clipping at zero: the small pull at the end of a contact keeps the restitution equal to e.
  const double f_n = k_n * g.overlap - gamma_n * v_n;

  const V v_t = g.relative_velocity - v_n * n - g.surface_spin.cross(n);
  V shear = tangential_part(history.shear + v_t * dt, n);
  V f_t;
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

  BasicContactForce<V> out;
  out.force = f_n * n + f_t;
  out.lever_torque = n.cross(f_t);
  out.normal_force = f_n;
  out.rolling_torque = V::Zero();
  if constexpr (kRolling == RollingModel::cdt) {
    // Constant directional torque: μ_r k_n δ R* against the relative spin.
    const double spin = g.relative_spin.norm();
    if (spin > 0)
      out.rolling_torque =
          -(p.rolling_friction * k_n * g.overlap * g.effective_radius / spin) * g.relative_spin;
  } else if constexpr (kRolling == RollingModel::epsd) {
    // Elastic-plastic spring: k_r = 2.25 k_n μ_r² R*², capped at μ_r R* |F_n|.
    const V rolling_spin = tangential_part(g.relative_spin, n);
    const double k_r = 2.25 * k_n * p.rolling_friction * p.rolling_friction * g.effective_radius *
                       g.effective_radius;
    V torque = tangential_part(-k_r * (history.rolling + rolling_spin * dt), n);
    const double cap = p.rolling_friction * g.effective_radius * std::abs(f_n);
    const double magnitude = torque.norm();
    if (magnitude > cap) torque *= cap / magnitude;
    if (advance_springs) history.rolling = k_r > 0 ? V(-torque / k_r) : V(V::Zero());
    out.rolling_torque = torque;
  }
  return out;
}

}  // namespace gdrag::dem
