#include "imageio/spectral_synthesis.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "imageio/oiio_module.h"

namespace gt::io {

namespace {

// SplitMix64 (Steele et al. 2014): a fixed, platform-independent stream, so the same
// seed gives the same image everywhere (std::normal_distribution is unspecified).
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (double(next() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
};

void checkSize(int width, int height, double spacing) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("spectral synthesis: empty image");
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw std::invalid_argument("spectral synthesis: spacing must be positive and finite");
}

}  // namespace

Image sampleSpectrum(int width, int height, double spacing, const std::function<double(double, double)>& psd) {
  checkSize(width, height, spacing);
  Image out(width, height, {"Y"});
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px)
      out.at(px, py, 0) = float(psd((px - width / 2) / (width * spacing), (py - height / 2) / (height * spacing)));
  return out;
}

SpectralSynthesis::SpectralSynthesis(const Image& target, double spacing)
    : width_(target.width), height_(target.height), spacing_(spacing) {
  checkSize(width_, height_, spacing);
  if (target.channels != 1) throw std::invalid_argument("spectral synthesis: the target spectrum must have one channel");
  filter_.assign(std::size_t(width_) * height_, 0.0f);
  double sum = 0.0;
  for (int py = 0; py < height_; ++py)
    for (int px = 0; px < width_; ++px) {
      const double s = target.at(px, py, 0);
      if (!std::isfinite(s) || s < 0.0)
        throw std::invalid_argument("spectral synthesis: the target spectrum must be finite and >= 0 (pixel " +
                                    std::to_string(px) + ", " + std::to_string(py) + ")");
      // The mirror frequency -f: centred index c = p - W/2 maps to -c, i.e. 2 (W/2) - p
      // (mod W; for even W the Nyquist column p = 0 is its own mirror).
      const int mx = (2 * (width_ / 2) - px + width_) % width_, my = (2 * (height_ / 2) - py + height_) % height_;
      const double even = 0.5 * (s + target.at(mx, my, 0));
      // FFT layout: DC at (0, 0), so centred pixel p sits at (p - W/2) mod W.
      const int ux = (px - width_ / 2 + width_) % width_, uy = (py - height_ / 2 + height_) % height_;
      filter_[std::size_t(uy) * width_ + ux] = float(std::sqrt(even) / spacing);
      sum += s;
    }
  if (!(sum > 0.0)) throw std::invalid_argument("spectral synthesis: the target spectrum has no energy");
  variance_ = sum / (double(width_) * spacing * double(height_) * spacing);
}

Image SpectralSynthesis::realise(uint64_t seed) const {
  Image white(width_, height_, {"Y"});
  SplitMix64 rng{seed};
  // Box-Muller: two independent N(0, 1) values per pair of uniforms.
  for (std::size_t i = 0; i < white.pixels.size(); i += 2) {
    const double r = std::sqrt(-2.0 * std::log(rng.uniform())), t = 2.0 * M_PI * rng.uniform();
    white.pixels[i] = float(r * std::cos(t));
    if (i + 1 < white.pixels.size()) white.pixels[i + 1] = float(r * std::sin(t));
  }
  // OIIO's fft and ifft are unitary, so a unit white noise has E|W_k|^2 = 1 at every k.
  const OiioImageio& oiio = oiioImageio("for spectral synthesis (its FFT)");
  Image complex = oiio.fft(white);  // channels re, im; DC at (0, 0)
  for (std::size_t i = 0; i < filter_.size(); ++i) {
    complex.pixels[2 * i] *= filter_[i];
    complex.pixels[2 * i + 1] *= filter_[i];
  }
  // The filtered spectrum is Hermitian (even filter), so the inverse is real; ifft keeps
  // the real part and drops the rounding-level imaginary part.
  Image out = oiio.ifft(complex);
  out.channelNames = {"Y"};
  return out;
}

}  // namespace gt::io
