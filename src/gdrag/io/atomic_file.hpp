#pragma once
// Output files appear whole or not at all: data goes to a temporary file beside the target,
// which is synced to the disk and renamed over it once complete. A crash, a full disk or an
// error midway leaves the old file intact and no temporary file behind.
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

namespace gdrag::io {

// A file buffer that keeps the system's reason (errno) for the first write that failed: by the
// time a stream reports the failure, errno has long moved on.
class ReportingFileBuffer : public std::filebuf {
 public:
  // Opens `file` or fails, naming `shown`, with the system's reason.
  void open_or_fail(const std::filesystem::path& file, std::ios::openmode mode,
                    const std::filesystem::path& shown);
  // Flushes; fails, naming `shown`, when anything written was lost (a full disk, a file-size
  // limit), with the first failure's reason.
  void flush_or_fail(const std::filesystem::path& shown);

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char_type* s, std::streamsize n) override;
  int sync() override;

 private:
  void note_failure(bool failed, int reason);
  int first_error_ = 0;
  bool failed_ = false;
};

class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::filesystem::path target, bool binary = false);
  ~AtomicOutputFile();  // removes the temporary file unless commit() was called
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Flushes, checks for write errors, syncs and renames the temporary file to the target; fails
  // with one line naming the target and the system's reason.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  ReportingFileBuffer buffer_;
  std::ostream stream_{&buffer_};
  bool committed_ = false;
};

// An output that grows through a long run and must outlast the run being stopped: it is written
// to TARGET.partial, whose length a checkpoint records (sync()); a resumed run cuts it back to
// that length and appends; commit() renames it to TARGET when the run is complete. TARGET itself
// therefore never exists half-written.
class ResumableOutputFile {
 public:
  // Starts TARGET.partial afresh, or with `resume_at` continues the one there, cut back to that
  // many bytes (refused, naming it, when it is missing or shorter).
  explicit ResumableOutputFile(std::filesystem::path target,
                               std::optional<std::uintmax_t> resume_at = std::nullopt);
  ResumableOutputFile(const ResumableOutputFile&) = delete;
  ResumableOutputFile& operator=(const ResumableOutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Flushes what was written to the disk and returns the file's length now.
  std::uintmax_t sync();
  // Syncs, closes and renames TARGET.partial to TARGET.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path partial_;
  ReportingFileBuffer buffer_;
  std::ostream stream_{&buffer_};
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
