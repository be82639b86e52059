// Statistical comparison of a Monte Carlo render with a reference (the approach of
// Mitsuba 3's render tests): a reference is the per-pixel mean and variance of M
// independent renders, and a new render passes when it is, pixel by pixel, a plausible
// M+1-th draw. Deterministic images are compared exactly elsewhere (determinism tests).
#pragma once
#include <cstddef>
#include <vector>

#include "imageio/image.h"

namespace gt::io {

// Per-pixel, per-channel mean and unbiased variance of `renders` (>= 2 images of one
// shape: the same render with different seeds). Throws std::invalid_argument otherwise.
struct ReferenceMoments {
  Image mean, variance;
  int renders = 0;               // M
  double relativeRounding = 0;   // of the stored mean: 2^-11 for half floats, 0 for float
};
ReferenceMoments momentsOf(const std::vector<Image>& renders);

// P(|T| >= |t|) for Student's t with `dof` >= 1 degrees of freedom, exact for integer
// dof (Abramowitz & Stegun 26.7.3-4).
double studentTwoSidedP(double t, int dof);

// Sidak's per-test level: n independent tests at it give a false failure anywhere with
// probability alpha: 1 - (1 - alpha)^(1/n).
double sidakLevel(double alpha, std::size_t n);

struct StatisticalComparison {
  double pixelLevel = 0;                           // Sidak level over pixels x channels
  std::size_t pixels = 0, pixelsFailed = 0;        // a pixel fails if any channel does
  double blockLevel = 0;                           // Sidak level over blocks x channels
  std::size_t blocks = 0, blocksFailed = 0;
  double worstBlockP = 1;
  int worstBlockX = 0, worstBlockY = 0;            // in blocks
  Image pValue;                                    // "p": per pixel, the least over channels
  Image difference;                                // test - mean, per channel
  double failedFraction() const { return pixels ? double(pixelsFailed) / pixels : 0.0; }
};

// Compares `test` (one render made like each of the reference's, with a seed of its
// own) channel by channel. Per pixel: t = (x - mean) / sqrt(var (1 + 1/M)) follows
// Student's t with M - 1 dof if x and the M renders are iid Gaussian (the prediction
// interval of one more draw). Per block of `block` x `block` pixels: the same for the
// block means, with var = sum var / block^4, since no pixel reads another's samples;
// block means of hundreds of samples are close to Gaussian, which pixels at low spp
// (fireflies) are not, so callers allow a fraction of failing pixels but few blocks.
// A mean stored rounded (relativeRounding r) adds the rounding's variance (r mean)^2 / 3
// (uniform within +-r |mean|). A channel of zero variance passes only if x equals the
// mean to within that rounding (or 1e-6 relative).
StatisticalComparison compareStatistically(const Image& test, const ReferenceMoments& reference, double alpha,
                                           int block);

}  // namespace gt::io
