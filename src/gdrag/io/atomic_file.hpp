#pragma once
// Output files appear whole or not at all: data goes to a temporary file beside the target,
// which is renamed over it once complete. A crash or an error midway leaves the old file intact.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace gdrag::io {

class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::filesystem::path target, bool binary = false);
  ~AtomicOutputFile();  // removes the temporary file unless commit() was called
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Flushes, checks for write errors and renames the temporary file to the target.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

// Writes a whole file atomically through `write`.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write, bool binary = false);

// Creates `dir` (and parents) or fails with a message naming it.
void ensure_directory(const std::filesystem::path& dir);

// `path` as seen from the folder `base` ("../beds/b/relaxed.gdck"), so that an output names its
// inputs without the absolute paths of the machine it was made on; `path` as given when the two
// share no root.
std::string relative_to(const std::filesystem::path& path, const std::filesystem::path& base);

}  // namespace gdrag::io
