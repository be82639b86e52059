// Evaluation of 2D Gabor noise: against an independent double-precision implementation
// of the paper's algorithm, determinism, periodicity, gradients, fast math, parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "noise/fast_math.h"
#include "noise/gabor_noise2d.h"
#include "noise/kernel_loops.h"
#include "noise/prng.h"
#include "noise/seeding.h"
#include "noise/spectrum.h"

using namespace gabor;

namespace {

// Straight from Sec. 4 and Eq. 6 (plus our seed scrambling, seeding.h, and the layer's
// offset o), in double precision with std::exp / std::cos: the
// classic anisotropic or isotropic noise of layer 0 with cell size r.
double referenceNoise(const NoiseParams& p, uint32_t offset, double x, double y) {
  const LayerParams& l = p.layers[0];
  const double r = truncationRadius(l.a, p.cutoff);
  const double mean = l.impulses / M_PI;  // N / pi impulses per cell
  const int ci = int(std::floor(x / r)), cj = int(std::floor(y / r));
  double sum = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      Prng rng(scrambleSeed(nonperiodicSeed2(ci + di, cj + dj, offset)));
      const unsigned n = rng.poisson(std::exp(-mean));
      for (unsigned k = 0; k < n; ++k) {
        const double px = (ci + di + rng.uniform()) * r, py = (cj + dj + rng.uniform()) * r;
        const double w = 2.0 * rng.uniform() - 1.0;
        const double w0 = l.band.type == BandType::Isotropic ? 2.0 * M_PI * rng.uniform() : l.band.w0min;
        const double dx = x - px, dy = y - py;
        if (dx * dx + dy * dy >= r * r) continue;
        sum += w * l.K * std::exp(-M_PI * l.a * l.a * (dx * dx + dy * dy)) *
               std::cos(2.0 * M_PI * l.band.F0min * (dx * std::cos(w0) + dy * std::sin(w0)));
      }
    }
  return sum;
}

NoiseParams defaults(BandType type = BandType::Anisotropic) {
  NoiseParams p;
  p.seed = 31337u;
  if (type == BandType::Isotropic) p.layers[0].band = Band::isotropic(0.0625f);
  return p;
}

}  // namespace

TEST(GaborNoise2D, MatchesReferenceImplementation) {
  for (BandType type : {BandType::Anisotropic, BandType::Isotropic}) {
    const NoiseParams p = defaults(type);
    const GaborNoise2D noise(p);
    std::mt19937 gen(5);
    std::uniform_real_distribution<float> u(-300.0f, 300.0f);
    double worst = 0;
    int off = 0;
    for (int i = 0; i < 2000; ++i) {
      const float x = u(gen), y = u(gen);
      const double err = std::abs(noise.evaluate(x, y) - referenceNoise(p, noise.layers()[0].offset, x, y));
      worst = std::max(worst, err);
      off += err > 1e-4;
    }
    // Float positions and the fast exp/cos differ from double by ~1e-7 relative per term;
    // with ~20 terms of magnitude <= 1 the sum moves by ~1e-6. An impulse whose distance
    // is within float rounding of the radius may be cut in one and kept in the other,
    // worth at most K * cutoff = 0.05: rare (a few points in 2000).
    EXPECT_LE(off, 10) << toString(type);
    RecordProperty(std::string("points_off_") + toString(type), off);
    EXPECT_LT(worst, 0.0505) << toString(type);
  }
}

TEST(GaborNoise2D, SamePointSameValueAndBatchEqualsSingle) {
  for (EvalMode mode : {EvalMode::Classic, EvalMode::Fast}) {
    NoiseParams p = defaults(BandType::Isotropic);
    p.mode = mode;
    p.layers.push_back(LayerParams{0.5f, 1.0f, 0.08f, 32.0f, Band::sector(0.05f, 0.1f, 0.0f, 1.0f)});
    const GaborNoise2D a(p), b(p);
    std::vector<float> xs, ys;
    for (int i = 0; i < 300; ++i) {
      xs.push_back(-50.0f + 0.7f * i);
      ys.push_back(13.0f + 0.05f * i * (i % 7));
    }
    std::vector<float> batch(xs.size());
    std::vector<ValueGrad2> grads(xs.size());
    a.evaluate(xs.data(), ys.data(), batch.data(), xs.size());
    a.evaluateGrad(xs.data(), ys.data(), grads.data(), xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const float v = a.evaluate(xs[i], ys[i]);
      ASSERT_EQ(v, b.evaluate(xs[i], ys[i]));
      ASSERT_EQ(v, batch[i]) << i;  // bit-identical: same impulses, same summation order
      ASSERT_EQ(v, grads[i].value) << i;
      const ValueGrad2 g = a.evaluateGrad(xs[i], ys[i]);
      ASSERT_EQ(g.dx, grads[i].dx);
      ASSERT_EQ(g.dy, grads[i].dy);
    }
  }
}

// The batch path keeps, per row of points, only the impulses within r of the strip of the
// cell the row lies in (a quarter of the cell's height). Rows on and next to the strips'
// edges, and rows crossing them point by point, must still see every impulse the single-
// point path sums: the same bits, value, gradient and phasor; with the 16-lane (AVX-512)
// and 8-lane (AVX2) pair runs where the machine has them, and with the scalar twins (what
// SSE2 machines run).
TEST(GaborNoise2D, BatchEqualsSingleOnStripEdges) {
  struct Restore {
    ~Restore() { detail::useFusedCull(true); }
  } restore;
  for (int run = 0; run < 6; ++run) {
    const int lanes = run < 2 ? 16 : run < 4 ? 8 : 0;
    const EvalMode mode = run % 2 ? EvalMode::Fast : EvalMode::Classic;
    detail::useFusedCull(lanes != 0);
    if (lanes != 0 && detail::useFusedCullLanes(lanes) != lanes) continue;  // the machine lacks the ISA
    const char* vector = lanes == 16 ? "16 lanes" : lanes == 8 ? "8 lanes" : "scalar";
    NoiseParams p = defaults(BandType::Isotropic);
    p.mode = mode;
    p.window = mode == EvalMode::Fast;
    const GaborNoise2D noise(p);
    const double cell = layerGrid(p.layers[0], p, 0).cellSize;
    std::vector<float> xs, ys;
    for (int cellRow = -2; cellRow < 2; ++cellRow)
      for (int edge = 0; edge <= 4; ++edge)
        for (float nudge : {-1e-4f, 0.0f, 1e-4f}) {
          const float y = float((cellRow + edge / 4.0) * cell) + nudge * float(cell);
          for (int i = 0; i < 400; ++i) {
            xs.push_back(float(-3.0 * cell) + 0.37f * float(i));
            ys.push_back(y);
          }
        }
    for (int i = 0; i < 2000; ++i) {  // a slanted row: a new strip every few points
      xs.push_back(0.11f * float(i));
      ys.push_back(float(-cell) + 0.021f * float(i));
    }
    const std::size_t n = xs.size();
    std::vector<float> value(n);
    std::vector<ValueGrad2> grad(n);
    std::vector<Phasor> phasor(n);
    noise.evaluate(xs.data(), ys.data(), value.data(), n);
    noise.evaluateGrad(xs.data(), ys.data(), grad.data(), n);
    noise.evaluatePhasor(xs.data(), ys.data(), phasor.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(value[i], noise.evaluate(xs[i], ys[i])) << i << " at " << xs[i] << ", " << ys[i] << ", "
                                                        << vector;
      const ValueGrad2 g = noise.evaluateGrad(xs[i], ys[i]);
      ASSERT_EQ(grad[i].value, g.value) << i;
      ASSERT_EQ(grad[i].dx, g.dx) << i;
      ASSERT_EQ(grad[i].dy, g.dy) << i;
      const Phasor z = noise.evaluatePhasor(xs[i], ys[i]);
      ASSERT_EQ(phasor[i].re, z.re) << i;
      ASSERT_EQ(phasor[i].im, z.im) << i;
    }
  }
}

TEST(GaborNoise2D, SeedChangesTheRealisation) {
  NoiseParams p = defaults();
  const GaborNoise2D a(p);
  p.seed += 1;
  const GaborNoise2D b(p);
  int differ = 0;
  for (int i = 0; i < 100; ++i) differ += a.evaluate(3.0f * i, 1.0f) != b.evaluate(3.0f * i, 1.0f);
  EXPECT_GT(differ, 95);
}

TEST(GaborNoise2D, PeriodicNoiseTiles) {
  NoiseParams p = defaults(BandType::Isotropic);
  p.period = 5;
  const GaborNoise2D cells(p);
  const float P = 5 * cells.layers()[0].cellSize;
  p.period = 0;
  p.tileSize = 256.0f;
  const GaborNoise2D tile(p);
  for (int i = 0; i < 200; ++i) {
    const float x = 1.3f * i, y = 0.7f * i + 2.0f;
    // The same impulses relative to the point; only float rounding of the cell-local
    // coordinate differs (~1e-5 cell), far below the noise's sigma of ~0.3.
    EXPECT_NEAR(cells.evaluate(x, y), cells.evaluate(x + P, y - 2 * P), 1e-3);
    EXPECT_NEAR(tile.evaluate(x, y), tile.evaluate(x + 256.0f, y + 256.0f), 1e-3);
  }
}

TEST(GaborNoise2D, GradientMatchesFiniteDifferences) {
  // The windowed fast mode is C1, so central differences converge everywhere.
  for (BandType type : {BandType::Anisotropic, BandType::Isotropic}) {
    NoiseParams p = defaults(type);
    p.mode = EvalMode::Fast;
    p.window = true;
    const GaborNoise2D noise(p);
    std::mt19937 gen(9);
    std::uniform_real_distribution<float> u(-100.0f, 100.0f);
    // Gradient scale: sigma times the largest spatial frequency (2 pi F0 + envelope).
    const double scale = noise.sigma() * 2 * M_PI * (0.0625 + 0.05);
    for (int i = 0; i < 300; ++i) {
      const float x = u(gen), y = u(gen), h = 1e-2f;
      const ValueGrad2 g = noise.evaluateGrad(x, y);
      const double fdx = (double(noise.evaluate(x + h, y)) - noise.evaluate(x - h, y)) / (2 * h);
      const double fdy = (double(noise.evaluate(x, y + h)) - noise.evaluate(x, y - h)) / (2 * h);
      // Central-difference error ~h^2 f''' / 6 ~ 1e-4 scale; float noise values ~1e-6
      // over 2h = 0.02 add ~1e-4 absolute. Tolerance: 2% of the gradient scale.
      EXPECT_NEAR(g.dx, fdx, 0.02 * scale) << i;
      EXPECT_NEAR(g.dy, fdy, 0.02 * scale) << i;
    }
  }
}

TEST(GaborNoise2D, WindowMakesNoiseContinuousAtTheCutoff) {
  NoiseParams p = defaults();
  p.mode = EvalMode::Fast;
  const GaborNoise2D hard(p);
  p.window = true;
  const GaborNoise2D smooth(p);
  // Largest jump between points 1e-3 apart: the hard cut-off jumps by up to ~K * 0.05
  // where an impulse crosses r; the window's C1 noise moves by ~gradient * 1e-3.
  double jumpHard = 0, jumpSmooth = 0;
  for (int i = 0; i < 20000; ++i) {
    const float x = 0.05f * i, y = 3.0f;
    jumpHard = std::max(jumpHard, double(std::abs(hard.evaluate(x + 1e-3f, y) - hard.evaluate(x, y))));
    jumpSmooth = std::max(jumpSmooth, double(std::abs(smooth.evaluate(x + 1e-3f, y) - smooth.evaluate(x, y))));
  }
  EXPECT_GT(jumpHard, 5e-3);
  EXPECT_LT(jumpSmooth, 2e-3);
}

// rasterize() splats the same impulses and kernels as evaluate() point by point: the
// images agree up to rounding (RMS), and where a pixel sits on a kernel's truncation
// circle the two may disagree on whether it is inside, by at most that kernel's value
// there (cutoff K |w| = 0.05 K).
TEST(GaborNoise2D, RasterizeEqualsPointEvaluation) {
  struct Case {
    NoiseParams p;
    double ox, oy, scale;
    int W, H;
  };
  std::vector<Case> cases;
  NoiseParams aniso;
  aniso.layers[0].impulses = 30;
  cases.push_back({aniso, 0.0, 0.0, 1.0, 96, 64});
  NoiseParams iso = aniso;
  iso.layers[0].band = Band::isotropic(0.1f);
  iso.seed = 9;
  cases.push_back({iso, -37.25, 1000.5, 0.7, 80, 50});
  NoiseParams sector = aniso;
  sector.layers[0].band = Band::sector(0.04f, 0.09f, 0.0f, 1.5f);
  sector.layers.push_back(LayerParams{});
  sector.layers[1].weight = -0.5f;
  sector.layers[1].a = 0.2f;
  sector.layers[1].band = Band::anisotropic(0.3f, 2.0f);
  cases.push_back({sector, 5.0, -3.0, 1.3, 70, 90});
  NoiseParams fast = aniso;
  fast.mode = EvalMode::Fast;
  fast.window = true;
  fast.period = 4;
  cases.push_back({fast, 0.0, 0.0, 2.0, 64, 64});
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Case& k = cases[c];
    const GaborNoise2D noise(k.p);
    std::vector<float> raster(std::size_t(k.W) * k.H);
    noise.rasterize(k.ox, k.oy, k.scale, k.W, k.H, raster.data());
    double sum2 = 0.0, worst = 0.0;
    for (int j = 0; j < k.H; ++j)
      for (int i = 0; i < k.W; ++i) {
        const float v = noise.evaluate(float(k.ox + (i + 0.5) * k.scale), float(k.oy + (j + 0.5) * k.scale));
        const double d = double(raster[std::size_t(j) * k.W + i]) - v;
        sum2 += d * d;
        worst = std::max(worst, std::fabs(d));
      }
    const double rms = std::sqrt(sum2 / raster.size());
    EXPECT_LT(rms, 1e-3 * noise.sigma()) << "case " << c;
    EXPECT_LE(worst, 0.051 * 1.5) << "case " << c;  // weights <= 1.5 here, K = 1
  }
}

TEST(GaborNoise2D, StateIsSmall) {
  EXPECT_LE(sizeof(Layer2D), 64u);
}

TEST(FastMath, ExpAndSinCosMatchStd) {
  double worstExp = 0, worstTrig = 0;
  for (int i = 0; i <= 100000; ++i) {
    const float x = -20.0f * i / 100000.0f;
    worstExp = std::max(worstExp, std::abs(fastmath::expNonPositive(x) / std::exp(double(x)) - 1.0));
    const float a = -400.0f + 800.0f * i / 100000.0f;
    float s, c;
    fastmath::sinCos(a, s, c);
    worstTrig = std::max({worstTrig, std::abs(s - std::sin(double(a))), std::abs(c - std::cos(double(a)))});
  }
  EXPECT_LT(worstExp, 3e-7);   // a few float ulps (measured 1e-7)
  EXPECT_LT(worstTrig, 5e-7);  // Cody-Waite reduction keeps ~2 ulps up to |a| = 400
  EXPECT_EQ(fastmath::expNonPositive(-100.0f), 0.0f);
  EXPECT_EQ(fastmath::expNonPositive(0.0f), 1.0f);
}

TEST(Params, InvalidValuesNameTheirField) {
  auto fieldOf = [](NoiseParams p) {
    try {
      GaborNoise2D n(p);
    } catch (const ParamError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  NoiseParams p;
  p.layers[0].a = std::nanf("");
  EXPECT_EQ(fieldOf(p), "/layers/0/a");
  p = NoiseParams{};
  p.layers.push_back(LayerParams{});
  p.layers[1].impulses = -3;
  EXPECT_EQ(fieldOf(p), "/layers/1/impulses");
  p = NoiseParams{};
  p.layers[0].impulses = 1e9f;
  EXPECT_EQ(fieldOf(p), "/layers/0/impulses");
  p = NoiseParams{};
  p.cutoff = 1.5f;
  EXPECT_EQ(fieldOf(p), "/cutoff");
  p = NoiseParams{};
  p.window = true;  // classic mode has no window
  EXPECT_EQ(fieldOf(p), "/window");
  p = NoiseParams{};
  p.tileSize = 5.0f;  // smaller than r ~ 19.5
  EXPECT_EQ(fieldOf(p), "/tile_size");
  p = NoiseParams{};
  p.layers[0].band = Band::sector(0.2f, 0.1f, 0.0f, 1.0f);
  EXPECT_EQ(fieldOf(p), "/layers/0/F0");
  p = NoiseParams{};
  p.layers.clear();
  EXPECT_EQ(fieldOf(p), "/layers");
}
