#pragma once
// Materials and the per-pair constants the contact law needs, computed once per material pair.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gdrag::dem {

using MaterialId = std::uint16_t;

struct Material {
  std::string name;
  double density = 0.0;           // kg/m³ of the solid
  double youngs_modulus = 0.0;    // Pa
  double poisson_ratio = 0.0;     // in (−1, 0.5)
  double restitution = 1.0;       // normal coefficient of restitution, (0, 1]
  double friction = 0.0;          // Coulomb sliding friction μ
  double rolling_friction = 0.0;  // μ_r (dimensionless, as LIGGGHTS' coefficientRollingFriction)
};

// Values that replace the combined ones for one pair of materials ([[pairs]] in a config).
struct PairOverride {
  MaterialId a = 0, b = 0;
  std::optional<double> restitution, friction, rolling_friction;
};

// Constants of the Hertz–Mindlin law for one pair of materials (reference §2).
struct PairConstants {
  double e_star = 0.0;    // E*: 1/E* = (1−ν_i²)/E_i + (1−ν_j²)/E_j
  double g_star = 0.0;    // G*: 1/G* = 2(2−ν_i)(1+ν_i)/E_i + 2(2−ν_j)(1+ν_j)/E_j
  double beta = 0.0;      // ln e / sqrt(ln² e + π²), ≤ 0
  double friction = 0.0;  // μ
  double rolling_friction = 0.0;
  double restitution = 1.0;  // e, kept for reports
  // Derived, so the contact kernel does one sqrt less per contact:
  double damping_factor = 0.0;  // −2 sqrt(5/6) β sqrt(2 E*): γ_n = factor · sqrt(m*) · (R*δ)^{1/4}
  double tangential_ratio = 0.0;        // sqrt(S_t/S_n) = sqrt(4 G*/E*)
  double coulomb_damping_weight = 0.0;  // 0: Coulomb limit from k_n δ; 1: from |F_n| (LIGGGHTS)
};

// Which normal force bounds the tangential force (see hertz_mindlin.hpp).
enum class CoulombLimit { elastic, total };

// Combines two materials' restitution, friction and rolling friction when no [[pairs]] entry
// names the pair: the geometric mean, so a pair of equal materials keeps its values and a zero
// on either side (a frictionless wall) gives zero.
double combine_pair_value(double a, double b);

PairConstants make_pair_constants(const Material& a, const Material& b, double restitution,
                                  double friction, double rolling_friction);

// All materials of a simulation and the constants of every pair, as a dense symmetric table.
class MaterialTable {
 public:
  MaterialTable() = default;
  MaterialTable(std::vector<Material> materials, const std::vector<PairOverride>& overrides,
                CoulombLimit limit = CoulombLimit::elastic);

  // Rebuilds a table from its parts exactly as saved (checkpoints).
  MaterialTable(std::vector<Material> materials, std::vector<PairConstants> pairs)
      : materials_(std::move(materials)), pairs_(std::move(pairs)) {}

  std::size_t size() const { return materials_.size(); }
  const std::vector<PairConstants>& pair_table() const { return pairs_; }
  const Material& material(MaterialId id) const { return materials_[id]; }
  const std::vector<Material>& materials() const { return materials_; }
  const PairConstants& pair(MaterialId a, MaterialId b) const { return pairs_[a * size() + b]; }
  std::optional<MaterialId> find(const std::string& name) const;

 private:
  std::vector<Material> materials_;
  std::vector<PairConstants> pairs_;
};

// Rayleigh time of a sphere of radius r: π r sqrt(ρ/G) / (0.1631 ν + 0.8766), G = E / (2(1+ν)).
double rayleigh_time(const Material& material, double radius);

}  // namespace gdrag::dem
