#include "gdrag/dem/material.hpp"

#include <numbers>

namespace gdrag::dem {

double combine_pair_value(double a, double b) {
  return std::sqrt(a * b);
}

PairConstants make_pair_constants(const Material& a, const Material& b, double restitution,
                                  double friction, double rolling_friction) {
  PairConstants c;
  const double inv_e = (1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                       (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
  const double inv_g = 2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                       2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus;
  c.e_star = 1 / inv_e;
  c.g_star = 1 / inv_g;
  const double log_e = std::log(restitution);
  c.beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  c.friction = friction;
  c.rolling_friction = rolling_friction;
  c.restitution = restitution;
  c.damping_factor = -2 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(2 * c.e_star);
  c.tangential_ratio = std::sqrt(4 * c.g_star / c.e_star);
  return c;
}

MaterialTable::MaterialTable(std::vector<Material> materials,
                             const std::vector<PairOverride>& overrides, CoulombLimit limit)
    : materials_(std::move(materials)) {
  const std::size_t n = materials_.size();
  pairs_.resize(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const Material& a = materials_[i];
      const Material& b = materials_[j];
      double e = combine_pair_value(a.restitution, b.restitution);
      double mu = combine_pair_value(a.friction, b.friction);
      double mu_r = combine_pair_value(a.rolling_friction, b.rolling_friction);
      for (const PairOverride& o : overrides) {
        if (!((o.a == i && o.b == j) || (o.a == j && o.b == i))) continue;
        e = o.restitution.value_or(e);
        mu = o.friction.value_or(mu);
        mu_r = o.rolling_friction.value_or(mu_r);
      }
      pairs_[i * n + j] = make_pair_constants(a, b, e, mu, mu_r);
      pairs_[i * n + j].coulomb_damping_weight = limit == CoulombLimit::total ? 1.0 : 0.0;
    }
  }
}

std::optional<MaterialId> MaterialTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return static_cast<MaterialId>(i);
  return std::nullopt;
}

double rayleigh_time(const Material& material, double radius) {
  const double shear_modulus = material.youngs_modulus / (2 * (1 + material.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(material.density / shear_modulus) /
         (0.1631 * material.poisson_ratio + 0.8766);
}

}  // namespace gdrag::dem
