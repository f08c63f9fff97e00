#include "gdrag/campaign/campaign_plan.hpp"

#include <map>
#include <thread>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::campaign {

std::string toml_float(double value) {
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

std::vector<std::string> assignments(const std::vector<io::ConfigOverride>& overrides) {
  std::vector<std::string> out;
  for (const io::ConfigOverride& change : overrides) out.push_back(io::to_assignment(change));
  return out;
}

void append_sets(std::vector<std::string>& arguments, const std::vector<std::string>& sets) {
  for (const std::string& set : sets) {
    arguments.push_back("--set");
    arguments.push_back(set);
  }
}

int thread_budget(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void set_run_command(RunJob& run, const BedJob& bed, const std::string& config,
                     const std::filesystem::path& out_dir, const std::string& threads,
                     const std::vector<std::string>& sets) {
  run.arguments = {
      "run",       config, "--out", run.dir.string(), "--from", bed.checkpoint.string(),
      "--threads", threads};
  append_sets(run.arguments, sets);
  run.labels = {{"label", run.label},
                {"bed", run.bed},
                {"material", run.material},
                {"g_tilde", run.g_tilde},
                {"gravity", run.gravity},
                {"v0", run.v0},
                {"config", io::relative_to(config, out_dir)},
                {"from", io::relative_to(bed.checkpoint, out_dir)},
                {"set", sets}};
}

CampaignPlan plan_campaign(const CampaignSpec& spec, int jobs, int threads) {
  CampaignPlan plan;
  const int budget = thread_budget(threads);
  if (jobs < 1) fail("campaign: --jobs must be at least 1, found {}", jobs);
  if (jobs > budget)
    fail("campaign: {} jobs at once do not fit in a budget of {} threads (--threads)", jobs,
         budget);
  plan.jobs = jobs;
  plan.threads_per_job = budget / jobs;
  plan.out_dir = spec.out_dir;
  plan.summary_dir = spec.out_dir / "summary";
  const std::string config = spec.base_config.string();
  const std::string threads_text = std::to_string(plan.threads_per_job);

  std::map<std::string, std::string> owner;  // folder name → what it stands for, to find clashes
  const auto claim = [&](const std::string& name, const std::string& what) {
    const auto [it, fresh] = owner.emplace(name, what);
    if (!fresh)
      fail("{}: {} and {} get the same folder name '{}': make the sweep values differ more",
           spec.file.string(), it->second, what, name);
  };

  for (const BedVariant& variant : spec.beds) {
    for (const double gravity : spec.gravity) {
      const double g_tilde = gravity / spec.earth_gravity;
      BedJob bed;
      bed.name = fmt::format("{}_g{:.3g}", variant.name, g_tilde);
      claim(bed.name, fmt::format("bed '{}' at g = {} m/s²", variant.name, gravity));
      bed.bed = variant.name;
      bed.gravity = gravity;
      bed.dir = spec.out_dir / "beds" / bed.name;
      bed.checkpoint = bed.dir / "relaxed.gdck";
      std::vector<std::string> sets = assignments(spec.common_overrides);
      for (const std::string& s : assignments(variant.overrides)) sets.push_back(s);
      // The impact config takes gravity as a vector pointing down.
      sets.push_back(fmt::format("{}=[0.0, 0.0, {}]", spec.gravity_key,
                                 toml_float(gravity > 0 ? -gravity : 0.0)));
      bed.arguments = {"prepare", config, "--out", bed.dir.string(), "--threads", threads_text};
      append_sets(bed.arguments, sets);
      // Paths in bed.json and run.json are relative to the campaign's output folder, so that
      // the folders name no absolute path of the machine they were made on.
      const std::string config_from_out = io::relative_to(config, spec.out_dir);
      bed.settings = {
          {"bed", variant.name}, {"gravity", gravity}, {"config", config_from_out}, {"set", sets}};
      const std::size_t bed_index = plan.beds.size();

      for (const double v0 : spec.v0) {
        RunJob run;
        run.label = fmt::format("{}_v{:.2f}", bed.name, v0);
        claim(run.label, fmt::format("v0 = {} m/s in bed '{}'", v0, bed.name));
        run.bed_job = bed_index;
        run.bed = variant.name;
        run.material = variant.material;
        run.gravity = gravity;
        run.g_tilde = g_tilde;
        run.v0 = v0;
        run.dir = spec.out_dir / "runs" / run.label;
        std::vector<std::string> run_sets = sets;
        run_sets.push_back(spec.v0_key + "=" + toml_float(v0));
        set_run_command(run, bed, config, spec.out_dir, threads_text, run_sets);
        plan.runs.push_back(std::move(run));
      }
      plan.beds.push_back(std::move(bed));
    }
  }
  return plan;
}

bool is_prepared(const BedJob& bed) {
  return std::filesystem::is_regular_file(bed.checkpoint);
}

namespace {

bool holds_finished_run(const std::filesystem::path& dir) {
  const std::filesystem::path summary = dir / "summary.json";
  if (!std::filesystem::is_regular_file(summary) ||
      !std::filesystem::is_regular_file(dir / "trajectory.csv"))
    return false;
  try {
    return io::read_json(summary).is_object();
  } catch (const UserError&) {
    return false;  // cut short: run it again
  }
}

// A label or settings file that does not match what this campaign asks for: `remedy` says what
// to do.
[[noreturn]] void refuse_other_settings(const std::filesystem::path& file, const io::Json& found,
                                        const io::Json& expected, const char* remedy) {
  fail("{} was made with other settings than this campaign asks for (found {}, expected {}); {}",
       file.string(), found.dump(), expected.dump(), remedy);
}

}  // namespace

bool is_finished(const RunJob& run) {
  return !run.archived.empty() || holds_finished_run(run.dir);
}

void adopt_archived_runs(CampaignPlan& plan, const std::vector<std::filesystem::path>& archives) {
  for (const std::filesystem::path& archive : archives)
    if (!std::filesystem::is_directory(archive))
      fail("--archived {}: no such folder", archive.string());
  for (RunJob& run : plan.runs) {
    if (holds_finished_run(run.dir)) continue;  // the campaign's own outputs come first
    for (const std::filesystem::path& archive : archives) {
      const std::filesystem::path copy = archive / run.label;
      if (!holds_finished_run(copy)) continue;
      if (!std::filesystem::is_regular_file(copy / "run.json"))
        fail("{}: an archived run needs its run.json, to tell that it is this campaign's",
             copy.string());
      // Paths in the labels are relative to where the campaign's folder was: not compared.
      const auto placeless = [](io::Json labels) {
        labels.erase("config");
        labels.erase("from");
        return labels;
      };
      io::Json found;
      try {
        found = io::read_json(copy / "run.json");
      } catch (const UserError& error) {
        fail("{} (an archived run)", error.what());
      }
      if (placeless(found) != placeless(run.labels))
        refuse_other_settings(copy / "run.json", found, run.labels,
                              "leave it out of --archived, or remove it to redo the run");
      run.archived = copy;
      break;
    }
  }
}

namespace {

// `arguments` and --resume when `dir` holds one of the files an interrupted command left.
std::vector<std::string> resuming_when_left(std::vector<std::string> arguments,
                                            const std::filesystem::path& dir,
                                            std::initializer_list<const char*> left) {
  for (const char* name : left)
    if (std::filesystem::is_regular_file(dir / name)) {
      arguments.push_back("--resume");
      break;
    }
  return arguments;
}

}  // namespace

std::vector<std::string> run_arguments(const RunJob& run) {
  return resuming_when_left(run.arguments, run.dir, {"impact.gdck", "impact.previous.gdck"});
}

std::vector<std::string> prepare_arguments(const BedJob& bed) {
  return resuming_when_left(bed.arguments, bed.dir,
                            {"stage.gdck", "stage.previous.gdck", "prepared.gdck"});
}

void check_settings(const std::filesystem::path& file, const io::Json& expected) {
  if (!std::filesystem::exists(file)) return;
  io::Json found;
  try {
    found = io::read_json(file);
  } catch (const UserError&) {
    return;  // a damaged label file is rewritten
  }
  if (found != expected)
    refuse_other_settings(file, found, expected,
                          "remove its folder to redo it, or give the campaign another output "
                          "folder");
}

std::string command_line(const std::filesystem::path& executable,
                         const std::vector<std::string>& arguments) {
  const auto quoted = [](const std::string& word) {
    if (!word.empty() &&
        word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                               "_-.,/:=+@%") == std::string::npos)
      return word;
    std::string out = "'";
    for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  };
  std::string line = quoted(executable.string());
  for (const std::string& word : arguments) {
    line += ' ';  // two appends: `" " + quoted(word)` trips GCC 12's false -Wrestrict
    line += quoted(word);
  }
  return line;
}

}  // namespace gdrag::campaign
