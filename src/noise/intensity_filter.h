// The filtered intensity of Gabor noise's phasor (noise/phasor.h): the root of the
// footprint average of |z|^2, computed exactly. |z|^2 = sum_ij g_i conj(g_j) is a sum of
// products of complex Gabor kernels, and each product is again a Gabor kernel: for
// g_i(x) = A_i e^{-alpha_i |x - c_i|^2} e^{i (2 pi f_i.(x - c_i) + theta_i)} (alpha = pi a^2),
//   g_i conj(g_j) = A_i A_j e^{-alpha_i alpha_j / (alpha_i + alpha_j) |c_i - c_j|^2}
//                   e^{-(alpha_i + alpha_j) |x - m|^2} e^{i (2 pi (f_i - f_j).(x - m) + Theta_ij)},
//   m = (alpha_i c_i + alpha_j c_j) / (alpha_i + alpha_j),
//   Theta_ij = 2 pi f_i.(m - c_i) - 2 pi f_j.(m - c_j) + theta_i - theta_j,
// a kernel of bandwidth a'^2 = a_i^2 + a_j^2 and frequency f_i - f_j centred on m, which
// Eq. 20-23 filter exactly (the filter keeps its centre and its phase there). The cost is
// quadratic in the kernels that reach the point (~30^2 / 2 pairs), so only the intensity
// output pays it.
#pragma once
#include <vector>

#include "noise/filter.h"

namespace gabor {

// The kernels reaching a point, in its tangent plane (the frame of the footprint's
// Jacobian), centres relative to the point; all of bandwidth a.
struct PlaneKernels {
  double a = 0.0;
  std::vector<double> cx, cy, amp, fx, fy, theta;  // f in cycles per unit
  void add(double x, double y, double A, double u, double v, double t) {
    cx.push_back(x), cy.push_back(y), amp.push_back(A), fx.push_back(u), fy.push_back(v), theta.push_back(t);
  }
};

// The footprint (Gaussian pixel filter of width sigma pixels through J) average of
// |sum of all kernels|^2 at the point; sigma = 0 or a zero J: |z|^2 itself.
double footprintMeanIntensity2(const std::vector<PlaneKernels>& groups, const Jacobian2& J, double sigma);

// What footprintMeanIntensity2 misses: it sums the kernels within r of the point, but a
// wide footprint averages |z|^2 over points that kernels farther away reach too. In
// expectation over the impulses (cross terms vanish, E[w] = 0) a kernel centred at c
// adds to the footprint mean its own |g(x - c)|^2 averaged over the footprint x, so the
// kernels kept carry the fraction P(|x - y| < r) of E|z|^2, for x ~ the footprint and y
// ~ |g|^2 / int |g|^2. The expected rest, E|z|^2 (1 - P / P0) (P0: P with no footprint,
// so that nothing is added there), is what a layer adds. y is taken as a Gaussian of the
// truncated (and windowed) |g|^2's second moment.
struct IntensityProfile {
  double ez2 = 0.0;  // E|z|^2 of the layer: weight^2 lambda E[w^2] int |g|^2
  double s2 = 0.0;   // variance per axis of |g|^2 / int |g|^2
  double r = 0.0;    // the radius within which kernels are kept
  bool ball = false; // kept within a ball (solid noise) rather than a disc in the plane
  double kept0 = 1.0; // the fraction kept at a zero footprint
  // lambdaEW2: the layer's lambda E[w^2] (with the surface's E[(1 - |h|/r)^2] in it).
  static IntensityProfile of(double weight, double lambdaEW2, double K, double a, double r, bool window, bool ball);
  double missing(const Jacobian2& J, double sigma) const;
};

}  // namespace gabor
