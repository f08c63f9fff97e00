#pragma once
// One exception type for everything a user can get wrong (a file, a key, a value): its message
// says where and what was expected. The CLI prints it and exits non-zero; anything else that
// escapes is a bug in gdrag.
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace gdrag {

class UserError : public std::runtime_error {
 public:
  explicit UserError(const std::string& message) : std::runtime_error(message) {}
};

template <class... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw UserError(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace gdrag
