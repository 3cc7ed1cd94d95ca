// Helpers of the renderer's and the sensor model's row loops: branch-free selects the
// compiler vectorises, and the function multi-versioning of those loops.
#pragma once

#include <bit>
#include <cstdint>

// The row loops are compiled twice, for the x86-64 baseline (SSE2) and for AVX2, and the
// one the CPU supports is picked when the program loads (GCC's target_clones, an ifunc):
// the binary runs on any x86-64, and both versions compute bit-identical results (the same
// IEEE operations in the same order; AVX2 brings no FMA, so nothing is contracted).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define TOUCHTRACK_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TOUCHTRACK_ROW_CLONES
#endif

namespace touchtrack::sim_detail {

// c ? a : b without a branch: GCC does not if-convert float selects whose operands may
// trap (under -ftrapping-math), so a loop with `?:` on floats would not vectorise; a select
// of bits does. Both operands are evaluated.
inline float Select(bool c, float a, float b) {
  const std::uint32_t mask = 0U - static_cast<std::uint32_t>(c);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) | (std::bit_cast<std::uint32_t>(b) & ~mask));
}
inline std::int32_t Select(bool c, std::int32_t a, std::int32_t b) {
  const std::int32_t mask = -static_cast<std::int32_t>(c);
  return (a & mask) | (b & ~mask);
}
inline std::uint32_t Select(bool c, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t mask = 0U - static_cast<std::uint32_t>(c);
  return (a & mask) | (b & ~mask);
}

}  // namespace touchtrack::sim_detail
