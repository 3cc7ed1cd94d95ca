// SplitMix64 (Steele, Lea, Flood 2014): the small, fast, well-mixed generator behind every
// seeded choice of touchtrack. Counter-based: the i-th output of the stream keyed k is
// Mix64(k + (i + 1) γ), so a stream is fully given by its key.
#pragma once

#include <cstddef>
#include <cstdint>

namespace touchtrack {

inline constexpr std::uint64_t kSplitMixGamma = 0x9E3779B97F4A7C15ULL;  // 2^64 / φ

// The SplitMix64 finaliser: a bijective 64-bit mix.
constexpr std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t key) : state_(key) {}

  std::uint64_t Next() {
    state_ += kSplitMixGamma;
    return Mix64(state_);
  }
  // Uniform in [0, n) (Lemire's multiply-shift; the bias is below 2^-32 for n < 2^32). n > 0.
  std::size_t Below(std::size_t n) {
    __extension__ using Uint128 = unsigned __int128;  // GCC/Clang; -Wpedantic wants the marker
    return static_cast<std::size_t>((static_cast<Uint128>(Next()) * n) >> 64U);
  }
  // Uniform in [0, 1), 24 bits.
  float Unit() { return static_cast<float>(Next() >> 40U) * (1.0F / 16777216.0F); }
  // Uniform in (0, 1], 53 bits: safe to take the log of.
  double OpenUnit() { return (static_cast<double>(Next() >> 11U) + 1.0) * (1.0 / 9007199254740992.0); }

 private:
  std::uint64_t state_;
};

}  // namespace touchtrack
