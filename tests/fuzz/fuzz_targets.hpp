#pragma once
// The entry points of the fuzz targets: each feeds one input to a reader of outside data, the
// way the CLI does. A UserError (a clear message about bad input) is the expected answer to a
// damaged input; anything else escaping, or a crash, is a finding. The libFuzzer mains
// (fuzz_main.cpp, the `fuzz` preset) and the default suite's regression test (every committed
// seed and every input that once crashed, regressions_test.cpp) call the same functions.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace gdrag::fuzz {

using Target = int (*)(const std::uint8_t* data, std::size_t size);

int config(const std::uint8_t* data, std::size_t size);      // TOML, run's validation
int trajectory(const std::uint8_t* data, std::size_t size);  // CSV [NUL sidecar JSON]
int metawear(const std::uint8_t* data, std::size_t size);    // one sensor file and its clock
int packing(const std::uint8_t* data, std::size_t size);     // packing CSV
int snapshot(const std::uint8_t* data, std::size_t size);    // first byte: 'v' .vtp, else CSV
int checkpoint(const std::uint8_t* data, std::size_t size);  // .gdck

// The target of a name ("config", …), or nullptr.
Target target_named(std::string_view name);

}  // namespace gdrag::fuzz
