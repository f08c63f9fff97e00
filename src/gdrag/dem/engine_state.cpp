// Engine::save and Engine::load: the engine's whole state in a versioned binary layout.
#include <algorithm>
#include <array>
#include <cstring>
#include <functional>
#include <istream>
#include <ostream>

#include "gdrag/core/error.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag::dem {
namespace {

constexpr char kMagic[8] = {'G', 'D', 'R', 'G', 'E', 'N', 'G', '1'};
// 2: pair history split in shear, rolling; 3: no per-pair partner torques or reverse index,
// settings gained skip_resting; 4: the cell grid's axis order (a layout-3 state has z slowest,
// and is still read).
constexpr std::uint32_t kLayoutVersion = 4;
constexpr std::uint32_t kOldestLayoutRead = 3;
// Structs written as their bytes: a change of their size changes the layout (and needs a new
// kLayoutVersion, with the old one still read where it can be).
static_assert(sizeof(EngineSettings) == 64, "EngineSettings changed: see kLayoutVersion");
static_assert(sizeof(NeighborStats) == 24, "NeighborStats changed: see kLayoutVersion");
// No vector in a state holds more elements than this; a larger count means damaged data.
constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 34;

// Values are written as their bytes: plain data only (numbers, enums, Eigen's fixed-size vectors,
// structs of those). The layout is the machine's (x86-64, little-endian doubles).
class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) {}
  template <class T>
  void value(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vector(const std::vector<T>& v) {
    value<std::uint64_t>(v.size());
    out_.write(reinterpret_cast<const char*>(v.data()),
               static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void string(const std::string& s) {
    value<std::uint64_t>(s.size());
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }

 private:
  std::ostream& out_;
};

class Reader {
 public:
  explicit Reader(std::istream& in) : in_(in) {}
  template <class T>
  T value() {
    T v{};
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    check();
    return v;
  }
  template <class T>
  std::vector<T> vector() {
    const auto n = value<std::uint64_t>();
    if (n > kMaxElements) fail("the engine state is damaged (a list of {} elements)", n);
    std::vector<T> v(n);
    in_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    check();
    return v;
  }
  std::string string() {
    const auto n = value<std::uint64_t>();
    if (n > 4096) fail("the engine state is damaged (a name of {} bytes)", n);
    std::string s(n, '\0');
    in_.read(s.data(), static_cast<std::streamsize>(n));
    check();
    return s;
  }

 private:
  void check() {
    if (!in_) fail("the engine state is truncated or unreadable");
  }
  std::istream& in_;
};

void require(bool ok, const char* what) {
  if (!ok) fail("the engine state is inconsistent ({})", what);
}

}  // namespace

void Engine::save(std::ostream& out) const {
  Writer w(out);
  out.write(kMagic, sizeof kMagic);
  w.value(kLayoutVersion);
  w.value(settings_);
  w.value<std::uint64_t>(materials_.size());
  for (const Material& m : materials_.materials()) {
    w.string(m.name);
    w.value(m.density);
    w.value(m.youngs_modulus);
    w.value(m.poisson_ratio);
    w.value(m.restitution);
    w.value(m.friction);
    w.value(m.rolling_friction);
  }
  w.vector(materials_.pair_table());
  w.vector(walls_);
  w.vector(p_.position);
  w.vector(p_.velocity);
  w.vector(p_.angular_velocity);
  w.vector(p_.force);
  w.vector(p_.torque);
  w.vector(p_.radius);
  w.vector(p_.mass);
  w.vector(p_.inv_mass);
  w.vector(p_.inv_inertia);
  w.vector(p_.material);
  w.vector(p_.id);
  w.vector(p_.orientation);
  w.value(time_);
  w.value(steps_);
  w.value(initialized_);
  w.value(small_count_);
  w.value(smallest_radius_);
  w.value(max_small_radius_);
  w.vector(position_at_build_);
  w.value(grain_drift_);
  w.value(grid_origin_);
  w.value(cell_size_);
  w.value(grid_axes_);
  w.value(nx_);
  w.value(ny_);
  w.value(nz_);
  w.vector(cell_start_);
  w.vector(grid_order_);
  w.vector(pairs_.row_start);
  w.vector(pairs_.partner);
  w.vector(pairs_.shear);
  w.vector(pairs_.rolling);
  w.vector(pairs_.force);
  w.vector(pairs_.overlap);
  w.value<std::uint64_t>(large_lists_.size());
  for (const LargeList& l : large_lists_) {
    w.value(l.owner);
    w.vector(l.partner);
    w.vector(l.history);
    w.vector(l.force);
    w.vector(l.owner_torque);
    w.vector(l.partner_torque);
    w.vector(l.overlap);
    w.value(l.built_at);
    w.value(l.grain_drift_at_build);
  }
  w.value<std::uint64_t>(wall_lists_.size());
  for (const WallList& l : wall_lists_) {
    w.vector(l.particle);
    w.vector(l.history);
    w.vector(l.force);
    w.vector(l.overlap);
  }
  w.value<std::uint64_t>(large_extra_history_.size());
  for (const auto& [key, history] : large_extra_history_) {
    w.value(key);
    w.value(history);
  }
  w.value(stats_);
  if (!out) fail("writing the engine state failed");
}

Engine Engine::load(std::istream& in) {
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0) fail("not a gdrag engine state");
  Reader r(in);
  const auto version = r.value<std::uint32_t>();
  if (version < kOldestLayoutRead || version > kLayoutVersion)
    fail("engine state layout {} is not one this gdrag reads ({} to {})", version,
         kOldestLayoutRead, kLayoutVersion);
  Engine e;
  e.settings_ = r.value<EngineSettings>();
  const auto material_count = r.value<std::uint64_t>();
  require(material_count < 65536, "material count");
  std::vector<Material> materials(material_count);
  for (Material& m : materials) {
    m.name = r.string();
    m.density = r.value<double>();
    m.youngs_modulus = r.value<double>();
    m.poisson_ratio = r.value<double>();
    m.restitution = r.value<double>();
    m.friction = r.value<double>();
    m.rolling_friction = r.value<double>();
  }
  auto pairs = r.vector<PairConstants>();
  require(pairs.size() == material_count * material_count, "pair table");
  e.materials_ = MaterialTable(std::move(materials), std::move(pairs));
  e.walls_ = r.vector<Wall>();
  ParticleStore& p = e.p_;
  p.position = r.vector<Vec3>();
  p.velocity = r.vector<Vec3>();
  p.angular_velocity = r.vector<Vec3>();
  p.force = r.vector<Vec3>();
  p.torque = r.vector<Vec3>();
  p.radius = r.vector<double>();
  p.mass = r.vector<double>();
  p.inv_mass = r.vector<double>();
  p.inv_inertia = r.vector<double>();
  p.material = r.vector<MaterialId>();
  p.id = r.vector<std::int64_t>();
  p.orientation = r.vector<Quat>();
  const std::size_t n = p.position.size();
  for (std::size_t size :
       {p.velocity.size(), p.angular_velocity.size(), p.force.size(), p.torque.size(),
        p.radius.size(), p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(), p.material.size(),
        p.id.size(), p.orientation.size()})
    require(size == n, "particle arrays");
  for (MaterialId m : p.material) require(m < material_count, "material ids");
  for (const Wall& w : e.walls_) require(w.material < material_count, "wall materials");
  e.time_ = r.value<double>();
  e.steps_ = r.value<std::uint64_t>();
  e.initialized_ = r.value<bool>();
  e.small_count_ = r.value<std::uint32_t>();
  require(e.small_count_ <= n, "grain count");
  e.smallest_radius_ = r.value<double>();
  e.max_small_radius_ = r.value<double>();
  e.position_at_build_ = r.vector<Vec3>();
  e.grain_drift_ = r.value<double>();
  e.grid_origin_ = r.value<Vec3>();
  e.cell_size_ = r.value<double>();
  if (version >= 4) e.grid_axes_ = r.value<std::array<int, 3>>();
  std::array<int, 3> axes = e.grid_axes_;
  std::sort(axes.begin(), axes.end());
  require(axes == std::array{0, 1, 2}, "cell grid axes");
  e.nx_ = r.value<std::int64_t>();
  e.ny_ = r.value<std::int64_t>();
  e.nz_ = r.value<std::int64_t>();
  e.cell_start_ = r.vector<std::uint32_t>();
  e.grid_order_ = r.vector<std::uint32_t>();
  require(e.nx_ > 0 && e.ny_ > 0 && e.nz_ > 0 &&
              e.cell_start_.size() == static_cast<std::size_t>(e.nx_ * e.ny_ * e.nz_ + 1),
          "cell grid");
  require(e.grid_order_.size() == e.small_count_ && e.position_at_build_.size() == e.small_count_,
          "grain lists");
  for (std::uint32_t c : e.cell_start_) require(c <= e.small_count_, "cell grid");
  for (std::uint32_t g : e.grid_order_) require(g < e.small_count_, "cell grid");
  PairList& pl = e.pairs_;
  pl.row_start = r.vector<std::uint32_t>();
  pl.partner = r.vector<std::uint32_t>();
  pl.shear = r.vector<Vec3>();
  pl.rolling = r.vector<Vec3>();
  pl.force = r.vector<Vec3>();
  pl.overlap = r.vector<double>();
  const std::size_t total = pl.partner.size();
  require(pl.row_start.size() == e.small_count_ + 1 && pl.row_start.back() == total &&
              pl.shear.size() == total &&
              pl.rolling.size() == (e.settings_.rolling == RollingModel::epsd ? total : 0) &&
              pl.force.size() == total && pl.overlap.size() == total,
          "pair list");
  for (std::size_t i = 0; i < e.small_count_; ++i) {
    require(pl.row_start[i] <= pl.row_start[i + 1], "pair rows");
    // The force blocks rely on every partner coming after its row's grain.
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k)
      require(pl.partner[k] > i && pl.partner[k] < e.small_count_, "pair partners");
  }
  pl.owner.resize(total);
  pl.set_owners(0, e.small_count_);
  const auto large_count = r.value<std::uint64_t>();
  require(large_count == n - e.small_count_, "large particles");
  for (std::uint64_t q = 0; q < large_count; ++q) {
    LargeList l;
    l.owner = r.value<std::uint32_t>();
    l.partner = r.vector<std::uint32_t>();
    l.history = r.vector<ContactHistory>();
    l.force = r.vector<Vec3>();
    l.owner_torque = r.vector<Vec3>();
    l.partner_torque = r.vector<Vec3>();
    l.overlap = r.vector<double>();
    l.built_at = r.value<Vec3>();
    l.grain_drift_at_build = r.value<double>();
    const std::size_t m = l.partner.size();
    require(l.owner < n && l.history.size() == m && l.force.size() == m &&
                l.owner_torque.size() == m && l.partner_torque.size() == m && l.overlap.size() == m,
            "large-particle list");
    for (std::uint32_t j : l.partner) require(j < e.small_count_, "large-particle partners");
    e.large_lists_.push_back(std::move(l));
  }
  const auto wall_count = r.value<std::uint64_t>();
  require(wall_count == e.walls_.size(), "wall lists");
  for (std::uint64_t q = 0; q < wall_count; ++q) {
    WallList l;
    l.particle = r.vector<std::uint32_t>();
    l.history = r.vector<ContactHistory>();
    l.force = r.vector<Vec3>();
    l.overlap = r.vector<double>();
    const std::size_t m = l.particle.size();
    require(l.history.size() == m && l.force.size() == m && l.overlap.size() == m, "wall list");
    for (std::uint32_t k : l.particle) require(k < e.small_count_, "wall list particles");
    // Sorted by grain: the force pass looks up each block's entries, the rebuild old contacts.
    require(std::adjacent_find(l.particle.begin(), l.particle.end(), std::greater_equal<>()) ==
                l.particle.end(),
            "wall list order");
    e.wall_lists_.push_back(std::move(l));
  }
  const auto extra = r.value<std::uint64_t>();
  require(extra <= n * (n + e.walls_.size()), "large-particle contacts");
  for (std::uint64_t q = 0; q < extra; ++q) {
    const auto key = r.value<std::pair<std::int64_t, std::int64_t>>();
    e.large_extra_history_[key] = r.value<ContactHistory>();
  }
  e.stats_ = r.value<NeighborStats>();
  // Not saved, as they change no result: which grains rest (all are taken as moving) and how
  // the work is shared. The force blocks follow from the pair list.
  e.awake_.assign(e.small_count_, 1);
  e.touched_.assign(e.small_count_, 0);
  e.grain_material_ = e.shared_grain_material();
  e.split_force_blocks();
  e.balance_threads();
  return e;
}

}  // namespace gdrag::dem
