#pragma once
/// \file
/// Helpers of the libFuzzer targets (test/fuzz, issue #15): an invariant check that reports and aborts
/// (libFuzzer then keeps the input as a crash), and the repository's source directory for the targets
/// that load the shipped configuration at start-up.
#include <cstdio>
#include <cstdlib>
#include <string>

/// Aborts with the failed condition and its location, so that libFuzzer records the input.
#define FUZZ_CHECK(cond)                                                                   \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond);    \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)

namespace perceptive::fuzz {

/// config/<name> of this checkout (PERCEPTIVE_SOURCE_DIR is set by test/fuzz/CMakeLists.txt).
inline std::string configPath(const std::string& name) {
  return std::string(PERCEPTIVE_SOURCE_DIR) + "/config/" + name;
}

}  // namespace perceptive::fuzz
