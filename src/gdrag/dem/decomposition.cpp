// The engine spread over ranks (see decomposition.hpp): the slabs, the migration of grains with
// their contact history at each rebuild, each step's ghost update and the gathering of the
// grains in the global order.
#include "gdrag/dem/decomposition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "gdrag/core/bytes.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag::dem {

int Decomposition::owner_of(std::int64_t plane) const {
  const auto after = std::upper_bound(first_plane.begin(), first_plane.end(), plane);
  return static_cast<int>(after - first_plane.begin()) - 1;
}

std::vector<std::int64_t> cut_planes(const std::vector<std::uint64_t>& work_per_plane, int ranks) {
  const auto planes = static_cast<std::int64_t>(work_per_plane.size());
  const auto total = static_cast<std::int64_t>(
      std::accumulate(work_per_plane.begin(), work_per_plane.end(), std::uint64_t{0}));
  std::vector<std::int64_t> first(ranks + 1, planes);
  first[0] = 0;
  std::int64_t plane = 0;
  std::int64_t before = 0;  // the work of the planes before `plane`
  for (int r = 1; r < ranks; ++r) {
    // Cut where the work before comes nearest r/ranks of all (in units of 1/ranks: exact),
    // past any empty planes there (else empty planes at the start would leave slabs empty).
    const std::int64_t target = total * r;
    auto distance = [&](std::int64_t work) { return std::abs(work * ranks - target); };
    while (plane < planes &&
           (work_per_plane[plane] == 0 ||
            distance(before + static_cast<std::int64_t>(work_per_plane[plane])) < distance(before)))
      before += static_cast<std::int64_t>(work_per_plane[plane++]);
    first[r] = plane;
  }
  return first;
}

namespace {

constexpr const char* kSubject = "a message between ranks";

// A contact of a grain's pair row, by its partner's index in the global order as of the last
// rebuild (the order in which the grains arrive, so the receiver finds it by a binary search).
struct PairRecord {
  std::uint64_t partner;
  Vec3 shear, rolling, force;
  double overlap;
};
struct WallRecord {  // also a large particle's contact: `wall` is then its list's number
  std::uint32_t wall;
  ContactHistory history;
};

// Contact records as they arrive, each with the arrival index of the grain that holds it.
struct HeldRecords {
  std::vector<PairRecord> pairs;
  std::vector<WallRecord> walls, large;
  std::vector<std::uint32_t> pair_holder, wall_holder, large_holder;
  void add(const std::vector<PairRecord>& p, const std::vector<WallRecord>& w,
           const std::vector<WallRecord>& l, std::uint32_t holder) {
    append(pairs, pair_holder, p, holder);
    append(walls, wall_holder, w, holder);
    append(large, large_holder, l, holder);
  }

 private:
  template <class Record>
  static void append(std::vector<Record>& to, std::vector<std::uint32_t>& holders,
                     const std::vector<Record>& records, std::uint32_t holder) {
    to.insert(to.end(), records.begin(), records.end());
    holders.insert(holders.end(), records.size(), holder);
  }
};

// The entries of grains in lists sorted by grain, as records, for grains asked in increasing
// order (each list is walked once, until rewind()).
class ListRecords {
 public:
  explicit ListRecords(std::vector<const ContactList*> lists)
      : lists_(std::move(lists)), at_(lists_.size(), 0) {}
  void rewind() { std::fill(at_.begin(), at_.end(), 0); }
  void of(std::uint32_t k, std::vector<WallRecord>& records) {
    records.clear();
    for (std::size_t l = 0; l < lists_.size(); ++l) {
      const ContactList& list = *lists_[l];
      std::size_t& at = at_[l];
      while (at < list.grain.size() && list.grain[at] < k) ++at;
      if (at < list.grain.size() && list.grain[at] == k)
        records.push_back({static_cast<std::uint32_t>(l), list.history[at]});
    }
  }

 private:
  std::vector<const ContactList*> lists_;
  std::vector<std::size_t> at_;
};

// The lists rebuilt from records held by grains (their index now).
void lists_from_records(const std::vector<ContactList*>& lists,
                        const std::vector<WallRecord>& records,
                        const std::vector<std::uint32_t>& holder) {
  for (std::size_t l = 0; l < lists.size(); ++l) {
    std::vector<std::pair<std::uint32_t, ContactHistory>> entries;
    for (std::size_t q = 0; q < records.size(); ++q)
      if (records[q].wall == l) entries.emplace_back(holder[q], records[q].history);
    std::sort(entries.begin(), entries.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    ContactList& list = *lists[l];
    list.start({});
    for (const auto& [grain, history] : entries) {
      list.grain.push_back(grain);
      list.history.push_back(history);
      list.force.push_back(Vec3::Zero());
      list.overlap.push_back(0.0);
    }
  }
}

// A grain's whole state, as it travels between ranks.
void write_grain(ByteWriter& w, const ParticleStore& p, std::uint32_t k) {
  ParticleStore::for_each_array([&](const auto& values) { w.value(values[k]); }, p);
}

void read_grain(ByteReader& r, ParticleStore& p) {
  ParticleStore::for_each_array(
      [&](auto& values) {
        values.push_back(r.value<typename std::decay_t<decltype(values)>::value_type>());
      },
      p);
}

// A wall's or a large particle's list entries: copied, as they travel.
void copy_entry(ContactList& to, const ContactList& from, std::size_t entry, std::uint32_t grain) {
  to.grain.push_back(grain);
  to.history.push_back(from.history[entry]);
  to.force.push_back(from.force[entry]);
  to.overlap.push_back(from.overlap[entry]);
}
void copy_entry(LargeList& to, const LargeList& from, std::size_t entry, std::uint32_t grain) {
  copy_entry(static_cast<ContactList&>(to), from, entry, grain);
  to.owner_torque.push_back(from.owner_torque[entry]);
  to.grain_torque.push_back(from.grain_torque[entry]);
}
void write_entry(ByteWriter& w, const ContactList& list, std::size_t entry) {
  w.value(list.history[entry]);
  w.value(list.force[entry]);
  w.value(list.overlap[entry]);
}
void write_entry(ByteWriter& w, const LargeList& list, std::size_t entry) {
  write_entry(w, static_cast<const ContactList&>(list), entry);
  w.value(list.owner_torque[entry]);
  w.value(list.grain_torque[entry]);
}
void read_entry(ByteReader& r, ContactList& list, std::uint32_t grain) {
  list.grain.push_back(grain);
  list.history.push_back(r.value<ContactHistory>());
  list.force.push_back(r.value<Vec3>());
  list.overlap.push_back(r.value<double>());
}
void read_entry(ByteReader& r, LargeList& list, std::uint32_t grain) {
  read_entry(r, static_cast<ContactList&>(list), grain);
  list.owner_torque.push_back(r.value<Vec3>());
  list.grain_torque.push_back(r.value<Vec3>());
}

// The entries of the grains [first, end) alone, their grains counted from `base`.
template <class List>
void keep_entries(List& list, std::uint32_t first, std::uint32_t end, std::uint32_t base) {
  List kept;
  for (std::size_t entry = 0; entry < list.size(); ++entry)
    if (list.grain[entry] >= first && list.grain[entry] < end)
      copy_entry(kept, list, entry, list.grain[entry] - base);
  std::swap(static_cast<ContactList&>(list), static_cast<ContactList&>(kept));
  if constexpr (std::is_same_v<List, LargeList>) {
    list.owner_torque = std::move(kept.owner_torque);
    list.grain_torque = std::move(kept.grain_torque);
  }
}

// The entries of the grains this rank owns, by their global index; read back in rank order
// they are one process's list.
template <class List>
void write_owned_entries(ByteWriter& w, const List& list, const Decomposition& d) {
  std::uint64_t entries = 0;
  for (std::uint32_t g : list.grain) entries += g >= d.owned_begin && g < d.owned_end;
  w.value(entries);
  for (std::size_t entry = 0; entry < list.size(); ++entry) {
    const std::uint32_t g = list.grain[entry];
    if (g < d.owned_begin || g >= d.owned_end) continue;
    w.value(d.global_index[g]);
    write_entry(w, list, entry);
  }
}
template <class List>
void read_entries(ByteReader& r, List& list) {
  const auto entries = r.value<std::uint64_t>();
  for (std::uint64_t e = 0; e < entries; ++e)
    read_entry(r, list, static_cast<std::uint32_t>(r.value<std::uint64_t>()));
}

}  // namespace

bool Engine::begin_spread(const parallel::Communicator& comm) {
  if (distributed()) fail("the engine is spread over ranks already");
  if (!settings_.sort_particles)
    fail("grains spread over ranks are kept in cell order: [neighbors] sort must stay true");
  if (!comm.distributed()) return false;  // one rank is one process: nothing to spread
  decomposition_ = Decomposition{};
  decomposition_.comm = &comm;
  decomposition_.first_plane.assign(comm.size() + 1, 0);
  return true;
}

Engine Engine::spread_from(ParticleStore whole, std::vector<Wall> walls, MaterialTable materials,
                           EngineSettings settings, const parallel::Communicator& comm) {
  if (!comm.distributed()) return Engine(std::move(whole), walls, materials, settings);
  // What the engine of the whole would take from all its particles, found at rank 0: the
  // smallest radius (which particles are large; the default skin), the largest, and the one
  // material of the grains if they share one.
  struct Whole {
    double smallest = 1.0, largest = 0.0;
    std::int32_t shared_material = -1;  // none
    std::uint8_t has_large = 0;
  } facts;
  if (comm.root() && whole.size() > 0) {
    facts.smallest = *std::min_element(whole.radius.begin(), whole.radius.end());
    facts.largest = *std::max_element(whole.radius.begin(), whole.radius.end());
    facts.has_large = facts.largest > settings.large_ratio * facts.smallest;
    const bool shared = std::all_of(whole.material.begin(), whole.material.end(),
                                    [&](MaterialId m) { return m == whole.material[0]; });
    if (shared) facts.shared_material = static_cast<std::int32_t>(whole.material[0]);
  }
  facts = comm.broadcast_value(facts);
  if (facts.has_large) {  // rare (a bed of grains only is the rule): built whole everywhere
    std::string bytes;
    if (comm.root()) {
      ByteWriter w(bytes);
      for (std::uint32_t k = 0; k < whole.size(); ++k) write_grain(w, whole, k);
    }
    bytes = comm.broadcast(std::move(bytes));
    if (!comm.root()) {
      ByteReader r(bytes, kSubject);
      while (!r.at_end()) read_grain(r, whole);
    }
    Engine engine(std::move(whole), walls, materials, settings);
    engine.distribute(comm);
    return engine;
  }
  if (settings.skin <= 0) settings.skin = 0.2 * facts.smallest;  // as the whole would have it
  // Rank r's piece: the grains [n r / R, n (r + 1) / R).
  const auto ranks = static_cast<std::uint64_t>(comm.size());
  const std::uint64_t n = comm.root() ? whole.size() : 0;
  std::vector<std::string> outgoing(ranks);
  ParticleStore piece;
  if (comm.root()) {
    for (std::uint64_t r = 1; r < ranks; ++r) {
      ByteWriter w(outgoing[r]);
      for (std::uint64_t k = n * r / ranks; k < n * (r + 1) / ranks; ++k)
        write_grain(w, whole, static_cast<std::uint32_t>(k));
    }
    std::vector<std::uint32_t> first(n / ranks);
    std::iota(first.begin(), first.end(), 0u);
    piece = whole.subset(first);
    whole = ParticleStore{};
  }
  const std::vector<std::string> incoming = comm.exchange(outgoing);
  outgoing.clear();
  if (!comm.root()) {
    ByteReader r(incoming[0], kSubject);
    while (!r.at_end()) read_grain(r, piece);
  }
  Engine engine(std::move(piece), std::move(walls), std::move(materials), settings);
  engine.smallest_radius_ = facts.smallest;
  engine.largest_grain_radius_ = facts.largest;
  engine.grain_material_ =
      facts.shared_material < 0
          ? std::nullopt
          : std::optional<MaterialId>(static_cast<MaterialId>(facts.shared_material));
  engine.begin_spread(comm);
  Decomposition& d = engine.decomposition_;
  d.owned_begin = 0;
  d.owned_end = engine.grain_count_;
  d.global_offset = comm.exclusive_sum(engine.grain_count_);
  d.global_index.resize(engine.grain_count_);
  std::iota(d.global_index.begin(), d.global_index.end(), d.global_offset);
  return engine;
}

void Engine::distribute(const parallel::Communicator& comm) {
  if (!begin_spread(comm)) return;
  if (initialized_ && grid_.built()) {
    keep_own_slab();
    return;
  }
  // Not stepped yet: rank 0 starts with every grain, and the first step's rebuild sends each
  // to the rank that owns it.
  if (!comm.root()) {
    p_ = p_.subset(large_particle_indices());  // every rank has the large particles
    for (std::size_t q = 0; q < large_lists_.size(); ++q) {
      large_lists_[q].owner = static_cast<std::uint32_t>(q);
      large_lists_[q].start({});
    }
    grain_count_ = 0;
    activity_.reset(0);
    bounds_.position_at_build.clear();
    pairs_ = GrainPairList{};
    pairs_.row_start.assign(1, 0);
    spare_pairs_ = GrainPairList{};
    for (ContactList& list : wall_lists_) list = ContactList{};
    layout_.clear();
  }
  decomposition_.owned_begin = 0;
  decomposition_.owned_end = grain_count_;
  // Rank 0's grains are the global order (a loaded state's pair rows name them by it).
  decomposition_.global_index.resize(grain_count_);
  std::iota(decomposition_.global_index.begin(), decomposition_.global_index.end(), 0);
}

// The slabs from the grid of the last rebuild (its planes' grains), and of every list the part
// that this rank's slab and the planes beside it hold: exactly what a rebuild spread this way
// would have made, so the next steps go on as one process would.
void Engine::keep_own_slab() {
  Decomposition& d = decomposition_;
  const int rank = d.comm->rank();
  const std::int64_t planes = grid_.planes();
  auto plane_start = [&](std::int64_t z) { return grid_.first_grain_of_plane(z); };
  std::vector<std::uint64_t> per_plane(planes);
  for (std::int64_t z = 0; z < planes; ++z) per_plane[z] = plane_start(z + 1) - plane_start(z);
  d.first_plane = cut_planes(per_plane, d.comm->size());
  const std::int64_t lo = d.first_of(rank), hi = d.end_of(rank);
  const std::int64_t first = lo < hi ? std::max<std::int64_t>(lo - 1, 0) : lo;
  const std::int64_t end = lo < hi ? std::min(hi + 1, planes) : lo;
  const std::uint32_t g0 = plane_start(first), g1 = lo < hi ? plane_start(end) : g0;

  std::vector<std::uint32_t> kept(g1 - g0);
  std::iota(kept.begin(), kept.end(), g0);
  for (std::uint32_t k : large_particle_indices()) kept.push_back(k);
  p_ = p_.subset(kept);
  std::vector<GrainActivity::Flag> awake(activity_.awake.begin() + g0,
                                         activity_.awake.begin() + g1);
  activity_.reset(g1 - g0);
  activity_.awake = std::move(awake);
  bounds_.position_at_build.assign(bounds_.position_at_build.begin() + g0,
                                   bounds_.position_at_build.begin() + g1);
  GrainPairList own;
  own.row_start.push_back(0);
  const bool rolling = pairs_.keeps_rolling();
  for (std::uint32_t i = g0; i < g1; ++i) {
    for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
      if (pairs_.partner[q] >= g1) continue;  // beyond the planes held here (a ghost's row)
      own.partner.push_back(pairs_.partner[q] - g0);
      own.shear.push_back(pairs_.shear[q]);
      if (rolling) own.rolling.push_back(pairs_.rolling[q]);
      own.force.push_back(pairs_.force[q]);
      own.overlap.push_back(pairs_.overlap[q]);
    }
    own.row_start.push_back(static_cast<std::uint32_t>(own.partner.size()));
  }
  own.owner.resize(own.partner.size());
  own.set_owners(0, g1 - g0);
  pairs_ = std::move(own);
  spare_pairs_ = GrainPairList{};
  for (ContactList& list : wall_lists_) keep_entries(list, g0, g1, g0);
  // A large particle's list holds the grains this rank owns.
  const std::uint32_t owned_first = lo < hi ? plane_start(lo) : g0;
  const std::uint32_t owned_end = lo < hi ? plane_start(hi) : g0;
  for (std::size_t q = 0; q < large_lists_.size(); ++q) {
    keep_entries(large_lists_[q], owned_first, owned_end, g0);
    large_lists_[q].owner = (g1 - g0) + static_cast<std::uint32_t>(q);
  }
  grid_ = grid_.planes_between(first, end);
  grain_count_ = g1 - g0;
  find_owned_and_neighbors();
  blocks_.split(pairs_, grain_count_);
  layout_.clear();  // its transposed list was the whole list's
  lay_out_activity();
  balance_threads();
}

void Engine::migrate_grains() {
  Decomposition& d = decomposition_;
  const parallel::Communicator& comm = *d.comm;
  const int ranks = comm.size();

  // The grid over all grains: the box and the count one process would bin.
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::uint32_t k = d.owned_begin; k < d.owned_end; ++k)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p_.position[k][a]);
      hi[a] = std::max(hi[a], p_.position[k][a]);
    }
  std::uint64_t total = d.owned_end - d.owned_begin;
  d.timed([&] {
    comm.min(lo);
    comm.max(hi);
    total = comm.sum(total);
  });
  grid_.shape(Vec3(lo[0], lo[1], lo[2]), Vec3(hi[0], hi[1], hi[2]), total, largest_grain_radius_,
              settings_.skin);

  // The slabs share the work measured since the last rebuild: the time each owned grain's
  // force block took, in nanoseconds, summed by plane over the ranks (an integer sum: every
  // rank cuts alike). An impact's work sits around the projectile, and slabs of equal grains
  // left the ranks whose slab it crossed a fifth more to do. Before anything is measured (the
  // first steps, a loaded checkpoint's), the grains. Where the cuts fall changes no bit.
  const std::int64_t planes = grid_.planes();
  const std::vector<double> seconds = blocks_.grain_seconds(grain_count_);
  std::vector<std::int64_t> plane(grain_count_);
  std::vector<std::uint64_t> per_plane(2 * planes, 0);  // grains, then nanoseconds
  for (std::uint32_t k = d.owned_begin; k < d.owned_end; ++k) {
    plane[k] = grid_.plane_of(p_.position[k]);
    ++per_plane[plane[k]];
    per_plane[planes + plane[k]] += static_cast<std::uint64_t>(std::llround(1e9 * seconds[k]));
  }
  d.timed([&] { comm.sum(per_plane); });
  const std::vector<std::uint64_t> grains(per_plane.begin(), per_plane.begin() + planes),
      nanoseconds(per_plane.begin() + planes, per_plane.end());
  const bool measured =
      std::any_of(nanoseconds.begin(), nanoseconds.end(), [](std::uint64_t ns) { return ns > 0; });
  d.first_plane = cut_planes(measured ? nanoseconds : grains, ranks);

  // Each owned grain goes to the rank that owns its plane and, as a ghost, to the ranks whose
  // slabs its plane borders, with the contacts of its pair row and its walls. Those that stay
  // here (owned or as ghosts: most of them) are not packed but copied in place below.
  const int me = comm.rank();
  const bool rolling = pairs_.keeps_rolling();
  std::vector<std::string> outgoing(ranks);
  std::vector<PairRecord> pair_records;
  std::vector<WallRecord> wall_records, large_records;
  std::vector<const ContactList*> walls_before, large_before;
  for (const ContactList& list : wall_lists_) walls_before.push_back(&list);
  for (const LargeList& list : large_lists_) large_before.push_back(&list);
  // The contacts of grain k's pair row, its walls and its large particles; the grains are
  // taken in increasing order (twice: those sent, then those kept).
  ListRecords walls_of(walls_before), large_of(large_before);
  auto take_records = [&](std::uint32_t k) {
    pair_records.clear();
    for (std::uint32_t q = pairs_.row_start[k]; q < pairs_.row_start[k + 1]; ++q)
      if (pairs_.overlap[q] != 0)
        pair_records.push_back({d.global_index[pairs_.partner[q]], pairs_.shear[q],
                                rolling ? pairs_.rolling[q] : Vec3::Zero(), pairs_.force[q],
                                pairs_.overlap[q]});
    walls_of.of(k, wall_records);
    large_of.of(k, large_records);
  };
  auto pack = [&](std::string& bytes, std::uint32_t k) {
    ByteWriter w(bytes);
    w.value<std::uint64_t>(d.global_offset + (k - d.owned_begin));
    write_grain(w, p_, k);
    w.value(activity_.awake[k]);
    w.vector(pair_records);
    w.vector(wall_records);
    w.vector(large_records);
  };
  // What arrives, in the global order: each grain's state, its old global index and awake
  // flag, and its records.
  ParticleStore arrived;
  std::vector<std::uint64_t> global;
  std::vector<GrainActivity::Flag> awake;
  HeldRecords in;
  std::vector<std::uint32_t> kept;  // the owned grains that stay here, in order
  for (std::uint32_t k = d.owned_begin; k < d.owned_end; ++k) {
    const int owner = d.owner_of(plane[k]);
    std::array<int, 3> to{owner, -1, -1};
    if (plane[k] > 0 && d.owner_of(plane[k] - 1) != owner) to[1] = d.owner_of(plane[k] - 1);
    if (plane[k] + 1 < planes && d.owner_of(plane[k] + 1) != owner)
      to[2] = d.owner_of(plane[k] + 1);
    bool taken = false;
    for (int r : to) {
      if (r == me) kept.push_back(k);
      if (r < 0 || r == me) continue;
      if (!taken) take_records(k);
      taken = true;
      pack(outgoing[r], k);
    }
  }
  for (int r = 0; r < ranks; ++r)
    if (!outgoing[r].empty()) {
      d.traffic.bytes_sent += outgoing[r].size();
      ++d.traffic.messages_sent;
    }
  std::vector<std::string> incoming;
  d.timed([&] { incoming = comm.exchange(outgoing); });
  outgoing.clear();

  // In rank order: every rank's grains come in the order they had, so what arrives is in the
  // global order, as one process holds it.
  for (int r = 0; r < ranks; ++r) {
    if (r == me) {
      arrived.append(p_, kept);
      walls_of.rewind();
      large_of.rewind();
      for (std::uint32_t k : kept) {
        take_records(k);
        in.add(pair_records, wall_records, large_records,
               static_cast<std::uint32_t>(global.size()));
        global.push_back(d.global_offset + (k - d.owned_begin));
        awake.push_back(activity_.awake[k]);
      }
      continue;
    }
    ByteReader reader(incoming[r], kSubject);
    while (!reader.at_end()) {
      const auto index = static_cast<std::uint32_t>(global.size());
      global.push_back(reader.value<std::uint64_t>());
      read_grain(reader, arrived);
      awake.push_back(reader.value<GrainActivity::Flag>());
      const std::vector<PairRecord> pairs = reader.vector<PairRecord>(1 << 20);
      const std::vector<WallRecord> walls = reader.vector<WallRecord>(1 << 20);
      in.add(pairs, walls, reader.vector<WallRecord>(1 << 20), index);
    }
  }
  const auto n = static_cast<std::uint32_t>(global.size());
  // Each rank sends its grains in their order, and they are read rank by rank.
  if (!std::is_sorted(global.begin(), global.end()))
    throw std::logic_error("migrate_grains: the grains did not arrive in the global order");
  arrived.append(p_, large_particle_indices());  // the large particles stay
  p_ = std::move(arrived);
  grain_count_ = n;
  for (std::size_t q = 0; q < large_lists_.size(); ++q)
    large_lists_[q].owner = static_cast<std::uint32_t>(n + q);
  activity_.reset(n);
  activity_.awake = std::move(awake);

  // The contact history as the old lists the rebuild carries it from (indices: the order now).
  // A record names its partner by the old global index, which `global` holds in order.
  GrainPairList old;
  for (std::size_t q = 0; q < in.pairs.size(); ++q) {
    const PairRecord& record = in.pairs[q];
    const auto partner = std::lower_bound(global.begin(), global.end(), record.partner);
    if (partner == global.end() || *partner != record.partner)
      continue;  // not held here: no pair here can need it
    old.owner.push_back(in.pair_holder[q]);
    old.partner.push_back(static_cast<std::uint32_t>(partner - global.begin()));
    old.shear.push_back(record.shear);
    if (rolling) old.rolling.push_back(record.rolling);
    old.force.push_back(record.force);
    old.overlap.push_back(record.overlap);
  }
  pairs_ = std::move(old);  // the rebuild's old list (it swaps it out before building)
  std::vector<ContactList*> walls_now, large_now;
  for (ContactList& list : wall_lists_) walls_now.push_back(&list);
  for (LargeList& list : large_lists_) large_now.push_back(&list);
  lists_from_records(walls_now, in.walls, in.wall_holder);
  lists_from_records(large_now, in.large, in.large_holder);

  // The grid holds this rank's slab and the plane on either side.
  const std::int64_t first = d.first_of(comm.rank()), end = d.end_of(comm.rank());
  if (first < end)
    grid_.keep_planes(std::max<std::int64_t>(first - 1, 0), std::min(end + 1, planes));
  else
    grid_.keep_planes(first, first);  // an empty slab holds nothing
}

void Engine::find_owned_and_neighbors() {
  Decomposition& d = decomposition_;
  const parallel::Communicator& comm = *d.comm;
  const std::int64_t first = d.first_of(comm.rank()), end = d.end_of(comm.rank());
  // The planes as the last rebuild binned the grains.
  auto plane_start = [&](std::int64_t z) { return grid_.first_grain_of_plane(z); };
  d.owned_begin = first < end ? plane_start(first) : 0;
  d.owned_end = first < end ? plane_start(end) : 0;
  d.global_offset = comm.exclusive_sum(d.owned_end - d.owned_begin);
  d.global_index.assign(grain_count_, 0);
  frozen_grains_ = 0;
  for (std::uint32_t k = d.owned_begin; k < d.owned_end; ++k) {
    d.global_index[k] = d.global_offset + (k - d.owned_begin);
    frozen_grains_ += activity_.frozen(k);
  }
  d.neighbors.clear();
  if (first < end && first > 0) {
    Decomposition::Neighbor below;
    below.rank = d.owner_of(first - 1);
    below.send_begin = d.owned_begin;
    below.send_end = plane_start(first + 1);
    below.receive_begin = 0;
    below.receive_end = d.owned_begin;
    d.neighbors.push_back(below);
  }
  if (first < end && end < grid_.planes()) {
    Decomposition::Neighbor above;
    above.rank = d.owner_of(end);
    above.send_begin = plane_start(end - 1);
    above.send_end = d.owned_end;
    above.receive_begin = d.owned_end;
    above.receive_end = grain_count_;
    d.neighbors.push_back(above);
  }
  // Each neighbor's ghosts here in its order (by cell, then the order before), with their
  // global indices: the ids check the order once per rebuild.
  std::vector<int> peers;
  std::vector<std::vector<double>> sent, received;
  for (const Decomposition::Neighbor& nb : d.neighbors) {
    peers.push_back(nb.rank);
    std::vector<double>& out = sent.emplace_back(2 * (nb.send_end - nb.send_begin));
    for (std::uint32_t k = nb.send_begin; k < nb.send_end; ++k) {
      std::memcpy(&out[2 * (k - nb.send_begin)], &p_.id[k], sizeof(double));
      std::memcpy(&out[2 * (k - nb.send_begin) + 1], &d.global_index[k], sizeof(double));
    }
    received.emplace_back(2 * (nb.receive_end - nb.receive_begin));
  }
  std::vector<std::span<const double>> send_views(sent.begin(), sent.end());
  std::vector<std::span<double>> receive_views(received.begin(), received.end());
  d.timed([&] { comm.swap_with(peers, send_views, receive_views); });
  for (std::size_t i = 0; i < d.neighbors.size(); ++i) {
    const Decomposition::Neighbor& nb = d.neighbors[i];
    for (std::uint32_t k = nb.receive_begin; k < nb.receive_end; ++k) {
      std::int64_t id;
      std::memcpy(&id, &received[i][2 * (k - nb.receive_begin)], sizeof id);
      if (id != p_.id[k])
        throw std::logic_error("the ghosts of rank " + std::to_string(nb.rank) +
                               " are not in its order");
      std::memcpy(&d.global_index[k], &received[i][2 * (k - nb.receive_begin) + 1],
                  sizeof(std::uint64_t));
    }
  }
}

// Positions, velocities and spins of the owned grains beside each neighbor, into its ghosts:
// nine doubles a grain.
void Engine::update_ghosts() {
  Decomposition& d = decomposition_;
  constexpr std::size_t kDoubles = 9;
  std::vector<int> peers;
  std::vector<std::span<const double>> send_views;
  std::vector<std::span<double>> receive_views;
  for (Decomposition::Neighbor& nb : d.neighbors) {
    peers.push_back(nb.rank);
    nb.sent.resize(kDoubles * (nb.send_end - nb.send_begin));
    double* out = nb.sent.data();
    for (std::uint32_t k = nb.send_begin; k < nb.send_end; ++k)
      for (const Vec3* v : {&p_.position[k], &p_.velocity[k], &p_.angular_velocity[k]}) {
        *out++ = v->x();
        *out++ = v->y();
        *out++ = v->z();
      }
    nb.received.resize(kDoubles * (nb.receive_end - nb.receive_begin));
    send_views.emplace_back(nb.sent);
    receive_views.emplace_back(nb.received);
    d.traffic.bytes_sent += nb.sent.size() * sizeof(double);
    ++d.traffic.messages_sent;
  }
  d.timed([&] { d.comm->swap_with(peers, send_views, receive_views); });
  for (const Decomposition::Neighbor& nb : d.neighbors) {
    const double* in = nb.received.data();
    for (std::uint32_t k = nb.receive_begin; k < nb.receive_end; ++k) {
      for (Vec3* v : {&p_.position[k], &p_.velocity[k], &p_.angular_velocity[k]}) {
        *v = Vec3(in[0], in[1], in[2]);
        in += 3;
      }
      activity_.touched[k] = 0;  // a ghost is never closed here
    }
  }
}

void Engine::reduce_drift_bounds(bool with_acceleration) {
  std::array<double, 4> bounds{bounds_.grain_drift, bounds_.drift, bounds_.speed,
                               bounds_.acceleration};
  decomposition_.timed([&] {
    decomposition_.comm->max(std::span<double>(bounds).first(with_acceleration ? 4 : 3));
  });
  bounds_.grain_drift = bounds[0];
  bounds_.drift = bounds[1];
  bounds_.speed = bounds[2];
  bounds_.acceleration = bounds[3];
}

void Engine::reduce_acceleration_bound() {
  decomposition_.timed(
      [&] { bounds_.acceleration = decomposition_.comm->max(bounds_.acceleration); });
}

std::pair<std::uint32_t, std::uint32_t> Engine::unsent_grains() const {
  const Decomposition& d = decomposition_;
  std::uint32_t begin = d.owned_begin, end = d.owned_end;
  for (const Decomposition::Neighbor& nb : d.neighbors) {
    if (nb.send_begin <= begin) begin = std::max(begin, nb.send_end);
    if (nb.send_end >= end) end = std::min(end, nb.send_begin);
  }
  return begin < end ? std::pair{begin, end} : std::pair{d.owned_end, d.owned_end};
}

namespace {

// One halo of flags: `from` the grains [begin, end) of each neighbor's one range here, `into`
// its other range, which the neighbor's matching range fills (to the ghosts: send → receive; to
// the owners: receive → send).
template <class T, class Combine>
void swap_flags(Decomposition& d, std::span<T> values, bool to_ghosts, Combine combine) {
  std::vector<int> peers;
  std::vector<std::vector<double>> out, in;
  for (const Decomposition::Neighbor& nb : d.neighbors) {
    const std::uint32_t from = to_ghosts ? nb.send_begin : nb.receive_begin;
    const std::uint32_t from_end = to_ghosts ? nb.send_end : nb.receive_end;
    const std::uint32_t into = to_ghosts ? nb.receive_begin : nb.send_begin;
    const std::uint32_t into_end = to_ghosts ? nb.receive_end : nb.send_end;
    peers.push_back(nb.rank);
    out.emplace_back(values.begin() + from, values.begin() + from_end);
    in.emplace_back(into_end - into);
    d.traffic.bytes_sent += out.back().size() * sizeof(double);
    ++d.traffic.messages_sent;
  }
  std::vector<std::span<const double>> send_views(out.begin(), out.end());
  std::vector<std::span<double>> receive_views(in.begin(), in.end());
  d.timed([&] { d.comm->swap_with(peers, send_views, receive_views); });
  for (std::size_t i = 0; i < d.neighbors.size(); ++i) {
    const Decomposition::Neighbor& nb = d.neighbors[i];
    const std::uint32_t into = to_ghosts ? nb.receive_begin : nb.send_begin;
    for (std::size_t k = 0; k < in[i].size(); ++k)
      values[into + k] = combine(values[into + k], static_cast<T>(in[i][k]));
  }
}

}  // namespace

void copy_to_ghosts(Decomposition& d, std::span<std::uint8_t> values) {
  swap_flags(d, values, true, [](std::uint8_t, std::uint8_t owner) { return owner; });
}
void copy_to_ghosts(Decomposition& d, std::span<std::uint16_t> values) {
  swap_flags(d, values, true, [](std::uint16_t, std::uint16_t owner) { return owner; });
}
void or_into_owners(Decomposition& d, std::span<std::uint8_t> values) {
  swap_flags(d, values, false, [](std::uint8_t mine, std::uint8_t ghost) {
    return static_cast<std::uint8_t>(mine | ghost);
  });
}

ParticleStore Engine::gather_particles() const {
  if (!distributed()) return p_;
  std::string mine;
  ByteWriter w(mine);
  for (std::uint32_t k = decomposition_.owned_begin; k < decomposition_.owned_end; ++k)
    write_grain(w, p_, k);
  const std::vector<std::string> parts = decomposition_.comm->gather(mine);
  ParticleStore all;
  if (!decomposition_.comm->root()) return all;
  for (const std::string& part : parts) {
    ByteReader r(part, kSubject);
    while (!r.at_end()) read_grain(r, all);
  }
  all.append(p_.subset(large_particle_indices()));
  return all;
}

std::optional<Engine> Engine::assembled() const {
  if (!distributed()) throw std::logic_error("assembled() of an engine on one process");
  const Decomposition& d = decomposition_;
  if (!d.split()) {  // not stepped since it was spread: no lists yet, the grains in pieces
    std::string mine;
    ByteWriter w(mine);
    for (std::uint32_t k = d.owned_begin; k < d.owned_end; ++k) w.value(activity_.awake[k]);
    const std::vector<std::string> parts = d.comm->gather(mine);
    ParticleStore all = gather_particles();
    if (!d.comm->root()) return std::nullopt;
    Engine whole = *this;
    whole.decomposition_ = Decomposition{};
    whole.grain_count_ = static_cast<std::uint32_t>(all.size() - large_lists_.size());
    whole.p_ = std::move(all);
    whole.activity_.reset(whole.grain_count_);
    whole.activity_.awake.clear();
    for (const std::string& part : parts) {
      ByteReader r(part, kSubject);
      while (!r.at_end()) whole.activity_.awake.push_back(r.value<GrainActivity::Flag>());
    }
    whole.frozen_grains_ = whole.activity_.frozen_count();
    whole.pairs_ = GrainPairList{};
    whole.pairs_.row_start.assign(whole.grain_count_ + 1, 0);
    for (std::size_t q = 0; q < large_lists_.size(); ++q)
      whole.large_lists_[q].owner = whole.grain_count_ + static_cast<std::uint32_t>(q);
    return whole;
  }
  const bool rolling = settings_.rolling == RollingModel::epsd;
  std::string mine;
  ByteWriter w(mine);
  w.value<std::uint64_t>(d.owned_end - d.owned_begin);
  for (std::uint32_t k = d.owned_begin; k < d.owned_end; ++k) {
    write_grain(w, p_, k);
    w.value(bounds_.position_at_build[k]);
    w.value(activity_.awake[k]);
    w.value<std::uint32_t>(pairs_.row_start[k + 1] - pairs_.row_start[k]);
    for (std::uint32_t q = pairs_.row_start[k]; q < pairs_.row_start[k + 1]; ++q) {
      w.value(d.global_index[pairs_.partner[q]]);
      w.value(pairs_.shear[q]);
      if (rolling) w.value(pairs_.rolling[q]);
      w.value(pairs_.force[q]);
      w.value(pairs_.overlap[q]);
    }
  }
  const int rank = d.comm->rank();
  w.vector(d.first_of(rank) < d.end_of(rank)
               ? grid_.grains_per_cell(d.first_of(rank), d.end_of(rank))
               : std::vector<std::uint32_t>{});
  for (const ContactList& list : wall_lists_) write_owned_entries(w, list, d);
  for (const LargeList& list : large_lists_) write_owned_entries(w, list, d);
  const std::vector<std::string> parts = d.comm->gather(mine);
  if (!d.comm->root()) return std::nullopt;

  Engine whole;
  whole.settings_ = settings_;
  whole.walls_ = walls_;
  whole.materials_ = materials_;
  whole.time_ = time_;
  whole.steps_ = steps_;
  whole.initialized_ = initialized_;
  whole.smallest_radius_ = smallest_radius_;
  whole.largest_grain_radius_ = largest_grain_radius_;
  whole.grain_material_ = grain_material_;
  whole.drift_in_pair_pass_allowed_ = drift_in_pair_pass_allowed_;
  whole.bounds_ = DriftBounds{};
  whole.bounds_.grain_drift = bounds_.grain_drift;
  whole.bounds_.drift = bounds_.drift;
  whole.bounds_.speed = bounds_.speed;
  whole.bounds_.acceleration = bounds_.acceleration;  // a maximum over the ranks already
  whole.classified_at_ = classified_at_;
  whole.classified_ = classified_;
  whole.classifications_ = classifications_;
  whole.wake_rounds_ = wake_rounds_;
  whole.large_extra_history_ = large_extra_history_;
  whole.stats_ = stats_;
  GrainPairList& pairs = whole.pairs_;
  pairs.row_start.push_back(0);
  std::vector<std::uint32_t> cells;
  whole.wall_lists_.resize(walls_.size());
  whole.large_lists_.resize(large_lists_.size());
  for (std::size_t q = 0; q < large_lists_.size(); ++q) {
    whole.large_lists_[q].built_at = large_lists_[q].built_at;
    whole.large_lists_[q].grain_drift_at_build = large_lists_[q].grain_drift_at_build;
  }
  for (const std::string& part : parts) {
    ByteReader r(part, kSubject);
    const auto owned = r.value<std::uint64_t>();
    for (std::uint64_t g = 0; g < owned; ++g) {
      read_grain(r, whole.p_);
      whole.bounds_.position_at_build.push_back(r.value<Vec3>());
      whole.activity_.awake.push_back(r.value<GrainActivity::Flag>());
      const auto row = r.value<std::uint32_t>();
      for (std::uint32_t q = 0; q < row; ++q) {
        pairs.partner.push_back(static_cast<std::uint32_t>(r.value<std::uint64_t>()));
        pairs.shear.push_back(r.value<Vec3>());
        if (rolling) pairs.rolling.push_back(r.value<Vec3>());
        pairs.force.push_back(r.value<Vec3>());
        pairs.overlap.push_back(r.value<double>());
      }
      pairs.row_start.push_back(static_cast<std::uint32_t>(pairs.partner.size()));
    }
    const std::vector<std::uint32_t> slab_cells = r.vector<std::uint32_t>(std::uint64_t{1} << 34);
    cells.insert(cells.end(), slab_cells.begin(), slab_cells.end());
    for (ContactList& list : whole.wall_lists_) read_entries(r, list);
    for (LargeList& list : whole.large_lists_) read_entries(r, list);
  }
  whole.grain_count_ = static_cast<std::uint32_t>(whole.p_.size());
  for (std::size_t q = 0; q < whole.large_lists_.size(); ++q)
    whole.large_lists_[q].owner = whole.grain_count_ + static_cast<std::uint32_t>(q);
  whole.p_.append(p_.subset(large_particle_indices()));
  pairs.owner.resize(pairs.partner.size());
  pairs.set_owners(0, whole.grain_count_);
  whole.stats_.pairs = pairs.size();
  whole.grid_ = grid_.whole(cells);
  whole.activity_.touched.assign(whole.grain_count_, 0);
  whole.frozen_grains_ = whole.activity_.frozen_count();
  whole.blocks_.split(whole.pairs_, whole.grain_count_);
  whole.lay_out_activity();
  whole.balance_threads();
  return whole;
}

}  // namespace gdrag::dem
