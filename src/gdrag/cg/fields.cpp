#include "gdrag/cg/fields.hpp"

#include <cmath>
#include <numbers>
#include <unordered_map>

#include "gdrag/cg/cell_list.hpp"
#include "gdrag/cg/kernel.hpp"
#include "gdrag/cg/quadrature.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::cg {
namespace {

// Quadrature orders over the azimuth of a ring. A particle's kernel is smooth on the arc it
// reaches; a branch's ψ has kinks where the cut starts, so it gets more nodes.
constexpr std::size_t kParticleAzimuthOrder = 16;
constexpr std::size_t kContactAzimuthOrder = 24;

bool counts_as_grain(io::ParticleKind kind, const CoarseGrainingOptions& options) {
  return options.include_projectile || kind != io::ParticleKind::projectile;
}

// A source's contribution to one node, reduced to five numbers: the kernel's average over the
// node's ring, weighted by 1, cos u, cos² u, sin u and sin u cos u, u the azimuth of the ring
// point relative to the source's own. In 3D they are {K, K, K, 0, 0}.
struct Moments {
  double w0 = 0.0, w1 = 0.0, w2 = 0.0, s1 = 0.0, s2 = 0.0;
  static Moments point(double k) { return {k, k, k, 0.0, 0.0}; }
};

// A vector/tensor given in the source's (r, θ, z) basis, seen in the node's basis (rotated by u
// about z) and averaged with the moments.
Vec3 averaged(const Vec3& a, const Moments& m) {
  return {a.x() * m.w1 + a.y() * m.s1, -a.x() * m.s1 + a.y() * m.w1, a.z() * m.w0};
}

Mat3 averaged(const Mat3& t, const Moments& m) {
  const double cc = m.w2, ss = m.w0 - m.w2, sc = m.s2, c = m.w1, s = m.s1;
  const double mixed = t(0, 1) + t(1, 0);
  Mat3 r;
  r(0, 0) = cc * t(0, 0) + sc * mixed + ss * t(1, 1);
  r(1, 1) = ss * t(0, 0) - sc * mixed + cc * t(1, 1);
  r(0, 1) = -sc * t(0, 0) + cc * t(0, 1) - ss * t(1, 0) + sc * t(1, 1);
  r(1, 0) = -sc * t(0, 0) - ss * t(0, 1) + cc * t(1, 0) + sc * t(1, 1);
  r(0, 2) = c * t(0, 2) + s * t(1, 2);
  r(1, 2) = -s * t(0, 2) + c * t(1, 2);
  r(2, 0) = c * t(2, 0) + s * t(2, 1);
  r(2, 1) = -s * t(2, 0) + c * t(2, 1);
  r(2, 2) = m.w0 * t(2, 2);
  return r;
}

// The local cylindrical basis at azimuth θ as the columns of a rotation.
Mat3 cylindrical_basis(double cos_theta, double sin_theta) {
  Mat3 basis;
  basis << cos_theta, -sin_theta, 0.0, sin_theta, cos_theta, 0.0, 0.0, 0.0, 1.0;
  return basis;
}

struct ParticleSource {
  Vec3 position;  // Cartesian; axisymmetric: (ρ, θ, z)
  double mass, volume;
  Vec3 momentum;       // m v, in the source's basis
  Mat3 second_moment;  // m v ⊗ v, in the source's basis
};

struct ContactSource {
  Vec3 from, to;  // the branch, Cartesian
  Mat3 tensor;    // f ⊗ (from − to); axisymmetric: in the basis at the midpoint's azimuth
  double rho = 0.0, cos_theta = 1.0, sin_theta = 0.0, z = 0.0, half_length = 0.0;
};

struct Accumulator {
  double volume = 0.0, mass = 0.0;
  Vec3 momentum = Vec3::Zero();
  Mat3 second_moment = Mat3::Zero();
  Mat3 contact = Mat3::Zero();

  void add(const ParticleSource& p, const Moments& m) {
    volume += p.volume * m.w0;
    mass += p.mass * m.w0;
    momentum += averaged(p.momentum, m);
    second_moment += averaged(p.second_moment, m);
  }
};

class FieldBuilder {
 public:
  FieldBuilder(const io::Snapshot& snapshot, const Grid& grid, const CoarseGrainingOptions& options)
      : grid_(grid),
        kernel_(options.width),
        particle_rule_(gauss_legendre(kParticleAzimuthOrder)),
        contact_rule_(gauss_legendre(kContactAzimuthOrder)) {
    collect_particles(snapshot, options);
    if (with_contacts(snapshot, options)) collect_contacts(snapshot, options);
  }

  static bool with_contacts(const io::Snapshot& snapshot, const CoarseGrainingOptions& options) {
    return snapshot.has_contacts && options.contact_stress;
  }

  Fields build(const io::Snapshot& snapshot, const CoarseGrainingOptions& options) const {
    std::vector<Vec3> particle_keys, contact_keys;
    double longest_half_branch = 0.0;
    for (const ParticleSource& p : particles_) particle_keys.push_back(binning_key(p.position));
    for (const ContactSource& c : contacts_) {
      contact_keys.push_back(binning_key(c));
      longest_half_branch = std::max(longest_half_branch, c.half_length);
    }
    const CellList particle_cells(particle_keys, kernel_.cutoff());
    const CellList contact_cells(contact_keys, kernel_.cutoff() + longest_half_branch);

    Fields fields;
    fields.grid = grid_;
    fields.time = snapshot.time;
    fields.has_contact_stress = with_contacts(snapshot, options);
    fields.has_mass = snapshot.has_masses;
    const std::size_t n = grid_.size();
    fields.volume_fraction.resize(n);
    fields.density.resize(n);
    fields.velocity.resize(n);
    fields.kinetic_stress.resize(n);
    if (fields.has_contact_stress) fields.contact_stress.resize(n);

#pragma omp parallel for schedule(dynamic, 8)
    for (std::size_t node = 0; node < n; ++node) {
      const Vec3 x = grid_.node(node);
      Accumulator sum;
      particle_cells.for_each_near(x, [&](std::size_t k) {
        const Moments m = particle_moments(x, particles_[k].position);
        if (m.w0 > 0.0) sum.add(particles_[k], m);
      });
      if (fields.has_contact_stress)
        contact_cells.for_each_near(x, [&](std::size_t k) {
          const Moments m = contact_moments(x, contacts_[k]);
          if (m.w0 != 0.0 || m.w1 != 0.0) sum.contact += averaged(contacts_[k].tensor, m);
        });
      fields.volume_fraction[node] = sum.volume;
      fields.density[node] = sum.mass;
      const Vec3 velocity = sum.mass > 0.0 ? Vec3(sum.momentum / sum.mass) : Vec3::Zero();
      fields.velocity[node] = velocity;
      fields.kinetic_stress[node] = sum.second_moment - sum.mass * velocity * velocity.transpose();
      if (fields.has_contact_stress) fields.contact_stress[node] = sum.contact;
    }
    return fields;
  }

 private:
  bool axisymmetric() const {
    return grid_.geometry == Geometry::axisymmetric;
  }

  Vec3 binning_key(const Vec3& position) const {
    return axisymmetric() ? Vec3(position.x(), 0.0, position.z()) : position;
  }
  Vec3 binning_key(const ContactSource& c) const {
    return axisymmetric() ? Vec3(c.rho, 0.0, c.z) : Vec3(0.5 * (c.from + c.to));
  }

  void collect_particles(const io::Snapshot& s, const CoarseGrainingOptions& options) {
    for (std::size_t k = 0; k < s.positions.size(); ++k) {
      if (!counts_as_grain(s.kinds[k], options)) continue;
      const double r = s.radii[k];
      ParticleSource p{s.positions[k], s.masses[k], 4.0 / 3.0 * std::numbers::pi * r * r * r,
                       s.masses[k] * s.velocities[k],
                       s.masses[k] * s.velocities[k] * s.velocities[k].transpose()};
      if (axisymmetric()) {
        const double dx = p.position.x() - grid_.axis_x, dy = p.position.y() - grid_.axis_y;
        const double rho = std::hypot(dx, dy);
        const double c = rho > 0.0 ? dx / rho : 1.0, sn = rho > 0.0 ? dy / rho : 0.0;
        const Mat3 basis = cylindrical_basis(c, sn);
        p.position = Vec3(rho, std::atan2(sn, c), p.position.z());
        p.momentum = basis.transpose() * p.momentum;
        p.second_moment = basis.transpose() * p.second_moment * basis;
      }
      particles_.push_back(p);
    }
  }

  void collect_contacts(const io::Snapshot& s, const CoarseGrainingOptions& options) {
    std::unordered_map<std::int64_t, std::size_t> index;
    for (std::size_t k = 0; k < s.ids.size(); ++k) index[s.ids[k]] = k;
    const auto find = [&](std::int64_t id) {
      auto it = index.find(id);
      if (it == index.end())
        fail("a contact names the particle id {}, which is not in the snapshot", id);
      return it->second;
    };
    for (const io::SnapshotContact& contact : s.contacts) {
      const std::size_t i = find(contact.i);
      const bool i_counts = counts_as_grain(s.kinds[i], options);
      const std::optional<std::size_t> j =
          contact.j >= 0 ? std::optional<std::size_t>(find(contact.j)) : std::nullopt;
      const bool j_counts = j && counts_as_grain(s.kinds[*j], options);
      // A pair of grains uses the branch between centres; a grain against a wall or an excluded
      // projectile uses the branch from the contact point to its centre.
      ContactSource c;
      if (i_counts && j_counts) {
        c = {s.positions[i], s.positions[*j], Mat3::Zero()};
        c.tensor = contact.force * (s.positions[i] - s.positions[*j]).transpose();
      } else if (i_counts) {
        c = {s.positions[i], contact.point, Mat3::Zero()};
        c.tensor = contact.force * (s.positions[i] - contact.point).transpose();
      } else if (j_counts) {
        c = {s.positions[*j], contact.point, Mat3::Zero()};
        c.tensor = -contact.force * (s.positions[*j] - contact.point).transpose();
      } else {
        continue;
      }
      c.half_length = 0.5 * (c.from - c.to).norm();
      if (axisymmetric()) {
        const Vec3 middle = 0.5 * (c.from + c.to);
        const double dx = middle.x() - grid_.axis_x, dy = middle.y() - grid_.axis_y;
        c.rho = std::hypot(dx, dy);
        c.cos_theta = c.rho > 0.0 ? dx / c.rho : 1.0;
        c.sin_theta = c.rho > 0.0 ? dy / c.rho : 0.0;
        c.z = middle.z();
        const Mat3 basis = cylindrical_basis(c.cos_theta, c.sin_theta);
        c.tensor = basis.transpose() * c.tensor * basis;
      }
      contacts_.push_back(c);
    }
  }

  // The half-width of the arc of the ring (radius r, height z) that lies within `reach` of a
  // point at (ρ, z_s); negative when none does.
  static double reachable_arc(double r, double z, double rho, double z_source, double reach) {
    const double dz = z - z_source;
    const double nearest2 = (r - rho) * (r - rho) + dz * dz;
    if (nearest2 >= reach * reach) return -1.0;
    if (r * rho <= 0.0) return std::numbers::pi;
    const double c = (r * r + rho * rho + dz * dz - reach * reach) / (2.0 * r * rho);
    return c <= -1.0 ? std::numbers::pi : std::acos(c);
  }

  Moments particle_moments(const Vec3& node, const Vec3& source) const {
    if (!axisymmetric()) return Moments::point(kernel_.value((node - source).squaredNorm()));
    const double r = node.x(), rho = source.x(), dz = node.z() - source.z();
    const double arc = reachable_arc(r, node.z(), rho, source.z(), kernel_.cutoff());
    if (arc < 0.0) return {};
    // The kernel is even in u: integrate over [0, arc] and divide by π for the ring's average.
    const double base = r * r + rho * rho + dz * dz, cross = 2.0 * r * rho;
    const double scale = 0.5 * arc / std::numbers::pi;
    Moments m;
    for (std::size_t q = 0; q < particle_rule_.nodes.size(); ++q) {
      const double u = 0.5 * arc * (particle_rule_.nodes[q] + 1.0);
      const double cos_u = std::cos(u);
      const double weight = scale * particle_rule_.weights[q] * kernel_.value(base - cross * cos_u);
      m.w0 += weight;
      m.w1 += weight * cos_u;
      m.w2 += weight * cos_u * cos_u;
    }
    return m;
  }

  Moments contact_moments(const Vec3& node, const ContactSource& c) const {
    if (!axisymmetric()) return Moments::point(kernel_.line_average(node, c.from, c.to));
    const double r = node.x();
    const double arc = reachable_arc(r, node.z(), c.rho, c.z, kernel_.cutoff() + c.half_length);
    if (arc < 0.0) return {};
    const double scale = 0.5 * arc / std::numbers::pi;  // (1/2π) × (arc) for [−arc, arc]
    Moments m;
    for (std::size_t q = 0; q < contact_rule_.nodes.size(); ++q) {
      const double u = arc * contact_rule_.nodes[q];
      const double cos_u = std::cos(u), sin_u = std::sin(u);
      const double cos_node = c.cos_theta * cos_u - c.sin_theta * sin_u;
      const double sin_node = c.sin_theta * cos_u + c.cos_theta * sin_u;
      const Vec3 point(grid_.axis_x + r * cos_node, grid_.axis_y + r * sin_node, node.z());
      const double weight =
          scale * contact_rule_.weights[q] * kernel_.line_average(point, c.from, c.to);
      m.w0 += weight;
      m.w1 += weight * cos_u;
      m.w2 += weight * cos_u * cos_u;
      m.s1 += weight * sin_u;
      m.s2 += weight * sin_u * cos_u;
    }
    return m;
  }

  Grid grid_;
  GaussianKernel kernel_;
  QuadratureRule particle_rule_, contact_rule_;
  std::vector<ParticleSource> particles_;
  std::vector<ContactSource> contacts_;
};

}  // namespace

Fields coarse_grain(const io::Snapshot& snapshot, const Grid& grid,
                    const CoarseGrainingOptions& options) {
  return FieldBuilder(snapshot, grid, options).build(snapshot, options);
}

ParticleBounds particle_bounds(const io::Snapshot& snapshot, const CoarseGrainingOptions& options,
                               double axis_x, double axis_y) {
  const GaussianKernel kernel(options.width);
  ParticleBounds bounds{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY), 0.0};
  for (std::size_t k = 0; k < snapshot.positions.size(); ++k) {
    if (!counts_as_grain(snapshot.kinds[k], options)) continue;
    const Vec3& p = snapshot.positions[k];
    bounds.lower = bounds.lower.cwiseMin(p);
    bounds.upper = bounds.upper.cwiseMax(p);
    bounds.largest_axis_distance =
        std::max(bounds.largest_axis_distance, std::hypot(p.x() - axis_x, p.y() - axis_y));
  }
  if (!std::isfinite(bounds.lower.x())) fail("the snapshot holds no grains to coarse-grain");
  bounds.lower.array() -= kernel.cutoff();
  bounds.upper.array() += kernel.cutoff();
  bounds.largest_axis_distance += kernel.cutoff();
  return bounds;
}

double mean_grain_radius(const io::Snapshot& snapshot) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < snapshot.radii.size(); ++k)
    if (snapshot.kinds[k] == io::ParticleKind::grain) {
      sum += snapshot.radii[k];
      ++count;
    }
  if (count == 0) fail("the snapshot holds no grains");
  return sum / static_cast<double>(count);
}

double default_width(const io::Snapshot& snapshot) {
  return 0.5 * mean_grain_radius(snapshot);
}

double integrate(const Grid& grid, const std::vector<double>& field) {
  double sum = 0.0;
  for (std::size_t node = 0; node < field.size(); ++node)
    sum += field[node] * grid.node_volume(node);
  return sum;
}

}  // namespace gdrag::cg
