// gdrag from Python: the trajectory currency, MetaWear files and the IMU reconstruction, the
// drag-law fit and prediction, snapshots and coarse-grained fields, and runs, as NumPy arrays and
// dicts. Each function is the library call behind the CLI command of the same name, with
// keyword arguments named as the command's flags (`--bulk-density` → bulk_density).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gdrag/analysis/prediction.hpp"
#include "gdrag/analysis/trajectory_analysis.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/core/interrupt.hpp"
#include "gdrag/core/version.hpp"
#include "gdrag/imu/imu_pipeline.hpp"
#include "gdrag/imu/metawear_file.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/io/config_override.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/io/snapshot.hpp"
#include "gdrag/io/trajectory.hpp"
#include "gdrag/scenario/impact_run.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/run.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace py = pybind11;
using namespace gdrag;

namespace {

using Array = py::array_t<double>;
using Columns = py::dict;  // column name → 1-D array, as pandas.DataFrame(columns) takes it

// JSON ↔ Python through the json module: exact for every JSON value, and short.
py::object to_python(const io::Json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}
io::Json to_json(const py::handle& object) {
  return io::Json::parse(py::module_::import("json").attr("dumps")(object).cast<std::string>());
}

Array array_of(const std::vector<double>& values) {
  Array out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

template <class Get>
Array column(std::size_t n, Get get) {
  Array out(static_cast<py::ssize_t>(n));
  double* data = out.mutable_data();
  for (std::size_t i = 0; i < n; ++i) data[i] = get(i);
  return out;
}

void add_vector(Columns& columns, const std::array<const char*, 3>& names, std::size_t n,
                const std::function<Vec3(std::size_t)>& get) {
  for (int a = 0; a < 3; ++a)
    columns[names[a]] = column(n, [&](std::size_t i) { return get(i)[a]; });
}

Columns trajectory_columns(const io::Trajectory& t) {
  const auto& s = t.samples;
  const std::size_t n = s.size();
  Columns c;
  c["time"] = column(n, [&](std::size_t i) { return s[i].time; });
  add_vector(c, {"x", "y", "z"}, n, [&](std::size_t i) { return s[i].position; });
  if (t.fields.velocity)
    add_vector(c, {"vx", "vy", "vz"}, n, [&](std::size_t i) { return s[i].velocity; });
  if (t.fields.acceleration)
    add_vector(c, {"ax", "ay", "az"}, n, [&](std::size_t i) { return s[i].acceleration; });
  if (t.fields.force)
    add_vector(c, {"fx", "fy", "fz"}, n, [&](std::size_t i) { return s[i].force; });
  if (t.fields.angular_velocity)
    add_vector(c, {"wx", "wy", "wz"}, n, [&](std::size_t i) { return s[i].angular_velocity; });
  if (t.fields.orientation) {
    c["qw"] = column(n, [&](std::size_t i) { return s[i].orientation.w(); });
    c["qx"] = column(n, [&](std::size_t i) { return s[i].orientation.x(); });
    c["qy"] = column(n, [&](std::size_t i) { return s[i].orientation.y(); });
    c["qz"] = column(n, [&](std::size_t i) { return s[i].orientation.z(); });
  }
  return c;
}

// The columns as the CSV reader takes them: a group is whole, or (for vectors) its z alone.
io::Trajectory trajectory_from(const Columns& columns, const py::object& meta) {
  std::optional<std::size_t> rows;
  const auto values = [&](const char* name) -> std::optional<std::vector<double>> {
    if (!columns.contains(name)) return std::nullopt;
    auto v = columns[name].cast<std::vector<double>>();
    if (rows && v.size() != *rows)
      fail("column '{}' has {} values, 'time' has {}", name, v.size(), *rows);
    return v;
  };
  const auto time = values("time");
  if (!time) fail("the trajectory needs a 'time' column");
  rows = time->size();
  io::Trajectory t;
  t.samples.resize(*rows);
  for (std::size_t i = 0; i < *rows; ++i) t.samples[i].time = (*time)[i];
  const auto group = [&](const std::array<const char*, 3>& names, auto set) {
    std::array<std::optional<std::vector<double>>, 3> v{values(names[0]), values(names[1]),
                                                        values(names[2])};
    const int present = (v[0] ? 1 : 0) + (v[1] ? 1 : 0) + (v[2] ? 1 : 0);
    if (present == 0) return false;
    if (present != 3 && !(present == 1 && v[2]))
      fail("the columns {},{},{} go together (or {} alone)", names[0], names[1], names[2],
           names[2]);
    for (std::size_t i = 0; i < *rows; ++i)
      set(t.samples[i], Vec3(v[0] ? (*v[0])[i] : 0.0, v[1] ? (*v[1])[i] : 0.0, (*v[2])[i]));
    return true;
  };
  if (!group({"x", "y", "z"}, [](auto& s, const Vec3& x) { s.position = x; }))
    fail("the trajectory needs the position columns x,y,z (or z alone)");
  t.fields.velocity = group({"vx", "vy", "vz"}, [](auto& s, const Vec3& x) { s.velocity = x; });
  t.fields.acceleration =
      group({"ax", "ay", "az"}, [](auto& s, const Vec3& x) { s.acceleration = x; });
  t.fields.force = group({"fx", "fy", "fz"}, [](auto& s, const Vec3& x) { s.force = x; });
  t.fields.angular_velocity =
      group({"wx", "wy", "wz"}, [](auto& s, const Vec3& x) { s.angular_velocity = x; });
  const std::array q{values("qw"), values("qx"), values("qy"), values("qz")};
  const int quaternion = (q[0] ? 1 : 0) + (q[1] ? 1 : 0) + (q[2] ? 1 : 0) + (q[3] ? 1 : 0);
  if (quaternion != 0 && quaternion != 4) fail("the columns qw,qx,qy,qz go together");
  t.fields.orientation = quaternion == 4;
  if (t.fields.orientation)
    for (std::size_t i = 0; i < *rows; ++i)
      t.samples[i].orientation = Quat((*q[0])[i], (*q[1])[i], (*q[2])[i], (*q[3])[i]);
  if (!meta.is_none()) t.meta = io::meta_from_json(to_json(meta), "meta");
  return t;
}

io::Trajectory trajectory_argument(const py::object& trajectory) {
  if (py::isinstance<py::tuple>(trajectory)) {
    const auto pair = trajectory.cast<py::tuple>();
    if (pair.size() != 2) fail("a trajectory is a path or a (columns, meta) pair");
    return trajectory_from(pair[0].cast<Columns>(), pair[1]);
  }
  return io::read_trajectory(trajectory.cast<std::filesystem::path>());
}

py::tuple read_trajectory(const std::filesystem::path& csv) {
  const io::Trajectory t = io::read_trajectory(csv);
  return py::make_tuple(trajectory_columns(t), to_python(io::meta_to_json(t.meta)));
}

void write_trajectory(const std::filesystem::path& csv, const Columns& columns,
                      const py::object& meta) {
  io::write_trajectory(csv, trajectory_from(columns, meta));
}

Columns read_metawear(const std::filesystem::path& file, const std::string& sensor) {
  if (sensor != "accelerometer" && sensor != "gyroscope")
    fail("sensor must be \"accelerometer\" or \"gyroscope\", not \"{}\"", sensor);
  const imu::MetaWearRecord r =
      imu::read_metawear(file, sensor == "accelerometer" ? imu::SensorKind::accelerometer
                                                         : imu::SensorKind::gyroscope);
  Columns c;
  c["epoch_ms"] = array_of(r.epoch_ms);
  add_vector(c, {"x", "y", "z"}, r.values.size(), [&](std::size_t i) { return r.values[i]; });
  c["line"] = column(r.lines.size(), [&](std::size_t i) { return double(r.lines[i]); });
  return c;
}

Columns samples_columns(const imu::ImuRecord& r) {
  Columns c;
  c["time"] = array_of(r.time);
  const std::size_t n = r.time.size();
  add_vector(c, {"ax", "ay", "az"}, n, [&](std::size_t i) { return r.specific_force[i]; });
  add_vector(c, {"wx", "wy", "wz"}, n, [&](std::size_t i) { return r.angular_velocity[i]; });
  c["bridged"] = column(n, [&](std::size_t i) { return r.bridged[i] ? 1.0 : 0.0; });
  return c;
}

py::dict imu_run(const std::filesystem::path& acc, const std::filesystem::path& gyro,
                 double lab_gravity, const std::optional<std::array<double, 3>>& lever_arm,
                 std::optional<double> mass, std::optional<double> diameter,
                 std::optional<double> bulk_density, double stamp_tolerance, double fill_gaps) {
  imu::ImuRunOptions options;
  options.strapdown.lab_gravity = lab_gravity;
  if (lever_arm)
    options.strapdown.lever_arm = Vec3((*lever_arm)[0], (*lever_arm)[1], (*lever_arm)[2]);
  options.mass = mass;
  options.diameter = diameter;
  options.bulk_density = bulk_density;
  options.clock.stamp_tolerance = stamp_tolerance;
  options.clock.fill_gaps = fill_gaps;
  const imu::ImuRecord record = imu::read_imu_record(acc, gyro, options.clock);
  py::dict out;
  out["samples"] = samples_columns(record);
  out["warnings"] = record.alignment.warnings;
  const imu::ImuRun run = imu::process_imu_record(record, acc, gyro, options);
  out["phases"] = to_python(imu::to_json(run.phases));
  const io::Trajectory& t = run.reconstruction.trajectory;
  out["trajectory"] = py::make_tuple(trajectory_columns(t), to_python(io::meta_to_json(t.meta)));
  return out;
}

py::object fit(const py::object& trajectory, std::optional<double> mass,
               std::optional<double> diameter, std::optional<double> bulk_density,
               std::optional<double> gravity, std::optional<double> onset,
               std::optional<double> skip_time,
               const std::optional<std::array<double, 2>>& depth_range, std::size_t bootstrap,
               std::uint64_t seed, bool free_kappa, std::size_t bins, std::optional<double> delay) {
  analysis::AnalysisOptions o;
  o.overrides = {mass, diameter, bulk_density, gravity};
  o.onset.time = onset;
  if (skip_time) o.window.skip_time = *skip_time;
  if (depth_range) {
    if (!((*depth_range)[0] < (*depth_range)[1]))
      fail("depth_range: MIN {} must be below MAX {}", (*depth_range)[0], (*depth_range)[1]);
    o.window.depth_min = (*depth_range)[0];
    o.window.depth_max = (*depth_range)[1];
  }
  o.bootstrap = bootstrap;
  o.seed = seed;
  o.free_kappa = free_kappa;
  o.profile_bins = bins;
  if (delay) o.stress_delay = *delay;
  const bool is_path = !py::isinstance<py::tuple>(trajectory);
  const std::string source =
      is_path ? trajectory.cast<std::filesystem::path>().string() : std::string("(arrays)");
  return to_python(analysis::analysis_to_json(
      analysis::analyze_trajectory(trajectory_argument(trajectory), o, source)));
}

py::dict predict(double gravity, double bulk_density, double diameter, double mass, double v0,
                 std::optional<double> cgd, std::optional<double> k, std::optional<double> cinf,
                 std::optional<double> kappa, std::optional<double> depth,
                 std::optional<double> dt) {
  analysis::PredictionInput in;
  in.gravity = gravity;
  in.bulk_density = bulk_density;
  in.diameter = diameter;
  in.mass = mass;
  in.v0 = v0;
  in.cgd = cgd;
  in.k = k;
  in.c_inf = cinf;
  in.kappa = kappa;
  in.depth = depth;
  in.interval = dt;
  const analysis::Prediction p = analysis::predict_impact(in);
  const auto& s = p.motion.samples;
  py::dict out;
  out["cgd"] = p.cgd;
  out["cgd_law"] = p.cgd_law;
  out["gamma"] = p.gamma;
  out["kappa"] = p.kappa;
  out["stop_time"] = p.motion.stop_time;
  out["stop_depth"] = p.motion.stop_depth;
  out["terminal_speed"] = p.terminal_speed;
  out["time_to_depth"] = p.time_to_depth;
  out["time"] = column(s.size(), [&](std::size_t i) { return s[i].time; });
  out["depth"] = column(s.size(), [&](std::size_t i) { return s[i].depth; });
  out["speed"] = column(s.size(), [&](std::size_t i) { return s[i].speed; });
  out["acceleration"] = column(s.size(), [&](std::size_t i) { return s[i].acceleration; });
  return out;
}

py::dict read_snapshot(const std::filesystem::path& file, std::optional<double> density) {
  const io::Snapshot s = io::read_snapshot(file, density);
  const std::size_t n = s.positions.size();
  py::dict out;
  out["time"] = s.time;
  out["has_masses"] = s.has_masses;
  Columns particles;
  particles["id"] = column(n, [&](std::size_t i) { return double(s.ids[i]); });
  add_vector(particles, {"x", "y", "z"}, n, [&](std::size_t i) { return s.positions[i]; });
  add_vector(particles, {"vx", "vy", "vz"}, n, [&](std::size_t i) { return s.velocities[i]; });
  add_vector(particles, {"wx", "wy", "wz"}, n,
             [&](std::size_t i) { return s.angular_velocities[i]; });
  particles["radius"] = array_of(s.radii);
  particles["mass"] = array_of(s.masses);
  particles["kind"] = column(n, [&](std::size_t i) { return double(s.kinds[i]); });
  out["particles"] = particles;
  if (s.has_contacts) {
    const auto& c = s.contacts;
    Columns contacts;
    contacts["i"] = column(c.size(), [&](std::size_t k) { return double(c[k].i); });
    contacts["j"] = column(c.size(), [&](std::size_t k) { return double(c[k].j); });
    add_vector(contacts, {"px", "py", "pz"}, c.size(), [&](std::size_t k) { return c[k].point; });
    add_vector(contacts, {"fx", "fy", "fz"}, c.size(), [&](std::size_t k) { return c[k].force; });
    out["contacts"] = contacts;
  } else {
    out["contacts"] = py::none();
  }
  return out;
}

// A field CSV of `gdrag cg`: every column as an array.
Columns read_fields(const std::filesystem::path& csv) {
  const io::CsvTable table = io::CsvTable::read(csv);
  Columns c;
  for (const std::string& name : table.header()) c[name.c_str()] = array_of(table.numbers(name));
  return c;
}

py::object run(const std::filesystem::path& config, const std::filesystem::path& out, int threads,
               const std::vector<std::string>& set,
               const std::optional<std::filesystem::path>& from_, bool progress) {
  std::vector<io::ConfigOverride> overrides;
  for (const std::string& text : set) overrides.push_back(io::parse_override(text));
  const io::ConfigDocument document = io::ConfigDocument::load(config, overrides);
  py::gil_scoped_release release;            // a run takes minutes; other Python threads go on
  const ScopedInterruptHandlers interrupts;  // Ctrl-C ends the run: KeyboardInterrupt
  if (scenario::is_impact_config(document)) {
    const scenario::ImpactSpec spec = scenario::read_impact_spec(document);
    document.root().reject_unknown_keys();
    scenario::ImpactRunOptions options;
    options.out_dir = out;
    options.threads = threads;
    options.from_checkpoint = from_;
    options.progress = progress ? scenario::Progress::detect() : scenario::Progress::Mode::off;
    const io::Json summary = scenario::run_impact(spec, options).summary;
    py::gil_scoped_acquire acquire;
    return to_python(summary);
  }
  if (from_) fail("from_: '{}' is not an impact config", config.string());
  const scenario::SimulationSpec spec = scenario::read_simulation_spec(document);
  document.root().reject_unknown_keys();
  const io::Json summary = scenario::run_simulation(spec, {out, threads}).summary;
  py::gil_scoped_acquire acquire;
  return to_python(summary);
}

}  // namespace

PYBIND11_MODULE(_gdrag, m) {
  m.doc() =
      "gdrag: projectile impacts into granular media at any gravity. Trajectories and tables "
      "come as dicts of NumPy arrays (pandas.DataFrame(columns) makes a frame), results as "
      "dicts with the keys of the CLI's JSON files.";
  m.attr("__version__") = std::string(kVersion);
  py::register_exception<UserError>(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const Interrupted& interrupted) {
      PyErr_SetString(PyExc_KeyboardInterrupt, interrupted.what());
    }
  });

  m.def("read_trajectory", &read_trajectory, py::arg("path"),
        "TRAJ.csv (+ TRAJ.json) → (columns, meta): a dict of arrays named as the CSV's columns, "
        "and the sidecar as a dict.");
  m.def("write_trajectory", &write_trajectory, py::arg("path"), py::arg("columns"),
        py::arg("meta") = py::none(),
        "Writes TRAJ.csv and its sidecar TRAJ.json (atomically). `columns` needs time and x,y,z "
        "(or z alone); vx..vz, ax..az, fx..fz, wx..wz are optional.");
  m.def("read_metawear", &read_metawear, py::arg("path"), py::arg("sensor") = "accelerometer",
        "One MetaWear CSV (any MetaBase or SDK layout) → epoch_ms, x, y, z (SI: m/s² or rad/s), "
        "line.");
  m.def("imu", &imu_run, py::arg("acc"), py::arg("gyro"), py::kw_only(),
        py::arg("lab_gravity") = 9.81, py::arg("lever_arm") = py::none(),
        py::arg("mass") = py::none(), py::arg("diameter") = py::none(),
        py::arg("bulk_density") = py::none(), py::arg("stamp_tolerance") = 0.010,
        py::arg("fill_gaps") = 0.0,
        "`gdrag imu`: the two files → {samples, warnings, phases, trajectory=(columns, meta)}.");
  m.def("fit", &fit, py::arg("trajectory"), py::kw_only(), py::arg("mass") = py::none(),
        py::arg("diameter") = py::none(), py::arg("bulk_density") = py::none(),
        py::arg("gravity") = py::none(), py::arg("onset") = py::none(),
        py::arg("skip_time") = py::none(), py::arg("depth_range") = py::none(),
        py::arg("bootstrap") = 0, py::arg("seed") = 1, py::arg("free_kappa") = false,
        py::arg("bins") = 6, py::arg("delay") = py::none(),
        "`gdrag fit`: a path or a (columns, meta) pair → the dict of FIT.json.");
  m.def("predict", &predict, py::kw_only(), py::arg("gravity"), py::arg("bulk_density"),
        py::arg("diameter"), py::arg("mass"), py::arg("v0"), py::arg("cgd") = py::none(),
        py::arg("k") = py::none(), py::arg("cinf") = py::none(), py::arg("kappa") = py::none(),
        py::arg("depth") = py::none(), py::arg("dt") = py::none(),
        "`gdrag predict`: the law's constants, the stop, and time, depth, speed, acceleration.");
  m.def("read_snapshot", &read_snapshot, py::arg("path"), py::arg("density") = py::none(),
        "A .vtp snapshot or particle CSV → {time, has_masses, particles, contacts}.");
  m.def("read_fields", &read_fields, py::arg("path"),
        "A field CSV of `gdrag cg` → its columns as arrays.");
  m.def("run", &run, py::arg("config"), py::kw_only(), py::arg("out"), py::arg("threads") = 0,
        py::arg("set") = std::vector<std::string>{}, py::arg("from_") = py::none(),
        py::arg("progress") = false,
        "`gdrag run CONFIG --out OUT`: runs it and returns summary.json as a dict.");
}
