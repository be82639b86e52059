// A 2D Gabor noise sampled on a pixel grid: what `gabortrace noise` writes and what the
// design tool shows, computed by one function so the two are bit-identical.
#pragma once
#include <vector>

#include "noise/gabor_noise2d.h"
#include "noise/perlin_noise.h"
#include "noise/sparse_convolution_noise.h"
#include "noise/wavelet_noise.h"

namespace gt::app {

// Pixel (i, j) of the W x H image holds the noise at x = ox + (i + 0.5) scale,
// y = oy + (j + 0.5) scale (row j = 0 at the top). Rows are independent batch calls
// (gabor_noise2d.cpp's coherent fast path) spread over TBB's threads in the current
// arena, so the result does not depend on the thread count. The spec's output
// (noise/phasor.h: value, phase, intensity or a phasor profile), unfiltered.
void sampleNoiseImage(const gabor::GaborNoise2D& noise, int W, int H, double scale, double ox, double oy,
                      float* out);

// The same sampling of a Perlin noise's 2D fractal (all octaves), rows in parallel.
void sampleNoiseImage(const gabor::PerlinNoise& noise, int W, int H, double scale, double ox, double oy, float* out);
// And of a sparse convolution noise's 2D noise.
void sampleNoiseImage(const gabor::SparseConvolutionNoise& noise, int W, int H, double scale, double ox, double oy,
                      float* out);
// And of a wavelet noise's 2D noise (every band of its 2D tile).
void sampleNoiseImage(const gabor::WaveletNoise& noise, int W, int H, double scale, double ox, double oy, float* out);

// The same image by GaborNoise2D::rasterize (splatting separable kernels): equal up to
// float rounding, several times faster; what the design page shows while dragging.
// Tiles of the image are rasterised in parallel (TBB). Outputs other than the value are
// sampled by sampleNoiseImage.
void rasterizeNoiseImage(const gabor::GaborNoise2D& noise, int W, int H, double scale, double ox, double oy,
                         float* out);

struct SampleMoments {
  double mean = 0.0, variance = 0.0;
};
SampleMoments sampleMoments(const float* values, std::size_t n);

}  // namespace gt::app
