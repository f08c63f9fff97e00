// Engine::save and Engine::load: the engine's whole state in a versioned binary layout (see
// core/bytes.hpp), checked for consistency on load.
#include <algorithm>
#include <array>
#include <cstring>
#include <functional>
#include <istream>
#include <iterator>
#include <ostream>

#include "gdrag/core/bytes.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/dem/contact_models.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag::dem {
namespace {

constexpr char kMagic[8] = {'G', 'D', 'R', 'G', 'E', 'N', 'G', '1'};
// 2: pair history split in shear, rolling; 3: no per-pair partner torques or reverse index,
// settings gained skip_resting; 4: the cell grid's axis order (a layout-3 state has z slowest,
// and is still read); 5: settings field by field, with the contact model; 6: walls field by
// field (a struct's padding bytes are indeterminate: the same state must give the same bytes);
// 7: the activity mode in the settings, the grains' activity flags and the classification clock;
// 8: the drift bounds whole (whether a step's drift fits the lists decides when adaptive activity
// is classified: a state read without them classifies its first step after the drift).
constexpr std::uint32_t kLayoutVersion = 8;
constexpr std::uint32_t kOldestLayoutRead = 3;
// No vector in a state holds more elements than this; a larger count means damaged data.
constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 34;
constexpr const char* kSubject = "the engine state";

// EngineSettings as layouts 3 and 4 wrote them: the struct's bytes.
struct SettingsBeforeLayout5 {
  double dt;
  Vec3 gravity;
  double skin, large_skin, large_ratio;
  RollingModel rolling;
  bool sort_particles, skip_resting;
};
static_assert(sizeof(SettingsBeforeLayout5) == 64);
static_assert(sizeof(NeighborStats) == 24, "NeighborStats changed: see kLayoutVersion");

void save_settings(ByteWriter& w, const EngineSettings& s) {
  w.value(s.dt);
  w.value(s.gravity);
  w.value(s.skin);
  w.value(s.large_skin);
  w.value(s.large_ratio);
  w.value(s.rolling);
  w.value(s.sort_particles);
  w.value(s.skip_resting);
  w.value(s.contact.index);
  w.value(s.contact.characteristic_velocity);
  w.value(s.activity.mode);
  w.value(s.activity.quiet_speed);
  w.value(s.activity.buffer_layers);
  w.value(s.activity.interval);
}

EngineSettings load_settings(ByteReader& r, std::uint32_t version) {
  EngineSettings s;
  if (version < 5) {
    const auto old = r.value<SettingsBeforeLayout5>();
    s.dt = old.dt;
    s.gravity = old.gravity;
    s.skin = old.skin;
    s.large_skin = old.large_skin;
    s.large_ratio = old.large_ratio;
    s.rolling = old.rolling;
    s.sort_particles = old.sort_particles;
    s.skip_resting = old.skip_resting;
    return s;  // Hertz–Mindlin, the only model then
  }
  s.dt = r.value<double>();
  s.gravity = r.value<Vec3>();
  s.skin = r.value<double>();
  s.large_skin = r.value<double>();
  s.large_ratio = r.value<double>();
  s.rolling = r.value<RollingModel>();
  s.sort_particles = r.value<bool>();
  s.skip_resting = r.value<bool>();
  s.contact.index = r.value<std::uint32_t>();
  s.contact.characteristic_velocity = r.value<double>();
  if (version < 7) return s;  // exact activity, the only mode then
  s.activity.mode = r.value<ActivityMode>();
  s.activity.quiet_speed = r.value<double>();
  s.activity.buffer_layers = r.value<std::uint32_t>();
  s.activity.interval = r.value<std::uint32_t>();
  return s;
}

void save_walls(ByteWriter& w, const std::vector<Wall>& walls) {
  w.value<std::uint64_t>(walls.size());
  for (const Wall& wall : walls) {
    w.value(static_cast<std::int32_t>(wall.kind));
    w.value(wall.point);
    w.value(wall.direction);
    w.value(wall.radius);
    w.value(wall.material);
  }
}

std::vector<Wall> load_walls(ByteReader& r, std::uint32_t version) {
  if (version < 6) return r.vector<Wall>(kMaxElements);  // the structs' bytes
  const auto count = r.value<std::uint64_t>();
  if (count > 1 << 20) fail("{} is damaged ({} walls)", kSubject, count);
  std::vector<Wall> walls(count);
  for (Wall& wall : walls) {
    const auto kind = r.value<std::int32_t>();
    if (kind != static_cast<std::int32_t>(Wall::Kind::plane) &&
        kind != static_cast<std::int32_t>(Wall::Kind::cylinder))
      fail("{} is inconsistent (wall kind {})", kSubject, kind);
    wall.kind = static_cast<Wall::Kind>(kind);
    wall.point = r.value<Vec3>();
    wall.direction = r.value<Vec3>();
    wall.radius = r.value<double>();
    wall.material = r.value<MaterialId>();
  }
  return walls;
}

void require(bool ok, const char* what) {
  if (!ok) fail("{} is inconsistent ({})", kSubject, what);
}

}  // namespace

void Engine::save(std::ostream& out) const {
  std::string bytes;
  save_to(bytes);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) fail("writing the engine state failed");
}

void Engine::save_to(std::string& bytes) const {
  bytes.append(kMagic, sizeof kMagic);
  ByteWriter w(bytes);
  w.value(kLayoutVersion);
  save_settings(w, settings_);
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
  save_walls(w, walls_);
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
  w.value(grain_count_);
  w.value(smallest_radius_);
  w.value(largest_grain_radius_);
  w.vector(bounds_.position_at_build);
  w.value(bounds_.grain_drift);
  w.value(bounds_.drift);
  w.value(bounds_.speed);
  w.value(bounds_.acceleration);
  grid_.save(w);
  pairs_.save(w);
  w.value<std::uint64_t>(large_lists_.size());
  for (const LargeList& l : large_lists_) l.save(w);
  w.value<std::uint64_t>(wall_lists_.size());
  for (const ContactList& l : wall_lists_) {
    w.vector(l.grain);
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
  w.vector(activity_.awake);
  w.value(classified_at_);
  w.value(classified_);
  w.value(classifications_);
  w.value(wake_rounds_);
}

Engine Engine::load(std::istream& in) {
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return load_from(bytes);
}

Engine Engine::load_from(std::string_view bytes) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    fail("not a gdrag engine state");
  ByteReader r(bytes.substr(sizeof kMagic), kSubject);
  const auto version = r.value<std::uint32_t>();
  if (version < kOldestLayoutRead || version > kLayoutVersion)
    fail("engine state layout {} is not one this gdrag reads ({} to {})", version,
         kOldestLayoutRead, kLayoutVersion);
  Engine engine;
  engine.settings_ = load_settings(r, version);
  require(engine.settings_.contact.index < kContactModelCount, "contact model");
  const auto material_count = r.value<std::uint64_t>();
  require(material_count < 65536, "material count");
  std::vector<Material> materials(material_count);
  for (Material& m : materials) {
    m.name = r.string(4096);
    m.density = r.value<double>();
    m.youngs_modulus = r.value<double>();
    m.poisson_ratio = r.value<double>();
    m.restitution = r.value<double>();
    m.friction = r.value<double>();
    m.rolling_friction = r.value<double>();
  }
  auto pairs = r.vector<PairConstants>(kMaxElements);
  require(pairs.size() == material_count * material_count, "pair table");
  engine.materials_ = MaterialTable(std::move(materials), std::move(pairs));
  engine.walls_ = load_walls(r, version);
  ParticleStore& p = engine.p_;
  p.position = r.vector<Vec3>(kMaxElements);
  p.velocity = r.vector<Vec3>(kMaxElements);
  p.angular_velocity = r.vector<Vec3>(kMaxElements);
  p.force = r.vector<Vec3>(kMaxElements);
  p.torque = r.vector<Vec3>(kMaxElements);
  p.radius = r.vector<double>(kMaxElements);
  p.mass = r.vector<double>(kMaxElements);
  p.inv_mass = r.vector<double>(kMaxElements);
  p.inv_inertia = r.vector<double>(kMaxElements);
  p.material = r.vector<MaterialId>(kMaxElements);
  p.id = r.vector<std::int64_t>(kMaxElements);
  p.orientation = r.vector<Quat>(kMaxElements);
  const std::size_t n = p.position.size();
  for (std::size_t size :
       {p.velocity.size(), p.angular_velocity.size(), p.force.size(), p.torque.size(),
        p.radius.size(), p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(), p.material.size(),
        p.id.size(), p.orientation.size()})
    require(size == n, "particle arrays");
  for (MaterialId m : p.material) require(m < material_count, "material ids");
  for (const Wall& w : engine.walls_) require(w.material < material_count, "wall materials");
  engine.time_ = r.value<double>();
  engine.steps_ = r.value<std::uint64_t>();
  engine.initialized_ = r.value<bool>();
  engine.grain_count_ = r.value<std::uint32_t>();
  require(engine.grain_count_ <= n, "grain count");
  engine.smallest_radius_ = r.value<double>();
  engine.largest_grain_radius_ = r.value<double>();
  engine.bounds_.position_at_build = r.vector<Vec3>(kMaxElements);
  // A never-stepped engine has built no lists yet (its first step does).
  require(engine.bounds_.position_at_build.size() == engine.grain_count_ ||
              (!engine.initialized_ && engine.bounds_.position_at_build.empty()),
          "grain lists");
  engine.bounds_.grain_drift = r.value<double>();
  if (version >= 8) {
    engine.bounds_.drift = r.value<double>();
    engine.bounds_.speed = r.value<double>();
    engine.bounds_.acceleration = r.value<double>();
    for (double bound : {engine.bounds_.drift, engine.bounds_.speed, engine.bounds_.acceleration})
      require(bound >= 0, "drift bounds");  // NaN fails too
  }
  engine.grid_.load(r, version, engine.grain_count_);
  require(engine.grid_.built() || !engine.initialized_, "cell grid of a stepped engine");
  engine.pairs_.load(r, engine.grain_count_, engine.settings_.rolling == RollingModel::epsd);
  const auto large_count = r.value<std::uint64_t>();
  require(large_count == n - engine.grain_count_, "large particles");
  for (std::uint64_t q = 0; q < large_count; ++q)
    engine.large_lists_.push_back(LargeList::load(r, n, engine.grain_count_));
  const auto wall_count = r.value<std::uint64_t>();
  require(wall_count == engine.walls_.size(), "wall lists");
  for (std::uint64_t q = 0; q < wall_count; ++q) {
    ContactList l;
    l.grain = r.vector<std::uint32_t>(kMaxElements);
    l.history = r.vector<ContactHistory>(kMaxElements);
    l.force = r.vector<Vec3>(kMaxElements);
    l.overlap = r.vector<double>(kMaxElements);
    const std::size_t m = l.size();
    require(l.history.size() == m && l.force.size() == m && l.overlap.size() == m, "wall list");
    for (std::uint32_t k : l.grain) require(k < engine.grain_count_, "wall list particles");
    // Sorted by grain: the force pass looks up each block's entries, the rebuild old contacts.
    require(
        std::adjacent_find(l.grain.begin(), l.grain.end(), std::greater_equal<>()) == l.grain.end(),
        "wall list order");
    engine.wall_lists_.push_back(std::move(l));
  }
  const auto extra = r.value<std::uint64_t>();
  require(extra <= n * (n + engine.walls_.size()), "large-particle contacts");
  for (std::uint64_t q = 0; q < extra; ++q) {
    const auto key = r.value<std::pair<std::int64_t, std::int64_t>>();
    engine.large_extra_history_[key] = r.value<ContactHistory>();
  }
  engine.stats_ = r.value<NeighborStats>();
  engine.activity_.reset(engine.grain_count_);
  if (version >= 7) {
    const auto mode = static_cast<std::uint8_t>(engine.settings_.activity.mode);
    require(mode <= static_cast<std::uint8_t>(ActivityMode::adaptive), "activity mode");
    engine.activity_.awake = r.vector<GrainActivity::Flag>(kMaxElements);
    require(engine.activity_.awake.size() == engine.grain_count_, "activity flags");
    for (GrainActivity::Flag f : engine.activity_.awake)
      require(f <= GrainActivity::kFrozen &&
                  (f != GrainActivity::kFrozen || engine.settings_.activity.adaptive()),
              "activity flags");
    engine.classified_at_ = r.value<std::uint64_t>();
    engine.classified_ = r.value<bool>();
    engine.classifications_ = r.value<std::uint64_t>();
    engine.wake_rounds_ = r.value<std::uint64_t>();
  }
  engine.frozen_grains_ = engine.activity_.frozen_count();
  // Not saved, as it changes no result: how the work is shared. The force blocks follow from the
  // pair list, the adaptive layout from them and the activity flags.
  engine.grain_material_ = engine.shared_grain_material();
  engine.blocks_.split(engine.pairs_, engine.grain_count_);
  engine.lay_out_activity();
  engine.balance_threads();
  return engine;
}

}  // namespace gdrag::dem
