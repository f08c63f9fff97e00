#pragma once
// Binary layouts of saved state (engine states, checkpoints): values written as their bytes,
// vectors and strings with their length first. Plain data only (numbers, enums, Eigen's
// fixed-size vectors, structs of those: Eigen's are not trivially copyable by the letter, so no
// trait checks it); the layout is the machine's (x86-64, little-endian).
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "gdrag/core/error.hpp"

namespace gdrag {

// Appends values to a byte string.
class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  template <class T>
  void value(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vector(const std::vector<T>& v) {
    value<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void string(std::string_view s) {
    value<std::uint64_t>(s.size());
    out_.append(s);
  }

 private:
  std::string& out_;
};

// Reads what a ByteWriter wrote. Running out of bytes, or a length beyond the limit given, is a
// UserError that names `subject` ("the engine state", "run/relaxed.gdck: the checkpoint").
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string subject)
      : bytes_(bytes), subject_(std::move(subject)) {}
  template <class T>
  T value() {
    need(sizeof(T));
    T v{};
    std::memcpy(static_cast<void*>(&v), bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> vector(std::uint64_t most) {
    const auto n = value<std::uint64_t>();
    if (n > most) fail("{} is damaged (a list of {} elements)", subject_, n);
    need(n * sizeof(T));
    std::vector<T> v(n);
    if (n > 0) std::memcpy(static_cast<void*>(v.data()), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  std::string string(std::uint64_t most) {
    const auto n = value<std::uint64_t>();
    if (n > most) fail("{} is damaged (a string of {} bytes)", subject_, n);
    need(n);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  // The same without a copy: a view into the bytes being read.
  std::string_view view(std::uint64_t most) {
    const auto n = value<std::uint64_t>();
    if (n > most) fail("{} is damaged (a string of {} bytes)", subject_, n);
    need(n);
    const std::string_view s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::size_t offset() const { return at_; }
  bool at_end() const { return at_ == bytes_.size(); }
  const std::string& subject() const { return subject_; }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) fail("{} is truncated", subject_);
  }
  std::string_view bytes_;
  std::string subject_;
  std::size_t at_ = 0;
};

}  // namespace gdrag
