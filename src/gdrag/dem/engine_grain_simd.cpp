// The vectorised grain–grain kernel: Hertz–Mindlin without rolling resistance, the same law as
// hertz_mindlin() evaluated for a whole chunk of a grain's row at once (8 contacts with AVX-512,
// 4 with AVX2), branch-free with lane masks. It is the engine's hot loop.
#include <immintrin.h>

#include <experimental/simd>

#include <cstddef>

#include "gdrag/dem/engine.hpp"
#include "gdrag/dem/engine_detail.hpp"

namespace gdrag::dem {
namespace {

namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;
using Mask = Lanes::mask_type;
constexpr std::size_t kWidth = Lanes::size();
static_assert(kWidth <= detail::kPairPadding, "pair arrays must be padded by at least one chunk");
const Lanes kLaneIndex([](auto lane) { return static_cast<double>(lane); });

// The partners' indices of one chunk, as the gathers want them.
struct ChunkIndex {
  const std::uint32_t* index;
#if defined(__AVX512F__)
  __m256i once, thrice;  // index and 3 · index (Vec3 arrays)
#endif
  explicit ChunkIndex(const std::uint32_t* j) : index(j) {
#if defined(__AVX512F__)
    once = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(j));
    thrice = _mm256_add_epi32(_mm256_add_epi32(once, once), once);
#endif
  }
};

// Loads base[stride · index[lane] + offset] into each lane (stride 1 or 3): one hardware gather
// with AVX-512, lane by lane elsewhere.
[[gnu::always_inline]] inline Lanes gather(const double* base, const ChunkIndex& j,
                                           std::size_t stride, std::size_t offset) {
#if defined(__AVX512F__)
  if constexpr (kWidth == 8)
    return Lanes(_mm512_i32gather_pd(stride == 3 ? j.thrice : j.once, base + offset, 8));
#endif
  return Lanes(
      [&](auto lane) { return base[stride * static_cast<std::size_t>(j.index[lane]) + offset]; });
}

[[gnu::always_inline]] inline Lanes load_lanes(const double* p) {
  return Lanes(p, stdx::element_aligned);
}

// Per-lane pair constants: shared by all lanes with one material, looked up per lane otherwise.
struct LaneConstants {
  Lanes e_star, g_star, damping_factor, tangential_ratio, friction, coulomb_damping_weight;
};

LaneConstants broadcast(const PairConstants& c) {
  return {c.e_star,           c.g_star,   c.damping_factor,
          c.tangential_ratio, c.friction, c.coulomb_damping_weight};
}

}  // namespace

template <bool kOneMaterial, bool kRecord>
void Engine::grain_pair_forces_simd(bool advance_springs) {
  const std::int64_t small = small_count_;
  const double dt = settings_.dt;
  PairList& pl = pairs_;
  const double* position = p_.position.data()->data();
  const double* velocity = p_.velocity.data()->data();
  const double* spin = p_.angular_velocity.data()->data();
  const double* radius = p_.radius.data();
  const double* inv_mass = p_.inv_mass.data();
  const MaterialId* material = p_.material.data();
  // Local copies of the list's arrays: stores through them cannot alias the engine's members.
  const std::uint32_t* row_start = pl.row_start.data();
  const std::uint32_t* partner = pl.partner.data();
  double* __restrict shear_x = pl.shear_x.data();
  double* __restrict shear_y = pl.shear_y.data();
  double* __restrict shear_z = pl.shear_z.data();
  double* __restrict force_x = pl.force_x.data();
  double* __restrict force_y = pl.force_y.data();
  double* __restrict force_z = pl.force_z.data();
  double* __restrict overlaps = pl.overlap.data();
  Vec3* __restrict force = p_.force.data();
  Vec3* __restrict torque = p_.torque.data();
  const std::size_t material_count = materials_.size();
  // PairConstants is a struct of doubles: gather its fields by their offsets.
  const double* table = reinterpret_cast<const double*>(materials_.pair_table().data());
  constexpr std::size_t kFields = sizeof(PairConstants) / sizeof(double);
  const LaneConstants shared = broadcast(materials_.pair(0, 0));

#pragma omp parallel for schedule(static, 256) if (small > detail::kParallelMinimum)
  for (std::int64_t i = 0; i < small; ++i) {
    const Lanes xi = position[3 * i], yi = position[3 * i + 1], zi = position[3 * i + 2];
    const Lanes vxi = velocity[3 * i], vyi = velocity[3 * i + 1], vzi = velocity[3 * i + 2];
    const Lanes wxi = spin[3 * i], wyi = spin[3 * i + 1], wzi = spin[3 * i + 2];
    const Lanes ri = radius[i];
    const Lanes inv_mi = inv_mass[i];
    Lanes fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    Lanes zero_lanes = 0;
    const std::uint32_t row_end = row_start[i + 1];
    for (std::uint32_t k0 = row_start[i]; k0 < row_end; k0 += kWidth) {
      const ChunkIndex j(partner + k0);
      const Mask valid = kLaneIndex < static_cast<double>(row_end - k0);
      const Lanes dx = xi - gather(position, j, 3, 0);
      const Lanes dy = yi - gather(position, j, 3, 1);
      const Lanes dz = zi - gather(position, j, 3, 2);
      const Lanes rj = gather(radius, j, 1, 0);
      const Lanes inv_mj = gather(inv_mass, j, 1, 0);
      const Lanes reach = ri + rj;
      Lanes dist2 = dx * dx + dy * dy + dz * dz;
      const Mask touching = valid && dist2 < reach * reach && (inv_mi + inv_mj) > 0;
      Lanes sx = load_lanes(shear_x + k0);
      Lanes sy = load_lanes(shear_y + k0);
      Lanes sz = load_lanes(shear_z + k0);
      if (stdx::none_of(touching)) {
        if (stdx::any_of(valid && (sx != 0 || sy != 0 || sz != 0))) {
          Lanes zero = 0;
          stdx::where(valid, zero).copy_to(shear_x + k0, stdx::element_aligned);
          stdx::where(valid, zero).copy_to(shear_y + k0, stdx::element_aligned);
          stdx::where(valid, zero).copy_to(shear_z + k0, stdx::element_aligned);
        }
        if constexpr (kRecord)
          stdx::where(valid, zero_lanes).copy_to(overlaps + k0, stdx::element_aligned);
        continue;
      }
      LaneConstants c = shared;
      if constexpr (!kOneMaterial) {
        const Lanes type([&](auto lane) {
          return static_cast<double>(material[i] * material_count + material[j.index[lane]]);
        });
        auto field = [&](std::size_t offset) {
          return Lanes([&](auto lane) {
            return table[kFields * static_cast<std::size_t>(type[lane]) + offset];
          });
        };
        c.e_star = field(offsetof(PairConstants, e_star) / sizeof(double));
        c.g_star = field(offsetof(PairConstants, g_star) / sizeof(double));
        c.damping_factor = field(offsetof(PairConstants, damping_factor) / sizeof(double));
        c.tangential_ratio = field(offsetof(PairConstants, tangential_ratio) / sizeof(double));
        c.friction = field(offsetof(PairConstants, friction) / sizeof(double));
        c.coulomb_damping_weight =
            field(offsetof(PairConstants, coulomb_damping_weight) / sizeof(double));
      }
      // Lanes out of contact compute with harmless stand-ins and are zeroed at the end.
      stdx::where(!touching, dist2) = 1.0;
      const Lanes dist = stdx::sqrt(dist2);
      // One division gives all three reciprocals: q = 1 / (dist · reach · Σ1/m).
      Lanes inv_mass_sum = inv_mi + inv_mj;
      stdx::where(!touching, inv_mass_sum) = 1.0;
      const Lanes q = 1.0 / (dist * reach * inv_mass_sum);
      const Lanes inv_dist = q * reach * inv_mass_sum;
      const Lanes nx = dx * inv_dist, ny = dy * inv_dist, nz = dz * inv_dist;
      Lanes overlap = reach - dist;
      stdx::where(!touching, overlap) = 0.0;
      const Lanes r_eff = ri * rj * (q * dist * inv_mass_sum);
      const Lanes m_eff = q * dist * reach;
      const Lanes sqrt_rd = stdx::sqrt(r_eff * overlap);
      const Lanes k_n = (4.0 / 3.0) * c.e_star * sqrt_rd;
      const Lanes k_t = 8.0 * c.g_star * sqrt_rd;
      const Lanes gamma_n = c.damping_factor * stdx::sqrt(m_eff * sqrt_rd);
      const Lanes gamma_t = gamma_n * c.tangential_ratio;

      const Lanes vrx = vxi - gather(velocity, j, 3, 0);
      const Lanes vry = vyi - gather(velocity, j, 3, 1);
      const Lanes vrz = vzi - gather(velocity, j, 3, 2);
      const Lanes v_n = vrx * nx + vry * ny + vrz * nz;
      const Lanes f_n = k_n * overlap - gamma_n * v_n;

      // Rotational slip from the levers to the mid-overlap contact point.
      const Lanes ai = ri - 0.5 * overlap;
      const Lanes aj = rj - 0.5 * overlap;
      const Lanes spx = ai * wxi + aj * gather(spin, j, 3, 0);
      const Lanes spy = ai * wyi + aj * gather(spin, j, 3, 1);
      const Lanes spz = ai * wzi + aj * gather(spin, j, 3, 2);
      const Lanes vtx = vrx - v_n * nx - (spy * nz - spz * ny);
      const Lanes vty = vry - v_n * ny - (spz * nx - spx * nz);
      const Lanes vtz = vrz - v_n * nz - (spx * ny - spy * nx);

      sx = sx + vtx * dt;
      sy = sy + vty * dt;
      sz = sz + vtz * dt;
      const Lanes s_n = sx * nx + sy * ny + sz * nz;
      sx = sx - s_n * nx;
      sy = sy - s_n * ny;
      sz = sz - s_n * nz;
      // Compared squared: the root is needed only where the contact slides.
      const Lanes spring2 = k_t * k_t * (sx * sx + sy * sy + sz * sz);
      const Lanes limit =
          c.friction * stdx::abs(k_n * overlap - c.coulomb_damping_weight * gamma_n * v_n);
      const Mask sliding = spring2 > limit * limit;
      Lanes ratio = 1.0;
      Lanes damping = gamma_t;
      if (stdx::any_of(sliding)) {
        Lanes safe_spring2 = spring2;
        stdx::where(!sliding, safe_spring2) = 1.0;
        stdx::where(sliding, ratio) = limit / stdx::sqrt(safe_spring2);
        stdx::where(sliding, damping) = 0.0;
        sx = sx * ratio;
        sy = sy * ratio;
        sz = sz * ratio;
      }
      stdx::where(!touching, sx) = 0.0;
      stdx::where(!touching, sy) = 0.0;
      stdx::where(!touching, sz) = 0.0;
      const Lanes ftx = -k_t * sx - damping * vtx;
      const Lanes fty = -k_t * sy - damping * vty;
      const Lanes ftz = -k_t * sz - damping * vtz;
      Lanes Fx = f_n * nx + ftx, Fy = f_n * ny + fty, Fz = f_n * nz + ftz;
      stdx::where(!touching, Fx) = 0.0;
      stdx::where(!touching, Fy) = 0.0;
      stdx::where(!touching, Fz) = 0.0;
      fx += Fx;
      fy += Fy;
      fz += Fz;
      // Torque on i: −a_i n × F_t (zero for lanes out of contact, whose F_t is zero).
      Lanes lx = ny * ftz - nz * fty, ly = nz * ftx - nx * ftz, lz = nx * fty - ny * ftx;
      stdx::where(!touching, lx) = 0.0;
      stdx::where(!touching, ly) = 0.0;
      stdx::where(!touching, lz) = 0.0;
      tx -= ai * lx;
      ty -= ai * ly;
      tz -= ai * lz;
      if (advance_springs) {
        stdx::where(valid, sx).copy_to(shear_x + k0, stdx::element_aligned);
        stdx::where(valid, sy).copy_to(shear_y + k0, stdx::element_aligned);
        stdx::where(valid, sz).copy_to(shear_z + k0, stdx::element_aligned);
      }
      if constexpr (kRecord) {
        stdx::where(valid, Fx).copy_to(force_x + k0, stdx::element_aligned);
        stdx::where(valid, Fy).copy_to(force_y + k0, stdx::element_aligned);
        stdx::where(valid, Fz).copy_to(force_z + k0, stdx::element_aligned);
        stdx::where(valid, overlap).copy_to(overlaps + k0, stdx::element_aligned);
      }
    }
    force[i] = Vec3(stdx::reduce(fx), stdx::reduce(fy), stdx::reduce(fz));
    torque[i] = Vec3(stdx::reduce(tx), stdx::reduce(ty), stdx::reduce(tz));
  }
  pl.recorded = kRecord;
}

template void Engine::grain_pair_forces_simd<true, true>(bool);
template void Engine::grain_pair_forces_simd<true, false>(bool);
template void Engine::grain_pair_forces_simd<false, true>(bool);
template void Engine::grain_pair_forces_simd<false, false>(bool);

}  // namespace gdrag::dem
