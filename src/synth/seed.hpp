#pragma once
// Independent random streams from one seed: each frame's generator is seeded from the dataset seed
// and the frame's coordinates, so a frame does not depend on which frames were made before it.
#include <cstdint>

namespace cbostm::synth {

// splitmix64 finaliser over the combination of a and b.
[[nodiscard]] inline std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a + 0x9e3779b97f4a7c15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace cbostm::synth
