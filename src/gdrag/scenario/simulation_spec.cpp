#include "gdrag/scenario/simulation_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>

#include "gdrag/core/error.hpp"
#include "gdrag/dem/contact_models.hpp"
#include "gdrag/scenario/material_presets.hpp"
#include "gdrag/scenario/packing_file.hpp"

namespace gdrag::scenario {
namespace {

dem::Material read_material(const io::ConfigTable& t) {
  dem::Material m;
  const std::optional<std::string> preset = t.optional_string("preset");
  if (preset) m = material_preset(*preset, t);
  m.name = preset ? t.string_or("name", *preset) : t.string("name");
  // Without a preset every value is required; with one, each given value overrides it.
  auto value = [&](const std::string& key, double preset_value) {
    return preset ? t.number_or(key, preset_value) : t.number(key);
  };
  m.density = value("density", m.density);
  m.youngs_modulus = value("youngs_modulus", m.youngs_modulus);
  m.poisson_ratio = value("poisson_ratio", m.poisson_ratio);
  m.restitution = value("restitution", m.restitution);
  m.friction = value("friction", m.friction);
  m.rolling_friction = t.number_or("rolling_friction", m.rolling_friction);
  if (!(m.density > 0)) t.fail_at("density", fmt::format("must be positive (got {})", m.density));
  if (!(m.youngs_modulus > 0))
    t.fail_at("youngs_modulus", fmt::format("must be positive (got {})", m.youngs_modulus));
  if (!(m.poisson_ratio > -1 && m.poisson_ratio < 0.5))
    t.fail_at("poisson_ratio", fmt::format("must lie in (-1, 0.5) (got {})", m.poisson_ratio));
  if (!(m.restitution > 0 && m.restitution <= 1))
    t.fail_at("restitution", fmt::format("must lie in (0, 1] (got {})", m.restitution));
  if (!(m.friction >= 0)) t.fail_at("friction", fmt::format("must be >= 0 (got {})", m.friction));
  if (!(m.rolling_friction >= 0))
    t.fail_at("rolling_friction", fmt::format("must be >= 0 (got {})", m.rolling_friction));
  return m;
}

dem::PairOverride read_pair(const io::ConfigTable& t, const std::vector<dem::Material>& materials) {
  const std::vector<std::string> names = t.strings("materials");
  if (names.size() != 2) t.fail_at("materials", "expected two material names");
  dem::PairOverride o;
  dem::MaterialId ids[2];
  for (int k = 0; k < 2; ++k) {
    auto it = std::find_if(materials.begin(), materials.end(),
                           [&](const dem::Material& m) { return m.name == names[k]; });
    if (it == materials.end())
      t.fail_at("materials", fmt::format("no material named '{}'", names[k]));
    ids[k] = static_cast<dem::MaterialId>(it - materials.begin());
  }
  o.a = ids[0];
  o.b = ids[1];
  o.restitution = t.optional_number("restitution");
  o.friction = t.optional_number("friction");
  o.rolling_friction = t.optional_number("rolling_friction");
  if (o.restitution && !(*o.restitution > 0 && *o.restitution <= 1))
    t.fail_at("restitution", fmt::format("must lie in (0, 1] (got {})", *o.restitution));
  if (o.friction && !(*o.friction >= 0)) t.fail_at("friction", "must be >= 0");
  if (o.rolling_friction && !(*o.rolling_friction >= 0))
    t.fail_at("rolling_friction", "must be >= 0");
  return o;
}

Vec3 unit_vector(const io::ConfigTable& t, const std::string& key, const Vec3& fallback) {
  const Vec3 v = t.vec3_or(key, fallback);
  if (!(v.norm() > 0)) t.fail_at(key, "must be a non-zero vector");
  return v.normalized();
}

}  // namespace

dem::MaterialId material_named(const io::ConfigTable& t, const std::string& key,
                               const dem::MaterialTable& materials) {
  const std::string name = t.string(key);
  if (auto id = materials.find(name)) return *id;
  std::vector<std::string> names;
  for (const auto& m : materials.materials()) names.push_back(m.name);
  t.fail_at(key, fmt::format("no material named '{}' (defined: {})", name, fmt::join(names, ", ")));
}

namespace {

dem::Wall read_wall(const io::ConfigTable& t, const dem::MaterialTable& materials) {
  dem::Wall w;
  const std::string type = t.string("type");
  w.material = material_named(t, "material", materials);
  w.point = t.vec3("point");
  if (type == "plane") {
    w.kind = dem::Wall::Kind::plane;
    w.direction = unit_vector(t, "normal", Vec3::UnitZ());
    if (!t.has("normal")) t.fail_at("normal", "missing; expected the plane's normal [x, y, z]");
  } else if (type == "cylinder") {
    w.kind = dem::Wall::Kind::cylinder;
    w.direction = unit_vector(t, "axis", Vec3::UnitZ());
    w.radius = t.number("radius");
    if (!(w.radius > 0)) t.fail_at("radius", fmt::format("must be positive (got {})", w.radius));
  } else {
    t.fail_at("type", fmt::format("expected \"plane\" or \"cylinder\", got \"{}\"", type));
  }
  return w;
}

dem::RollingModel read_rolling_model(const io::ConfigTable& t) {
  const std::string name = t.string_or("rolling_model", "none");
  if (name == "none") return dem::RollingModel::none;
  if (name == "cdt") return dem::RollingModel::cdt;
  if (name == "epsd") return dem::RollingModel::epsd;
  t.fail_at("rolling_model",
            fmt::format("expected \"none\", \"cdt\" or \"epsd\", got \"{}\"", name));
}

// [simulation] contact_model (default "hertz") and, for "hooke", characteristic_velocity.
dem::ContactModelSettings read_contact_model(const io::ConfigTable& t) {
  dem::ContactModelSettings s;
  const std::string name = t.string_or("contact_model", dem::contact_model_name(0));
  const std::optional<std::uint32_t> index = dem::contact_model_index(name);
  if (!index) {
    std::string names;
    for (const char* known : dem::kContactModelNames)
      names += fmt::format("{}\"{}\"", names.empty() ? "" : " or ", known);
    t.fail_at("contact_model", fmt::format("expected {}, got \"{}\"", names, name));
  }
  s.index = *index;
  const bool hooke = name == dem::Hooke::kName;
  if (t.has("characteristic_velocity")) {
    if (!hooke) t.fail_at("characteristic_velocity", "is read by contact_model = \"hooke\" only");
    s.characteristic_velocity = t.number("characteristic_velocity");
    if (!(s.characteristic_velocity > 0))
      t.fail_at("characteristic_velocity",
                fmt::format("must be positive (m/s; got {})", s.characteristic_velocity));
  } else if (hooke) {
    t.fail_at("characteristic_velocity",
              "missing: contact_model = \"hooke\" sets its stiffness from a characteristic "
              "impact velocity (m/s), as LIGGGHTS' characteristicVelocity");
  }
  return s;
}

// [simulation] activity (default "exact") and the adaptive mode's thresholds. The defaults are
// assumed (docs/engine.md says what they trade).
dem::ActivitySettings read_activity(const io::ConfigTable& t) {
  dem::ActivitySettings a;
  const std::string mode = t.string_or("activity", "exact");
  if (mode == "exact")
    a.mode = dem::ActivityMode::exact;
  else if (mode == "adaptive")
    a.mode = dem::ActivityMode::adaptive;
  else
    t.fail_at("activity", fmt::format("expected \"exact\" or \"adaptive\", got \"{}\"", mode));
  a.quiet_speed = t.number_or("activity_quiet_speed", kDefaultQuietSpeed);
  if (!(a.quiet_speed > 0))
    t.fail_at("activity_quiet_speed", fmt::format("must be positive (m/s; got {})", a.quiet_speed));
  const std::int64_t layers = t.integer_or("activity_buffer_layers", kDefaultBufferLayers);
  if (layers < 0 || layers > 64)
    t.fail_at("activity_buffer_layers", fmt::format("must be 0 to 64 (got {})", layers));
  a.buffer_layers = static_cast<std::uint32_t>(layers);
  const std::int64_t interval = t.integer_or("activity_interval", kDefaultActivityInterval);
  if (interval < 1 || interval > 1'000'000)
    t.fail_at("activity_interval", fmt::format("must be 1 to 1000000 steps (got {})", interval));
  a.interval = static_cast<std::uint32_t>(interval);
  return a;
}

// [simulation] activity_quiet_fraction: the limit an impact's launch speed sets on the quiet
// speed (SimulationSpec::quiet_fraction).
double read_quiet_fraction(const io::ConfigTable& t) {
  const double fraction = t.number_or("activity_quiet_fraction", kDefaultQuietFraction);
  if (!(fraction >= 0))
    t.fail_at("activity_quiet_fraction",
              fmt::format("must be >= 0 (of the launch speed; 0: activity_quiet_speed alone; "
                          "got {})",
                          fraction));
  return fraction;
}

dem::CoulombLimit read_coulomb_limit(const io::ConfigTable& t) {
  const std::string name = t.string_or("coulomb_limit", "elastic");
  if (name == "elastic") return dem::CoulombLimit::elastic;
  if (name == "total") return dem::CoulombLimit::total;
  t.fail_at("coulomb_limit", fmt::format("expected \"elastic\" or \"total\", got \"{}\"", name));
}

}  // namespace

double smallest_rayleigh_time(const dem::ParticleStore& particles,
                              const dem::MaterialTable& materials) {
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < particles.size(); ++k) {
    dem::Material m = materials.material(particles.material[k]);
    // A projectile's density is its own mass over its volume, not its material's.
    m.density = particles.mass[k] / (4.0 / 3.0 * M_PI * std::pow(particles.radius[k], 3));
    smallest = std::min(smallest, dem::rayleigh_time(m, particles.radius[k]));
  }
  return smallest;
}

double resolve_time_step(const io::ConfigTable& simulation, double rayleigh_time,
                         const std::string& key) {
  const toml::node* node = simulation.node(key);
  if (node == nullptr)
    simulation.fail_at(key, "missing; expected a time step in seconds or \"auto\"");
  if (auto text = node->value_exact<std::string>()) {
    if (*text != "auto")
      simulation.fail_at(key, fmt::format("expected a number or \"auto\", got \"{}\"", *text));
    if (!std::isfinite(rayleigh_time))
      simulation.fail_at(key, "\"auto\" needs at least one particle");
    return kAutoStepFraction * rayleigh_time;
  }
  const double dt = simulation.number(key);
  if (!(dt > 0)) simulation.fail_at(key, fmt::format("must be positive (got {})", dt));
  const double limit = kStableFraction * rayleigh_time;
  if (dt > limit)
    simulation.fail_at(
        key,
        fmt::format("{} s is above the stability limit {:.4g} s ({} × the smallest "
                    "Rayleigh time {:.4g} s); use at most that, or \"auto\" ({:.4g} s)",
                    dt, limit, kStableFraction, rayleigh_time, kAutoStepFraction * rayleigh_time));
  return dt;
}

InitialOverlap check_initial_overlaps(const dem::ParticleStore& particles,
                                      const std::vector<dem::Wall>& walls, double tolerated) {
  InitialOverlap deepest;
  const auto record = [&](double depth, double radius, const std::string& between) {
    const double fraction = depth / radius;
    if (fraction > tolerated) {
      if (tolerated == 0.0) fail("{} overlap at the start", between);
      fail(
          "{} overlap at the start by {:.3g} % of the smaller radius; a packing may overlap by up "
          "to {:.3g} % (the small overlaps of a settled bed)",
          between, 100.0 * fraction, 100.0 * tolerated);
    }
    if (fraction > deepest.fraction) deepest = {fraction, between};
  };
  const std::size_t n = particles.size();
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t w = 0; w < walls.size(); ++w) {
      Vec3 normal;
      const double gap = walls[w].gap(particles.position[k], normal);
      if (gap < particles.radius[k])
        record(particles.radius[k] - gap, particles.radius[k],
               fmt::format("particle {} and wall {}", particles.id[k], w));
    }
  // Hash grid of cell = largest diameter: each pair is checked in one of the 27 neighbor cells.
  double largest = 0;
  for (double r : particles.radius) largest = std::max(largest, r);
  const double cell = 2 * largest;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  // Unsigned: the hash may wrap, which is defined for unsigned arithmetic only.
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x) * 73856093u) ^
           (static_cast<std::uint64_t>(y) * 19349663u) ^
           (static_cast<std::uint64_t>(z) * 83492791u);
  };
  // A particle any distance away is a valid input: cells beyond ±2^20 share the outermost ones
  // (the distances decide, the cells only group), so no cell index leaves the integers.
  constexpr double kOutermostCell = 1 << 20;
  auto cell_of = [&](double v) {
    return static_cast<std::int64_t>(
        std::clamp(std::floor(v / cell), -kOutermostCell, kOutermostCell));
  };
  auto coords = [&](const Vec3& x) {
    return std::array<std::int64_t, 3>{cell_of(x.x()), cell_of(x.y()), cell_of(x.z())};
  };
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = coords(particles.position[k]);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          auto it = grid.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            const double reach = particles.radius[k] + particles.radius[j];
            const double distance2 = (particles.position[k] - particles.position[j]).squaredNorm();
            if (distance2 < reach * reach)
              record(reach - std::sqrt(distance2),
                     std::min(particles.radius[k], particles.radius[j]),
                     fmt::format("particles {} and {}", particles.id[j], particles.id[k]));
          }
        }
    grid[key(c[0], c[1], c[2])].push_back(k);
  }
  return deepest;
}

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string content_hash(const std::string& text) {
  return fmt::format("fnv1a64:{:016x}", fnv1a64(text));
}

SimulationSpec read_engine_setup(const io::ConfigDocument& document,
                                 const io::ConfigTable& simulation) {
  const io::ConfigTable& root = document.root();
  SimulationSpec spec;
  spec.config_hash = content_hash(document.text());
  spec.config_values = document.values();

  std::vector<dem::Material> materials;
  for (const io::ConfigTable* t : root.tables("materials")) {
    dem::Material m = read_material(*t);
    for (const auto& other : materials)
      if (other.name == m.name)
        t->fail_at("name", fmt::format("material '{}' is defined twice", m.name));
    materials.push_back(m);
  }
  if (materials.empty())
    root.fail_at("materials", "missing; define at least one [[materials]] table");
  std::vector<dem::PairOverride> overrides;
  for (const io::ConfigTable* t : root.tables("pairs"))
    overrides.push_back(read_pair(*t, materials));
  spec.materials = dem::MaterialTable(materials, overrides, read_coulomb_limit(simulation));

  for (const io::ConfigTable* t : root.tables("walls"))
    spec.walls.push_back(read_wall(*t, spec.materials));

  const std::int64_t seed = simulation.integer_or("seed", 0);
  if (seed < 0) simulation.fail_at("seed", "must be >= 0");
  spec.seed = static_cast<std::uint64_t>(seed);
  spec.engine.rolling = read_rolling_model(simulation);
  spec.engine.contact = read_contact_model(simulation);
  spec.activity = read_activity(simulation);
  spec.quiet_fraction = read_quiet_fraction(simulation);
  const bool any_rolling =
      std::any_of(materials.begin(), materials.end(),
                  [](const dem::Material& m) { return m.rolling_friction > 0; });
  if (any_rolling && spec.engine.rolling == dem::RollingModel::none)
    simulation.fail_at("rolling_model",
                       "a material has rolling_friction > 0: choose \"cdt\" or \"epsd\"");

  spec.engine.gravity = root.table("gravity").vec3("vector");

  if (const io::ConfigTable* neighbor = root.optional_table("neighbor")) {
    spec.engine.skin = neighbor->number_or("skin", 0.0);
    spec.engine.large_skin = neighbor->number_or("large_skin", 0.0);
    spec.engine.large_ratio = neighbor->number_or("large_ratio", spec.engine.large_ratio);
    spec.engine.sort_particles = neighbor->boolean_or("sort", true);
    if (spec.engine.skin < 0) neighbor->fail_at("skin", "must be >= 0 (0: automatic)");
    if (neighbor->has("impact_skin")) {
      spec.impact_skin = neighbor->number("impact_skin");
      if (!(*spec.impact_skin > 0)) neighbor->fail_at("impact_skin", "must be > 0 (m)");
    }
    if (!(spec.engine.large_ratio >= 1)) neighbor->fail_at("large_ratio", "must be >= 1");
  }
  return spec;
}

void finish_time_settings(const io::ConfigTable& simulation, SimulationSpec& spec) {
  spec.rayleigh_time = smallest_rayleigh_time(spec.particles, spec.materials);
  spec.engine.dt = resolve_time_step(simulation, spec.rayleigh_time);
  spec.duration = simulation.number("duration");
  if (!(spec.duration > 0))
    simulation.fail_at("duration", fmt::format("must be positive (got {})", spec.duration));
}

SimulationSpec read_simulation_spec(const io::ConfigDocument& document) {
  const io::ConfigTable& root = document.root();
  const io::ConfigTable& simulation = root.table("simulation");
  SimulationSpec spec = read_engine_setup(document, simulation);
  const dem::MaterialTable& materials = spec.materials;

  std::int64_t id = 0;
  for (const io::ConfigTable* t : root.tables("particles")) {
    const double radius = t->number("radius");
    if (!(radius > 0)) t->fail_at("radius", fmt::format("must be positive (got {})", radius));
    const dem::MaterialId mat = material_named(*t, "material", materials);
    const Vec3 x = t->vec3("position");
    const Vec3 v = t->vec3_or("velocity", Vec3::Zero());
    const Vec3 w = t->vec3_or("angular_velocity", Vec3::Zero());
    if (auto mass = t->optional_number("mass")) {
      if (!(*mass > 0)) t->fail_at("mass", fmt::format("must be positive (got {})", *mass));
      spec.particles.add_with_mass(x, v, w, radius, *mass, mat, id);
    } else {
      spec.particles.add(x, v, w, radius, materials.material(mat).density, mat, id);
    }
    if (t->boolean_or("fixed", false)) spec.particles.fix(spec.particles.size() - 1);
    ++id;
  }
  check_initial_overlaps(spec.particles, spec.walls);
  // A packing from a file is settled: its grains touch each other and the walls by design.
  if (const io::ConfigTable* bed = root.optional_table("bed")) {
    const dem::MaterialId mat = material_named(*bed, "material", materials);
    const std::filesystem::path file = document.resolve(bed->string("from"));
    read_packing_csv(file, mat, materials.material(mat).density, id, spec.particles);
  }
  finish_time_settings(simulation, spec);
  if (simulation.has("activity_quiet_fraction"))
    simulation.fail_at("activity_quiet_fraction",
                       "is read by impact configs only (a fraction of the projectile's launch "
                       "speed); set activity_quiet_speed");
  spec.engine.activity = spec.activity;  // a plain run is adaptive from its start

  if (const io::ConfigTable* output = root.optional_table("output")) {
    const std::int64_t every = output->integer_or("particles_every", 0);
    if (every < 0)
      output->fail_at("particles_every", "must be >= 0 (0: first and last frame only)");
    spec.output.particles_every = static_cast<std::uint64_t>(every);
    const double interval =
        output->number_or("checkpoint_interval", spec.output.checkpoint_interval);
    if (!(interval >= 0))
      output->fail_at(
          "checkpoint_interval",
          fmt::format("must be >= 0 wall seconds (0: no checkpoints; got {})", interval));
    spec.output.checkpoint_interval = interval;
  }
  return spec;
}

dem::Engine make_engine(const SimulationSpec& spec) {
  return dem::Engine(spec.particles, spec.walls, spec.materials, spec.engine);
}

}  // namespace gdrag::scenario
