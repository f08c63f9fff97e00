#include "gdrag/campaign/campaign_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"

extern char** environ;

namespace gdrag::campaign {
namespace {

// What the log says went wrong: its last line that mentions an error, else its first line
// (a usage message ends in "Run with --help", which says nothing).
std::string reason_in(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, first, error;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (first.empty()) first = line;
    if (line.find("error") != std::string::npos) error = line;
  }
  return error.empty() ? first : error;
}

// posix_spawn's file actions, released however the spawn ends.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_{};
};

}  // namespace

SubprocessRunner::SubprocessRunner(std::filesystem::path executable, int ranks)
    : executable_(std::move(executable)), ranks_(ranks) {
  if (ranks < 1) fail("campaign: --ranks must be at least 1 (got {})", ranks);
}

void SubprocessRunner::prepare_bed(const BedJob& bed) {
  const std::vector<std::string> arguments = prepare_arguments(bed);
  // A resumed preparation's log goes on after the interrupted one's.
  const bool resuming = arguments.size() > bed.arguments.size();
  execute(arguments, bed.dir / "prepare.log", "bed " + bed.name, resuming);
}

void SubprocessRunner::run_impact(const RunJob& run) {
  const std::vector<std::string> arguments = run_arguments(run);
  // A resumed run's log goes on after the interrupted one's.
  const bool resuming = arguments.size() > run.arguments.size();
  execute(arguments, run.dir / "run.log", "run " + run.label, resuming);
}

void SubprocessRunner::execute(const std::vector<std::string>& arguments,
                               const std::filesystem::path& log, const std::string& what,
                               bool append) const {
  io::ensure_directory(log.parent_path());
  std::vector<std::string> words;
  if (ranks_ > 1) words = {"mpiexec", "-n", std::to_string(ranks_)};
  words.push_back(executable_.string());
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);

  FileActions actions;
  const std::string log_name = log.string();
  posix_spawn_file_actions_addopen(actions.get(), STDOUT_FILENO, log_name.c_str(),
                                   O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(actions.get(), STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  // posix_spawnp looks mpiexec up on the PATH; the executable's path is whole.
  const int spawned =
      posix_spawnp(&pid, words[0].c_str(), actions.get(), nullptr, argv.data(), environ);
  if (spawned != 0)
    fail("{}: cannot start {}: {}{}", what, words[0], std::strerror(spawned),
         ranks_ > 1 ? " (is Open MPI's mpiexec on the PATH?)" : "");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) fail("{}: lost track of process {}: {}", what, pid, std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string how = WIFEXITED(status)
                              ? fmt::format("exited with code {}", WEXITSTATUS(status))
                              : fmt::format("was killed by signal {}", WTERMSIG(status));
  const std::string reason = reason_in(log);
  fail("{}: {} {}; see {}{}", what, executable_.filename().string(), how, log_name,
       reason.empty() ? "" : " (" + reason + ")");
}

std::filesystem::path current_executable() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error)
    fail("campaign: cannot find the gdrag executable (/proc/self/exe): {}", error.message());
  return self;
}

}  // namespace gdrag::campaign
