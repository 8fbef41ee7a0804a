#pragma once
// Sizes computed from numbers in a file (POINTS x point size, count x stride, offset + length)
// must never wrap around: a wrapped product passes every later size check. These return nothing
// on overflow, so the caller has to say what is too large.
#include <cstdint>
#include <optional>

namespace cbostm::io {

[[nodiscard]] inline std::optional<std::uint64_t> checked_mul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}

[[nodiscard]] inline std::optional<std::uint64_t> checked_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
  return r;
}

}  // namespace cbostm::io
