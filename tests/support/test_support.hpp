#pragma once
// Helpers shared by all test executables: a scratch folder that cleans up after itself and a
// way to run the real `gdrag` binary (end-to-end tests go through the same path as users).
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace gdrag::test {

class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("gdrag-test-" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The fields of one line of text separated by `separator` (an empty field stays, as "").
inline std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) fields.push_back(field);
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line; its stdout and stderr together. exit_code is -1 when a signal
// ended it.
inline CommandResult run_shell(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// Runs a command under a file-size limit of `bytes` (util-linux's prlimit: exact bytes, where
// the shell's `ulimit -f` counts 512- or 1024-byte blocks depending on which shell /bin/sh is).
inline CommandResult run_with_file_size_limit(std::uintmax_t bytes, const std::string& command) {
  return run_shell("prlimit --fsize=" + std::to_string(bytes) + " " + command);
}

// Runs `gdrag ARGS` (the binary of this build) through the shell.
inline CommandResult run_gdrag(const std::string& args) {
  return run_shell(std::string(GDRAG_BINARY) + " " + args);
}

inline std::filesystem::path source_dir() {
  return GDRAG_SOURCE_DIR;
}

}  // namespace gdrag::test
