#include "imageio/periodogram.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "imageio/oiio_module.h"

namespace gt::io {

Image periodogram(const Image& mono, double spacing) {
  if (mono.width <= 0 || mono.height <= 0 || mono.channels <= 0)
    throw std::invalid_argument("periodogram: empty image");
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw std::invalid_argument("periodogram: spacing must be positive and finite");
  // OIIO's fft transforms channel 0 and returns the unitary DFT (scaled by 1/sqrt(W H)),
  // so |U|^2 = |DFT|^2 / (W H) and S_hat = spacing^2 |U|^2.
  const Image complex = oiioImageio("for a periodogram (its FFT)").fft(mono);  // DC at (0, 0)
  const int W = mono.width, H = mono.height;
  Image psd(W, H, {"Y"});
  const double scale = spacing * spacing;
  // Centred: DC at (W/2, H/2), so pixel (px, py) is frequency bin ((px - W/2) mod W, ...).
  for (int py = 0; py < H; ++py)
    for (int px = 0; px < W; ++px) {
      const std::size_t k = std::size_t((py - H / 2 + H) % H) * std::size_t(W) + std::size_t((px - W / 2 + W) % W);
      const double re = complex.pixels[2 * k], im = complex.pixels[2 * k + 1];
      psd.at(px, py, 0) = float(scale * (re * re + im * im));
    }
  return psd;
}

std::vector<RadialBin> radialAverage(const Image& psd, double spacing, int bins) {
  if (bins <= 0) throw std::invalid_argument("radialAverage: bins must be positive");
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw std::invalid_argument("radialAverage: spacing must be positive and finite");
  const double dfx = 1.0 / (psd.width * spacing), dfy = 1.0 / (psd.height * spacing);
  const double fmax = 0.5 / spacing, width = fmax / bins;
  std::vector<RadialBin> out(static_cast<std::size_t>(bins));
  std::vector<double> sums(static_cast<std::size_t>(bins), 0.0);
  for (int py = 0; py < psd.height; ++py) {
    const double fy = (py - psd.height / 2) * dfy;
    for (int px = 0; px < psd.width; ++px) {
      const double fx = (px - psd.width / 2) * dfx;
      const double fr = std::sqrt(fx * fx + fy * fy);
      const int b = int(fr / width);
      if (b >= bins) continue;
      sums[b] += psd.at(px, py, 0);
      out[b].samples++;
    }
  }
  for (int b = 0; b < bins; ++b) {
    out[b].frequency = (b + 0.5) * width;
    out[b].meanPsd = out[b].samples ? sums[b] / out[b].samples : 0.0;
  }
  return out;
}

}  // namespace gt::io
