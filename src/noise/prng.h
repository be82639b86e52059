// The paper's pseudo-random number generator and the draws built on it (Sec. 4).
#pragma once
#include <cmath>
#include <cstdint>

namespace gabor {

// Multiplicative LCG of Borosh & Niederreiter, Eq. 15: x_{n+1} = 3039177861 x_n (mod 2^32).
class Prng {
 public:
  static constexpr uint32_t kMultiplier = 3039177861u;

  // A seed of 0 would stay 0 forever (the generator is multiplicative), so it becomes 1.
  explicit Prng(uint32_t seed) : x_(seed == 0 ? 1u : seed) {}

  uint32_t state() const { return x_; }
  uint32_t next() { x_ *= kMultiplier; return x_; }

  // Uniform in [0, 1): x / 2^32 rounded down to 24 bits so a float can never reach 1.
  float uniform() { return float(next() >> 8) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }

  // Advances the state by n draws at once (x * a^n): lets culled impulses skip their
  // remaining draws without changing the sequence the next impulse sees.
  void skip(uint32_t multiplierPow) { x_ *= multiplierPow; }
  static constexpr uint32_t multiplierPower(unsigned n) {
    uint32_t m = 1;
    for (unsigned i = 0; i < n; ++i) m *= kMultiplier;
    return m;
  }

  // Knuth's Poisson sampler for small means (TAOCP 3.4.1): count uniforms until their
  // product drops below exp(-mean). `expNegMean` is precomputed by the caller. Double
  // precision keeps exp(-mean) representable for means up to ~700.
  unsigned poisson(double expNegMean) {
    double product = uniform();
    unsigned k = 0;
    while (product > expNegMean) {
      product *= uniform();
      ++k;
    }
    return k;
  }

 private:
  uint32_t x_;
};

}  // namespace gabor
