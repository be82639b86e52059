#include "app/noise_image.h"

#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace gt::app {
namespace {

// Pixel boundaries along one axis so that every span's sample positions lie in one grid
// cell of the noise's first layer (cell size `cell` units, Sec. 4), spans split to at
// most kMaxSpan pixels; for cells under kMinSpan pixels, plain kMinSpan-pixel tiles.
constexpr int kMinSpan = 8, kMaxSpan = 64;
std::vector<int> spans(int n, double origin, double scale, double cell) {
  std::vector<int> cuts{0};
  const double cellPixels = cell / scale;
  if (!(cellPixels >= kMinSpan) || !std::isfinite(cellPixels)) {
    for (int i = kMinSpan; i < n; i += kMinSpan) cuts.push_back(i);
  } else {
    // The first pixel whose centre lies in each next cell.
    double prev = std::floor(float(origin + 0.5 * scale) / cell);
    int start = 0;
    for (int i = 1; i < n; ++i) {
      const double c = std::floor(float(origin + (i + 0.5) * scale) / cell);
      if (c != prev || i - start >= kMaxSpan) {
        cuts.push_back(i);
        start = i;
        prev = c;
      }
    }
  }
  cuts.push_back(n);
  return cuts;
}

}  // namespace

// The batch path reuses one cell neighbourhood's impulses while consecutive points stay
// in its cell, and rebuilds it (draws every impulse of the 3 x 3 cells) when they leave.
// Image rows leave a cell every ~r pixels and the next row draws the same cells again,
// so the pixels are fed block by block, one block per cell of the first layer: each
// neighbourhood is drawn once per cell instead of once per row. Every point's value is
// independent of the batch it is in, so the image is the same as row by row.
void sampleNoiseImage(const gabor::GaborNoise2D& noise, int W, int H, double scale, double ox, double oy,
                      float* out) {
  const double cell = noise.layers().empty() ? 0.0 : double(noise.layers()[0].cellSize);
  const std::vector<int> cx = spans(W, ox, scale, cell), cy = spans(H, oy, scale, cell);
  const int bx = int(cx.size()) - 1, by = int(cy.size()) - 1;
  const gabor::NoiseOutput output = noise.params().output;
  const gabor::PhasorProfile profile = noise.params().profile;
  tbb::parallel_for(tbb::blocked_range2d<int>(0, by, 0, bx), [&](const tbb::blocked_range2d<int>& r) {
    std::vector<float> xs, ys, vs;
    std::vector<gabor::Phasor> zs;
    for (int b = r.rows().begin(); b != r.rows().end(); ++b)
      for (int a = r.cols().begin(); a != r.cols().end(); ++a) {
        const int i0 = cx[a], i1 = cx[a + 1], j0 = cy[b], j1 = cy[b + 1];
        const std::size_t n = std::size_t(i1 - i0) * std::size_t(j1 - j0);
        xs.resize(n), ys.resize(n), vs.resize(n);
        std::size_t k = 0;
        for (int j = j0; j < j1; ++j)
          for (int i = i0; i < i1; ++i, ++k) {
            xs[k] = float(ox + (i + 0.5) * scale);
            ys[k] = float(oy + (j + 0.5) * scale);
          }
        if (output == gabor::NoiseOutput::Value) {
          noise.evaluate(xs.data(), ys.data(), vs.data(), n);
        } else {
          zs.resize(n);
          noise.evaluatePhasor(xs.data(), ys.data(), zs.data(), n);
          for (std::size_t q = 0; q < n; ++q) vs[q] = gabor::outputOf(zs[q], output, profile);
        }
        k = 0;
        for (int j = j0; j < j1; ++j)
          for (int i = i0; i < i1; ++i, ++k) out[std::size_t(j) * W + i] = vs[k];
      }
  });
}

namespace {
// Rows in parallel; every pixel is a single-point evaluation, so the image does not
// depend on the thread count.
template <typename Noise>
void sampleRows(const Noise& noise, int W, int H, double scale, double ox, double oy, float* out) {
  tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j != rows.end(); ++j) {
      const float y = float(oy + (j + 0.5) * scale);
      for (int i = 0; i < W; ++i) out[std::size_t(j) * W + i] = noise.evaluate(float(ox + (i + 0.5) * scale), y);
    }
  });
}
}  // namespace

void sampleNoiseImage(const gabor::PerlinNoise& noise, int W, int H, double scale, double ox, double oy, float* out) {
  sampleRows(noise, W, H, scale, ox, oy, out);
}

void sampleNoiseImage(const gabor::SparseConvolutionNoise& noise, int W, int H, double scale, double ox, double oy,
                      float* out) {
  sampleRows(noise, W, H, scale, ox, oy, out);
}

void sampleNoiseImage(const gabor::WaveletNoise& noise, int W, int H, double scale, double ox, double oy, float* out) {
  noise.tile2();  // build the tile once, before the rows run in parallel
  sampleRows(noise, W, H, scale, ox, oy, out);
}

void rasterizeNoiseImage(const gabor::GaborNoise2D& noise, int W, int H, double scale, double ox, double oy,
                         float* out) {
  // The splatting path sums real kernels only; the phasor outputs take the exact one.
  if (noise.params().output != gabor::NoiseOutput::Value) return sampleNoiseImage(noise, W, H, scale, ox, oy, out);
  constexpr int kTile = 256;  // kernels reaching several tiles are drawn by each
  const int tx = (W + kTile - 1) / kTile, ty = (H + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range2d<int>(0, ty, 0, tx), [&](const tbb::blocked_range2d<int>& r) {
    std::vector<float> tile;
    for (int b = r.rows().begin(); b != r.rows().end(); ++b)
      for (int a = r.cols().begin(); a != r.cols().end(); ++a) {
        const int i0 = a * kTile, j0 = b * kTile, w = std::min(kTile, W - i0), h = std::min(kTile, H - j0);
        tile.resize(std::size_t(w) * h);
        noise.rasterize(ox + i0 * scale, oy + j0 * scale, scale, w, h, tile.data());
        for (int j = 0; j < h; ++j)
          std::copy_n(tile.data() + std::size_t(j) * w, w, out + std::size_t(j0 + j) * W + i0);
      }
  });
}

SampleMoments sampleMoments(const float* values, std::size_t n) {
  SampleMoments m;
  if (n == 0) return m;
  for (std::size_t i = 0; i < n; ++i) m.mean += values[i];
  m.mean /= double(n);
  for (std::size_t i = 0; i < n; ++i) m.variance += (values[i] - m.mean) * (values[i] - m.mean);
  m.variance /= double(n);
  return m;
}

}  // namespace gt::app
