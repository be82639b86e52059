// Per-cell seeds (Sec. 4, Eq. 16): every cell owns a freshly seeded generator, so the
// noise is a pure function of position and the global offset.
#pragma once
#include <cstdint>

namespace gabor {

// Spreads the 32 bits of v to the even bits of a 64-bit word.
constexpr uint64_t spreadBits32(uint32_t v) {
  uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}

// Morton (Z-order) code of a cell with full 32 bits per axis. Signed cell indices are
// biased by 2^31 so negative cells get distinct codes.
constexpr uint64_t morton2(int32_t i, int32_t j) {
  const uint32_t u = uint32_t(i) ^ 0x80000000u;
  const uint32_t v = uint32_t(j) ^ 0x80000000u;
  return spreadBits32(u) | (spreadBits32(v) << 1);
}

// The generator state is 32 bits, so the 64-bit Morton code must be folded. The authors'
// code truncates to 16 bits per axis, which makes the noise repeat every 2^16 cells; we
// keep the low word (Morton order for nearby cells) and mix the high word into it, so
// cells 2^16 apart (or any power of two up to 2^32) get unrelated seeds.
constexpr uint32_t foldMorton(uint64_t m) {
  const uint32_t lo = uint32_t(m);
  uint32_t hi = uint32_t(m >> 32);
  hi ^= hi >> 16;
  hi *= 0x7feb352du;
  hi ^= hi >> 15;
  hi *= 0x846ca68bu;
  hi ^= hi >> 16;
  return lo ^ hi;
}

constexpr uint32_t nonperiodicSeed2(int32_t i, int32_t j, uint32_t offset) {
  const uint32_t s = foldMorton(morton2(i, j)) + offset;
  return s == 0 ? 1u : s;
}

constexpr int32_t positiveMod(int32_t v, int32_t p) {
  const int32_t m = v % p;
  return m < 0 ? m + p : m;
}

// Eq. 16: row-major enumeration of the P x P tile of cells, plus the offset.
constexpr uint32_t periodicSeed2(int32_t i, int32_t j, uint32_t period, uint32_t offset) {
  const int32_t p = int32_t(period);
  const uint32_t s = uint32_t(positiveMod(j, p)) * period + uint32_t(positiveMod(i, p)) + offset;
  return s == 0 ? 1u : s;
}

// Neighbouring cells get consecutive seeds (Morton order, Eq. 16), and a multiplicative
// LCG maps seeds s and s + 1 to states that differ by the constant a^k at every draw k:
// the impulses of adjacent cells are then correlated, which biases the variance by
// several percent (measured: +3.6 % at 16 impulses, up to 25 % with fixed counts). A
// bijective mixer (Wellons' lowbias32) applied to the seed before it starts the
// generator removes the correlation and keeps seeds distinct; never returns 0.
constexpr uint32_t scrambleSeed(uint32_t s) {
  s ^= s >> 16;
  s *= 0x7feb352du;
  s ^= s >> 15;
  s *= 0x846ca68bu;
  s ^= s >> 16;
  return s == 0 ? 1u : s;
}

}  // namespace gabor

namespace gabor {

// Spreads the low 21 bits of v to every third bit of a 64-bit word.
constexpr uint64_t spreadBits21(uint32_t v) {
  uint64_t x = v & 0x1FFFFFu;
  x = (x | (x << 32)) & 0x001F00000000FFFFull;
  x = (x | (x << 16)) & 0x001F0000FF0000FFull;
  x = (x | (x << 8)) & 0x100F00F00F00F00Full;
  x = (x | (x << 4)) & 0x10C30C30C30C30C3ull;
  x = (x | (x << 2)) & 0x1249249249249249ull;
  return x;
}

// 3D Morton code with 21 bits per axis, cells biased by 2^20: unique for |i|, |j|,
// |k| < 2^20, so 3D noise does not repeat within 2^20 cells either.
constexpr uint64_t morton3(int32_t i, int32_t j, int32_t k) {
  const uint32_t u = uint32_t(i + (1 << 20)), v = uint32_t(j + (1 << 20)), w = uint32_t(k + (1 << 20));
  return spreadBits21(u) | (spreadBits21(v) << 1) | (spreadBits21(w) << 2);
}

constexpr uint32_t nonperiodicSeed3(int32_t i, int32_t j, int32_t k, uint32_t offset) {
  const uint32_t s = foldMorton(morton3(i, j, k)) + offset;
  return s == 0 ? 1u : s;
}

// Eq. 16 in 3D: row-major enumeration of the P x P x P tile.
constexpr uint32_t periodicSeed3(int32_t i, int32_t j, int32_t k, uint32_t period, uint32_t offset) {
  const int32_t p = int32_t(period);
  const uint32_t s = (uint32_t(positiveMod(k, p)) * period + uint32_t(positiveMod(j, p))) * period +
                     uint32_t(positiveMod(i, p)) + offset;
  return s == 0 ? 1u : s;
}

}  // namespace gabor
