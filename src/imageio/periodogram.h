// Spectral estimates of sampled images: the periodogram (through OpenImageIO's FFT) and
// its radial average, the measurements the analytic Gabor noise spectra are checked against.
#pragma once
#include <vector>

#include "imageio/image.h"

namespace gt::io {

// Power spectral density estimate of the first channel of `mono`, sampled every `spacing`
// units: S_hat(k) = spacing^2 / (W H) |DFT(k)|^2, one channel "Y", DC at pixel (W/2, H/2).
// Pixel (px, py) holds frequency ((px - W/2) / (W spacing), (py - H/2) / (H spacing)) in
// cycles per unit, with the same axis directions as the image (y grows downwards). The
// normalisation makes sum(S_hat) df_x df_y equal the sample mean square (Parseval).
Image periodogram(const Image& mono, double spacing);

struct RadialBin {
  double frequency = 0.0;  // bin centre, cycles per unit
  double meanPsd = 0.0;    // mean of the PSD samples in the bin (0 if none)
  int samples = 0;         // number of frequency samples in the bin
};

// Averages a periodogram (as returned above) over annuli of equal width covering radial
// frequencies [0, fmax), fmax = the smaller axis's Nyquist frequency 0.5 / spacing; samples
// outside (the square's corners) are not used.
std::vector<RadialBin> radialAverage(const Image& psd, double spacing, int bins);

}  // namespace gt::io
