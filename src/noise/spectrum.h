// Analytic moments and power spectra of Gabor noise (Eq. 4, 5, 7, 9, 10, 12-14).
// Closed forms where the paper gives them; numeric integration for truncated or
// windowed kernels and for annular sectors, where no closed form exists.
#pragma once
#include "noise/params.h"

namespace gabor {

// Truncation radius where the envelope falls to `cutoff` of K (Sec. 4):
// r = sqrt(-ln(cutoff) / pi) / a.
double truncationRadius(double a, double cutoff);

// Impulse density lambda (per unit area) and E[W^2] actually used by a layer in a mode.
struct Density {
  double lambda;
  double meanSquareWeight;
};
Density layerDensity(const LayerParams& layer, const NoiseParams& noise);

// Energy of one Gabor kernel, integral of g^2 over the plane.
// Eq. 9's closed form: K^2 / (4 a^2) (1 + exp(-2 pi F0^2 / a^2)), untruncated.
double kernelEnergyUntruncated(double K, double a, double F0);
// Exact energy of the kernel cut at radius r, optionally times the C1 window:
// pi K^2 int_0^r e^{-2 pi a^2 rho^2} w(rho)^2 (1 + J0(4 pi F0 rho)) rho d rho.
double kernelEnergy(double K, double a, double F0, double radius, bool window);

// Variance of one layer (unweighted) and of the whole noise (sum of weight^2 sigma^2).
double layerVariance(const LayerParams& layer, const NoiseParams& noise);
double noiseVariance(const NoiseParams& noise);

// Power spectrum S(fx, fy) of the whole noise (Eq. 10, 12, averaged over the band's
// parameter distribution; layers add as weight^2 S). `exact` uses the truncated or
// windowed kernel's spectrum (numeric Hankel transform); otherwise the Gaussian closed form.
double powerSpectrum(const NoiseParams& noise, double fx, double fy, bool exact = false);

// Angular average of S over the circle of radius fr (what a radially averaged
// periodogram estimates). For isotropic bands this is Eq. 13.
double radialPowerSpectrum(const NoiseParams& noise, double fr, bool exact = false);

// Eq. 13 and its approximation Eq. 14 for one isotropic layer (times lambda E[W^2]).
double isotropicSpectrumEq13(double lambdaEW2, double K, double a, double F0, double fr);
double isotropicSpectrumEq14(double lambdaEW2, double K, double a, double F0, double fr);

}  // namespace gabor
