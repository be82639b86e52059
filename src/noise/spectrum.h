// Analytic moments and power spectra of Gabor noise (Eq. 4, 5, 7, 9, 10, 12-14).
// Closed forms where the paper gives them; numeric integration for truncated or
// windowed kernels and for annular sectors, where no closed form exists.
#pragma once
#include <cstdint>
#include <vector>

#include "noise/params.h"

namespace gabor {

// Truncation radius where the envelope falls to `cutoff` of K (Sec. 4):
// r = sqrt(-ln(cutoff) / pi) / a.
double truncationRadius(double a, double cutoff);

// The grid a layer is evaluated on: cell size r (Sec. 4), or slightly larger when a tile
// size asks for a whole number of cells per tile; expected and actual impulse counts.
struct LayerGrid {
  double radius;        // kernel truncation radius r
  double cellSize;      // >= r
  uint32_t period;      // cells per tile side, 0 = nonperiodic
  double meanPerCell;   // lambda * cell^2, lambda = N / (pi r^2)
  unsigned fixedCount;  // fast mode: impulses per cell (m^2 when stratified)
  unsigned strata;      // fast + stratified: m, else 0
};
// Throws ParamError when a layer cannot be laid out (tile smaller than r, ...).
LayerGrid layerGrid(const LayerParams& layer, const NoiseParams& noise, std::size_t index);

// Impulse density lambda (per unit area) and E[W^2] actually used by a layer: classic
// lambda = N / (pi r^2), W ~ U[-1,1] so E[W^2] = 1/3; fast lambda = count / cell^2,
// W = +-1 so E[W^2] = 1.
struct Density {
  double lambda;
  double meanSquareWeight;
};
Density layerDensity(const LayerParams& layer, const NoiseParams& noise, std::size_t index);

// Energy of one Gabor kernel, the integral of g^2 over the plane.
// Eq. 9's closed form, untruncated: K^2 / (4 a^2) (1 + exp(-2 pi F0^2 / a^2)).
double kernelEnergyUntruncated(double K, double a, double F0);

// J0(x), the Bessel function of the first kind of order 0, to ~1e-15 absolute. Past
// x = 20 it uses Hankel's asymptotic expansion (Abramowitz & Stegun 9.2.5, 9.2.9-10),
// ~40 ns, where std::cyl_bessel_j runs a continued fraction of ~x steps: kernelEnergy
// evaluates it millions of times for a sector band of small a and large F0 (fuzzing
// found a spec whose noise took 20 s to construct).
double besselJ0(double x);
// Exact energy of the kernel cut at `radius`, optionally times the C1 window W:
// pi K^2 int_0^r e^{-2 pi a^2 rho^2} W(rho)^2 (1 + J0(4 pi F0 rho)) rho d rho
// (the angular integral of cos^2 gives pi (1 + J0)).
double kernelEnergy(double K, double a, double F0, double radius, bool window);

// Variance of one layer (without its weight) and of the whole noise: Eq. 9 with the
// layer's density, E[W^2] and exact kernel energy, averaged over F0 for sectors. Layers
// are independent realisations, so variances add with weight^2.
double layerVariance(const LayerParams& layer, const NoiseParams& noise, std::size_t index);
double noiseVariance(const NoiseParams& noise);

// Eq. 13 and its approximation Eq. 14 for one isotropic layer, times lambda E[W^2].
double isotropicSpectrumEq13(double lambdaEW2, double K, double a, double F0, double fr);
double isotropicSpectrumEq14(double lambdaEW2, double K, double a, double F0, double fr);

// The analytic power spectrum S(f) of a noise (Eq. 10 and 12, averaged over each band's
// parameter distribution; layers add as weight^2 S). With `exact`, each kernel's
// spectrum is the numeric Hankel transform of its truncated (or windowed) envelope,
// E(q) = 2 pi K int_0^r e^{-pi a^2 rho^2} W(rho) J0(2 pi q rho) rho d rho, so that
// G(f) = (E(|f - mu|) + E(|f + mu|)) / 2; otherwise the Gaussian closed form (Eq. 7).
class AnalyticSpectrum {
 public:
  AnalyticSpectrum(const NoiseParams& noise, bool exact);
  double operator()(double fx, double fy) const;
  // Angular average over the circle of radius fr: what a radially averaged periodogram
  // estimates. Isotropic layers use Eq. 13 directly (closed form).
  double radial(double fr) const;
  // operator() on the N x N grid of cell centres f = (f0 + (i + 0.5) df, f0 + (j + 0.5) df),
  // into out[j * N + i]: what an interactive spectrum view draws. Sector layers are the
  // expensive ones (hundreds to thousands of quadrature nodes per point); here each node
  // adds its |G|^2 only where one of its terms is above e^{-2 pi 9} of its peak (within
  // 3 a of +mu, of -mu, or, for the cross term, of 0; 12 a in exact mode), the same sum
  // as operator() up to those tails.
  void grid(double f0, double df, int N, float* out) const;

 private:
  struct Layer {
    double scale;   // weight^2 lambda E[W^2]
    double K, a;
    BandType type;
    double F0min, F0max, w0min, w0max;
    std::vector<double> envelope;  // E(q) table (exact mode), step dq
    double dq = 0.0;
  };
  double envelopeSpectrum(const Layer& L, double q) const;
  double kernelPower(const Layer& L, double fx, double fy, double F0, double w0) const;
  double layerSpectrum(const Layer& L, double fx, double fy) const;
  std::vector<Layer> layers_;
  bool exact_;
};

}  // namespace gabor
