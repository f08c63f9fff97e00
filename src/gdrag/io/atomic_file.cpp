#include "gdrag/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gdrag/core/error.hpp"

namespace gdrag::io {
namespace {

// Forces the file's written data onto the disk (fsync), or fails naming it.
void sync_to_disk(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot open '{}' to sync it: {}", file.string(), std::strerror(errno));
  const int synced = ::fsync(fd);
  const int reason = errno;
  ::close(fd);
  if (synced != 0)
    fail("syncing '{}' to the disk failed: {}", file.string(), std::strerror(reason));
}

}  // namespace

void ReportingFileBuffer::note_failure(bool failed, int reason) {
  if (failed && !failed_) {
    failed_ = true;
    first_error_ = reason;
  }
}

ReportingFileBuffer::int_type ReportingFileBuffer::overflow(int_type c) {
  errno = 0;
  const int_type result = std::filebuf::overflow(c);
  note_failure(traits_type::eq_int_type(result, traits_type::eof()) &&
                   !traits_type::eq_int_type(c, traits_type::eof()),
               errno);
  return result;
}

std::streamsize ReportingFileBuffer::xsputn(const char_type* s, std::streamsize n) {
  errno = 0;
  const std::streamsize written = std::filebuf::xsputn(s, n);
  note_failure(written < n, errno);
  return written;
}

int ReportingFileBuffer::sync() {
  errno = 0;
  const int result = std::filebuf::sync();
  note_failure(result != 0, errno);
  return result;
}

void ReportingFileBuffer::open_or_fail(const std::filesystem::path& file, std::ios::openmode mode,
                                       const std::filesystem::path& shown) {
  errno = 0;
  if (open(file, mode) == nullptr)
    fail("cannot write '{}': {}", shown.string(),
         errno != 0 ? std::strerror(errno) : "the folder is missing or not writable");
}

void ReportingFileBuffer::flush_or_fail(const std::filesystem::path& shown) {
  sync();
  if (failed_)
    fail("writing '{}' failed: {}", shown.string(),
         first_error_ != 0 ? std::strerror(first_error_) : "the file system refused the data");
}

AtomicOutputFile::AtomicOutputFile(std::filesystem::path target, bool binary)
    : target_(std::move(target)) {
  temporary_ = target_;
  temporary_ += fmt::format(".tmp{}", ::getpid());
  auto mode = std::ios::out | std::ios::trunc;
  if (binary) mode |= std::ios::binary;
  buffer_.open_or_fail(temporary_, mode, target_);
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    buffer_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void AtomicOutputFile::commit() {
  buffer_.flush_or_fail(target_);
  if (buffer_.close() == nullptr) fail("writing '{}' failed when closing it", target_.string());
  sync_to_disk(temporary_);
  std::error_code error;
  std::filesystem::rename(temporary_, target_, error);
  if (error)
    fail("cannot move the finished '{}' into place: {}", target_.string(), error.message());
  committed_ = true;
}

ResumableOutputFile::ResumableOutputFile(std::filesystem::path target,
                                         std::optional<std::uintmax_t> resume_at)
    : target_(std::move(target)) {
  partial_ = target_;
  partial_ += ".partial";
  if (resume_at) {
    std::error_code error;
    const std::uintmax_t length = std::filesystem::file_size(partial_, error);
    if (error || length < *resume_at)
      fail("cannot resume '{}': {} (the checkpoint expects {} bytes of it)", partial_.string(),
           error ? error.message() : fmt::format("it holds only {} bytes", length), *resume_at);
    std::filesystem::resize_file(partial_, *resume_at, error);
    if (error) fail("cannot cut '{}' back: {}", partial_.string(), error.message());
    buffer_.open_or_fail(partial_, std::ios::out | std::ios::app | std::ios::binary, partial_);
  } else {
    buffer_.open_or_fail(partial_, std::ios::out | std::ios::trunc | std::ios::binary, partial_);
  }
}

std::uintmax_t ResumableOutputFile::sync() {
  buffer_.flush_or_fail(partial_);
  sync_to_disk(partial_);
  return std::filesystem::file_size(partial_);
}

void ResumableOutputFile::commit() {
  sync();
  buffer_.close();
  std::error_code error;
  std::filesystem::rename(partial_, target_, error);
  if (error)
    fail("cannot move the finished '{}' into place: {}", target_.string(), error.message());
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
