// Deterministic sample values: everything is a hash of (pixel, sample index, seed,
// dimension), so a pixel's value depends on nothing but its own coordinates — never on
// the thread that ran it or the order of tiles. That is what makes renders bit-identical
// across thread counts, tile sizes and crops.
//
// PixelSampler stratifies each dimension over the pixel's samples: 2D dimensions on a
// jittered grid, 1D dimensions in jittered strata, each dimension with its own hashed
// permutation of the sample index (Kensler 2013's permute(), "Correlated Multi-Jittered
// Sampling"), so dimensions stay independent within a sample ("padding"). Past
// kStratifiedDimensions (the camera, the lens and the first bounces, where
// stratification pays) it falls back to a hash-seeded PCG32 stream. Full CMJ (with
// stratified 1D projections) cost ~20% of the render time for little visible gain.
#pragma once
#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace gt::render {

// SplitMix64's finaliser: a bijective 64-bit mix, so distinct (pixel, sample, seed)
// keys get unrelated PCG states.
inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// PCG32 (O'Neill 2014, pcg32_random_r): 64-bit LCG state, XSH-RR output.
class Pcg32 {
 public:
  Pcg32(uint64_t initState, uint64_t sequence) {
    inc_ = (sequence << 1u) | 1u;
    state_ = 0;
    next();
    state_ += initState;
    next();
  }
  uint32_t next() {
    uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [0,1): 24 random bits, so the float can never round up to 1.
  float uniform() { return float(next() >> 8) * (1.0f / 16777216.0f); }
  Imath::V2f uniform2() {
    float a = uniform();
    return {a, uniform()};
  }

 private:
  uint64_t state_ = 0, inc_ = 1;
};

// The stream of one pixel sample. x, y are coordinates in the FULL image (not the
// crop), so a crop renders exactly the pixels of the full image.
inline Pcg32 pixelSampleRng(int x, int y, int sampleIndex, uint32_t seed) {
  uint64_t pixel = (uint64_t(uint32_t(y)) << 32) | uint32_t(x);
  uint64_t key = mix64(pixel ^ mix64((uint64_t(seed) << 32) | uint32_t(sampleIndex)));
  return Pcg32(key, mix64(key + 0x9e3779b97f4a7c15ull));
}

// Kensler 2013, listing 3: a hashed permutation of [0, l) selected by p.
inline uint32_t permute(uint32_t i, uint32_t l, uint32_t p) {
  if (l <= 1) return 0;
  uint32_t w = l - 1;
  w |= w >> 1;
  w |= w >> 2;
  w |= w >> 4;
  w |= w >> 8;
  w |= w >> 16;
  do {
    i ^= p;
    i *= 0xe170893d;
    i ^= p >> 16;
    i ^= (i & w) >> 4;
    i ^= p >> 8;
    i *= 0x0929eb3f;
    i ^= p >> 23;
    i ^= (i & w) >> 1;
    i *= 1 | p >> 27;
    i *= 0x6935fa69;
    i ^= (i & w) >> 11;
    i *= 0x74dcb303;
    i ^= (i & w) >> 2;
    i *= 0x9e501cc3;
    i ^= (i & w) >> 2;
    i *= 0xc860a3df;
    i &= w;
    i ^= i >> 5;
  } while (i >= l);
  return (i + p) % l;
}

// Kensler 2013, listing 2: a hashed float in [0, 1).
inline float hashFloat(uint32_t i, uint32_t p) {
  i ^= p;
  i ^= i >> 17;
  i ^= i >> 10;
  i *= 0xb36534e5;
  i ^= i >> 12;
  i ^= i >> 21;
  i *= 0x93fc4795;
  i ^= 0xdf6e307f;
  i ^= i >> 17;
  i *= 1 | p >> 18;
  return float(i >> 8) * (1.0f / 16777216.0f);
}

class PixelSampler {
 public:
  static constexpr int kStratifiedDimensions = 16;

  PixelSampler(int x, int y, int sampleIndex, int samplesPerPixel, uint32_t seed)
      : sample_(uint32_t(sampleIndex)),
        count_(uint32_t(samplesPerPixel > 0 ? samplesPerPixel : 1)),
        pixelHash_(uint32_t(mix64((uint64_t(uint32_t(y)) << 32 | uint32_t(x)) ^ mix64(uint64_t(seed) + 0x9e3779b97f4a7c15ull)))),
        x_(x), y_(y), seed_(seed) {
    // m = max(1, floor(sqrt(count))), exactly (a counting loop was ~6 % of the render
    // loop's own time at 1024 spp).
    m_ = std::max(1u, uint32_t(std::sqrt(double(count_))));
    while ((m_ + 1) * (m_ + 1) <= count_) ++m_;
    while (m_ > 1 && m_ * m_ > count_) --m_;
    n_ = (count_ + m_ - 1) / m_;
  }

  float uniform() {
    if (dimension_ >= kStratifiedDimensions) return fallback().uniform();
    uint32_t p = dimensionHash();
    uint32_t s = permute(sample_, count_, p * 0x51633e2du);
    float v = (float(s) + hashFloat(sample_, p * 0x68bc21ebu)) / float(count_);
    return v < 1.0f ? v : 0.99999994f;
  }

  Imath::V2f uniform2() {
    if (dimension_ >= kStratifiedDimensions) return fallback().uniform2();
    uint32_t p = dimensionHash();
    // Jittered m x n grid (m n >= count) on a permuted sample index. The sample takes a
    // hashed cell of all m x n cells, not one of the first `count`: when count < m n,
    // filling cells in order would under-sample the last row and bias the marginal.
    uint32_t cell = permute(sample_, m_ * n_, p * 0x51633e2du);
    float u = (float(cell % m_) + hashFloat(sample_, p * 0xa399d265u)) / float(m_);
    float v = (float(cell / m_) + hashFloat(sample_, p * 0x711ad6a5u)) / float(n_);
    return {u < 1.0f ? u : 0.99999994f, v < 1.0f ? v : 0.99999994f};
  }

 private:
  uint32_t dimensionHash() { return uint32_t(mix64(uint64_t(pixelHash_) << 8 | uint32_t(dimension_++))); }

  uint32_t sample_, count_, m_ = 1, n_ = 1;
  uint32_t pixelHash_;
  // The stream past the stratified dimensions, seeded on first use: most samples (camera
  // rays that end at their first hit) never reach it.
  Pcg32& fallback() {
    if (!seeded_) fallback_ = pixelSampleRng(x_, y_, int(sample_), seed_), seeded_ = true;
    return fallback_;
  }
  int dimension_ = 0;
  int x_, y_;
  uint32_t seed_;
  bool seeded_ = false;
  Pcg32 fallback_{0, 0};
};

}  // namespace gt::render
