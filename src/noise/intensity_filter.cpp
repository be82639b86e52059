#include "noise/intensity_filter.h"

#include <cmath>

namespace gabor {

double footprintMeanIntensity2(const std::vector<PlaneKernels>& groups, const Jacobian2& J, double sigma) {
  constexpr double kTwoPi = 6.283185307179586;
  double total = 0.0;
  for (std::size_t gi = 0; gi < groups.size(); ++gi)
    for (std::size_t gj = gi; gj < groups.size(); ++gj) {
      const PlaneKernels& A = groups[gi];
      const PlaneKernels& B = groups[gj];
      const double ai = M_PI * A.a * A.a, aj = M_PI * B.a * B.a, sum = ai + aj;
      const PixelFilter filter(std::sqrt(A.a * A.a + B.a * B.a), J, sigma);
      if (filter.killsAll()) continue;
      const double piA2 = M_PI * filter.a() * filter.a();
      for (std::size_t i = 0; i < A.amp.size(); ++i)
        for (std::size_t j = gi == gj ? i : 0; j < B.amp.size(); ++j) {
          const double dx = A.cx[i] - B.cx[j], dy = A.cy[i] - B.cy[j];
          const double mx = (ai * A.cx[i] + aj * B.cx[j]) / sum, my = (ai * A.cy[i] + aj * B.cy[j]) / sum;
          const double theta = kTwoPi * (A.fx[i] * (mx - A.cx[i]) + A.fy[i] * (my - A.cy[i])) -
                               kTwoPi * (B.fx[j] * (mx - B.cx[j]) + B.fy[j] * (my - B.cy[j])) + A.theta[i] - B.theta[j];
          double ux, uy, kScale;
          filter.apply(A.fx[i] - B.fx[j], A.fy[i] - B.fy[j], ux, uy, kScale);
          // The filtered product at the point (x = 0): centre m, so x - m = -m.
          const double v = A.amp[i] * B.amp[j] * std::exp(-ai * aj / sum * (dx * dx + dy * dy)) * kScale *
                           std::exp(-piA2 * (mx * mx + my * my)) * std::cos(-kTwoPi * (ux * mx + uy * my) + theta);
          // Pairs (i, j) and (j, i) are conjugates: the real part twice, the diagonal once.
          total += (gi == gj && i == j) ? v : 2.0 * v;
        }
    }
  return total;
}

}  // namespace gabor
