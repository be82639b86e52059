// The non-procedural reference noise (Lagae et al. 2009, Fig. 8(h)): white Gaussian noise
// filtered in the frequency domain to a target power spectrum, through OpenImageIO's FFT.
// Given a Gabor noise's analytic spectrum (Eq. 10, 12, 13) it is a Gaussian process with
// the same spectrum and the same variance (Eq. 9) as the procedural noise: the ground
// truth that the procedural noise converges to as the impulse density grows.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "imageio/image.h"

namespace gt::io {

// A target power spectrum S(fx, fy) (variance per unit frequency area; f in cycles per
// unit) sampled on the frequencies of periodogram(): a W x H one-channel image, pixel
// (px, py) at f = ((px - W/2) / (W spacing), (py - H/2) / (H spacing)), DC at (W/2, H/2).
Image sampleSpectrum(int width, int height, double spacing, const std::function<double(double, double)>& psd);

class SpectralSynthesis {
 public:
  // `target` laid out as above, every value finite and >= 0, not all zero; throws
  // std::invalid_argument otherwise. The filter is sqrt((S(f) + S(-f)) / 2) / spacing,
  // symmetrised so that the output is real (a real image's spectrum is even).
  SpectralSynthesis(const Image& target, double spacing);

  // One realisation, W x H, channel "Y", sample spacing `spacing`: unit white Gaussian
  // noise w (seeded by `seed`), its unitary DFT times the filter, inverse DFT. Then
  // E|DFT_u(x)_k|^2 = S(f_k) / spacing^2, so periodogram() of the result has expectation
  // S(f_k) exactly (no leakage: the process is periodic on the image), and every pixel
  // has variance sum_k S(f_k) df_x df_y, the Riemann sum of int S = the target variance.
  Image realise(uint64_t seed) const;

  // sum_k S(f_k) df_x df_y: the variance of every output pixel.
  double variance() const { return variance_; }

 private:
  int width_, height_;
  double spacing_, variance_ = 0.0;
  std::vector<float> filter_;  // amplitude per frequency, in the FFT's layout (DC at 0, 0)
};

}  // namespace gt::io
