#include "noise/phasor.h"

#include <algorithm>
#include <cmath>

namespace gabor {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }  // standard normal CDF

// Fourier series of the profiles, harmonic k damped by exp(-k^2 s^2 / 2):
// sign(sin x) = 4/pi sum_{k odd} sin(kx)/k; x/pi = 2/pi sum_k (-1)^{k+1} sin(kx)/k.
double fourierProfile(double phi, double s, PhasorProfile p) {
  double sum = 0.0;
  for (int k = 1; k <= 64; ++k) {
    const double damp = std::exp(-0.5 * double(k) * k * s * s);
    if (damp < 1e-12) break;
    if (p == PhasorProfile::Square) {
      if (k % 2 == 1) sum += 4.0 / kPi * damp * std::sin(k * phi) / k;
    } else {
      sum += 2.0 / kPi * (k % 2 == 1 ? 1.0 : -1.0) * damp * std::sin(k * phi) / k;
    }
  }
  return sum;
}

}  // namespace

bool filterable(NoiseOutput o) { return o != NoiseOutput::Phase; }

std::string phaseFilterRefusal() {
  return "the phase output cannot be filtered: a wrapped angle has no footprint average (averaging across "
         "its jump from pi to -pi gives angles that occur nowhere); set \"filter\": false, or use \"output\": "
         "\"phasor\" with \"profile\": \"saw\", the same field as phi / pi, which filters";
}

float phaseOf(Phasor z) { return (z.re == 0.0f && z.im == 0.0f) ? 0.0f : std::atan2(z.im, z.re); }

float profileOf(float phi, PhasorProfile p) {
  switch (p) {
    case PhasorProfile::Sine: return std::sin(phi);
    case PhasorProfile::Square: return phi > 0.0f && phi < float(kPi) ? 1.0f : phi == 0.0f || phi >= float(kPi) ? 0.0f : -1.0f;
    case PhasorProfile::Saw: return phi / float(kPi);
  }
  return 0.0f;
}

double blurredProfile(double phi, double s, PhasorProfile p) {
  if (!(s > 0.0)) return profileOf(float(phi), p);
  if (p == PhasorProfile::Sine) return std::exp(-0.5 * s * s) * std::sin(phi);
  if (s > 1.0) return fourierProfile(phi, s, p);
  // s <= 1: every jump within 8 s + 2 pi of phi contributes a Phi term; further ones are
  // below 1e-15.
  if (p == PhasorProfile::Square) {
    // +1 on (2 pi n, 2 pi n + pi), -1 on (2 pi n + pi, 2 pi n + 2 pi):
    // E = sum_n 2 Phi((pi (2n+1) - phi)/s) - Phi((2 pi n - phi)/s) - Phi((2 pi (n+1) - phi)/s).
    double e = 0.0;
    for (int n = -3; n <= 2; ++n)
      e += 2.0 * Phi((kPi * (2 * n + 1) - phi) / s) - Phi((2.0 * kPi * n - phi) / s) -
           Phi((2.0 * kPi * (n + 1) - phi) / s);
    return e;
  }
  // Saw: x / pi - 2 floor((x + pi) / (2 pi)); for Y ~ N(mu, tau^2),
  // E[floor Y] = sum_{m >= 1} Phi((mu - m) / tau) - sum_{m <= 0} Phi((m - mu) / tau).
  const double mu = (phi + kPi) / (2.0 * kPi), tau = s / (2.0 * kPi);
  double f = 0.0;
  for (int m = 1; m <= 4; ++m) f += Phi((mu - m) / tau);
  for (int m = 0; m >= -3; --m) f -= Phi((m - mu) / tau);
  return phi / kPi - 2.0 * f;
}

float outputOf(Phasor z, NoiseOutput o, PhasorProfile p) {
  switch (o) {
    case NoiseOutput::Value: return z.re;
    case NoiseOutput::Phase: return phaseOf(z);
    case NoiseOutput::Intensity: return std::hypot(z.re, z.im);
    case NoiseOutput::Phasor: return profileOf(phaseOf(z), p);
  }
  return z.re;
}

float filteredOutputOf(Phasor z, Phasor zf, NoiseOutput o, PhasorProfile p) {
  switch (o) {
    case NoiseOutput::Value: return zf.re;
    case NoiseOutput::Phase: return phaseOf(z);
    case NoiseOutput::Intensity: return std::hypot(zf.re, zf.im);  // callers use filteredIntensity
    case NoiseOutput::Phasor: {
      const double a = std::hypot(double(z.re), double(z.im)), af = std::hypot(double(zf.re), double(zf.im));
      if (!(a > 0.0) || !(af > 0.0)) return 0.0f;  // no phase here: the profiles' mean
      const double att = af / a;
      const double s = att >= 1.0 ? 0.0 : std::sqrt(-2.0 * std::log(att));
      return float(blurredProfile(phaseOf(zf), s, p));
    }
  }
  return zf.re;
}

OutputMoments outputMoments(NoiseOutput o, PhasorProfile p, double sigma2) {
  switch (o) {
    case NoiseOutput::Value: return {0.0, sigma2};
    case NoiseOutput::Phase: return {0.0, kPi * kPi / 3.0};
    case NoiseOutput::Intensity: return {std::sqrt(kPi * sigma2 / 2.0), (4.0 - kPi) / 2.0 * sigma2};
    case NoiseOutput::Phasor:
      return {0.0, p == PhasorProfile::Sine ? 0.5 : p == PhasorProfile::Square ? 1.0 : 1.0 / 3.0};
  }
  return {};
}

}  // namespace gabor
