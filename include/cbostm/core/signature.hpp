#pragma once
// The binary occupancy signature of an area: one bit per voxel, bit x + nx*(y + ny*z).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cbostm {

class Signature {
 public:
  Signature() = default;
  explicit Signature(std::size_t bits) : bits_(bits), words_((bits + 63) / 64, 0) {}

  [[nodiscard]] std::size_t size() const { return bits_; }
  [[nodiscard]] bool test(std::size_t i) const { return (words_[i / 64] >> (i % 64)) & 1U; }
  void set(std::size_t i, bool value = true) {
    const std::uint64_t mask = std::uint64_t{1} << (i % 64);
    words_[i / 64] = value ? (words_[i / 64] | mask) : (words_[i / 64] & ~mask);
  }
  // Number of occupied voxels.
  [[nodiscard]] std::size_t count() const {
    std::size_t n = 0;
    for (auto w : words_) n += static_cast<std::size_t>(std::popcount(w));
    return n;
  }
  [[nodiscard]] const std::vector<std::uint64_t>& words() const { return words_; }
  // Cell-wise set operations with a signature of the same size (the smaller size bounds them).
  Signature& operator|=(const Signature& o) {
    for (std::size_t k = 0; k < words_.size() && k < o.words_.size(); ++k) words_[k] |= o.words_[k];
    return *this;
  }
  Signature& operator&=(const Signature& o) {
    for (std::size_t k = 0; k < words_.size(); ++k) words_[k] &= k < o.words_.size() ? o.words_[k] : 0;
    return *this;
  }
  // Clears the cells set in `o`.
  Signature& subtract(const Signature& o) {
    for (std::size_t k = 0; k < words_.size() && k < o.words_.size(); ++k) words_[k] &= ~o.words_[k];
    return *this;
  }
  friend bool operator==(const Signature&, const Signature&) = default;

 private:
  std::size_t bits_ = 0;
  std::vector<std::uint64_t> words_;  // bits past size() are always 0
};

[[nodiscard]] inline Signature operator|(Signature a, const Signature& b) { return a |= b; }
[[nodiscard]] inline Signature operator&(Signature a, const Signature& b) { return a &= b; }

// Bits on which a and b agree (1-1 and 0-0). Both must have the same size.
[[nodiscard]] inline std::size_t agreeing_bits(const Signature& a, const Signature& b) {
  std::size_t differ = 0;
  const auto& wa = a.words();
  const auto& wb = b.words();
  for (std::size_t i = 0; i < wa.size(); ++i) differ += static_cast<std::size_t>(std::popcount(wa[i] ^ wb[i]));
  return a.size() - differ;
}
// Bits occupied in both.
[[nodiscard]] inline std::size_t common_bits(const Signature& a, const Signature& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.words().size(); ++i) n += static_cast<std::size_t>(std::popcount(a.words()[i] & b.words()[i]));
  return n;
}
// Bits occupied in either.
[[nodiscard]] inline std::size_t union_bits(const Signature& a, const Signature& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.words().size(); ++i) n += static_cast<std::size_t>(std::popcount(a.words()[i] | b.words()[i]));
  return n;
}

}  // namespace cbostm
