#pragma once
// Constants shared by the engine's source files (not part of its interface).
#include <cstddef>
#include <cstdint>

namespace gdrag::dem::detail {

// Below this many items a loop runs on one thread: a parallel region costs more than it saves.
inline constexpr std::int64_t kParallelMinimum = 2048;
// Spare entries at the end of every per-pair array: a SIMD row load may run past the last row.
inline constexpr std::size_t kPairPadding = 16;

}  // namespace gdrag::dem::detail
