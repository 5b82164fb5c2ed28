#pragma once
// What the fuzz targets share: an invariant check that ends the run with a message (libFuzzer saves the input
// that broke it), and the check that a refusal says where it happened.
#include <cstdio>
#include <cstdlib>
#include <string_view>

#define ISMC_FUZZ_CHECK(cond, ...)                                                  \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "invariant broken at %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                            \
      std::fprintf(stderr, "\n");                                                   \
      std::abort();                                                                 \
    }                                                                               \
  } while (false)

namespace ismc::fuzz {

/// A refusal names where: it starts with one of the sources the target gave the reader.
inline bool starts_with(std::string_view text, std::string_view prefix) noexcept {
  return text.substr(0, prefix.size()) == prefix;
}

}  // namespace ismc::fuzz
