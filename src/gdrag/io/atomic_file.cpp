#include "gdrag/io/atomic_file.hpp"

#include <unistd.h>

#include "gdrag/core/error.hpp"

namespace gdrag::io {

AtomicOutputFile::AtomicOutputFile(std::filesystem::path target, bool binary)
    : target_(std::move(target)) {
  temporary_ = target_;
  temporary_ += fmt::format(".tmp{}", ::getpid());
  auto mode = std::ios::out | std::ios::trunc;
  if (binary) mode |= std::ios::binary;
  stream_.open(temporary_, mode);
  if (!stream_) fail("cannot write '{}': the folder is missing or not writable", target_.string());
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    stream_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void AtomicOutputFile::commit() {
  stream_.flush();
  const bool ok = static_cast<bool>(stream_);
  stream_.close();
  if (!ok) fail("writing '{}' failed (disk full?)", target_.string());
  std::error_code error;
  std::filesystem::rename(temporary_, target_, error);
  if (error)
    fail("cannot move the finished '{}' into place: {}", target_.string(), error.message());
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write, bool binary) {
  AtomicOutputFile file(target, binary);
  write(file.stream());
  file.commit();
}

void ensure_directory(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    fail("cannot create the output folder '{}': {}", dir.string(),
         error ? error.message() : "a file of that name is in the way");
}

std::string relative_to(const std::filesystem::path& path, const std::filesystem::path& base) {
  std::error_code error;
  const auto from = std::filesystem::weakly_canonical(std::filesystem::absolute(base), error);
  const auto to = std::filesystem::weakly_canonical(std::filesystem::absolute(path), error);
  if (error) return path.generic_string();
  const std::filesystem::path relative = to.lexically_relative(from);
  return relative.empty() ? path.generic_string() : relative.generic_string();
}

}  // namespace gdrag::io
