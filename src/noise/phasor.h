// Phasor outputs of Gabor noise (Tricard et al. 2019, "Procedural phasor noise", Sec. 3):
// the sum of complex Gabor kernels
//   z(x) = sum_i w_i K e^{-pi a^2 |x - x_i|^2} e^{i 2 pi F_i.(x - x_i)}
// has the paper's noise (Eq. 8) as its real part; its argument is the phase field and its
// modulus the intensity (the local amplitude of the oscillation). A periodic profile of the
// phase gives oscillations of constant contrast (phasor noise).
//
// Filtering (Sec. 5.2 extended to these outputs). The filtered kernels of Eq. 20-23 are
// the kernels convolved with the footprint's Gaussian, and convolution is linear, so the
// filtered phasor z_f is the footprint average of z; its real part is the filtered value.
// The other outputs are nonlinear in z and are defined as follows:
// - intensity: the root of the footprint average of |z|^2, computed exactly
//   (intensity_filter.h: pairs of kernels are kernels). Exact where the intensity is
//   constant over the footprint; as the footprint grows it tends to the RMS intensity
//   sqrt(E|z|^2), 1 / 0.886 of the mean intensity (Rayleigh).
// - phasor: a locally plane wave z = A e^{i phi} is attenuated by the footprint's Gaussian
//   by exactly exp(-s^2 / 2), s^2 the variance of the phase over the footprint. We measure
//   that attenuation at the point, |z_f| / |z|, and return the profile of the filtered
//   phase arg z_f averaged over phi + s Z, Z ~ N(0, 1) (blurredProfile: harmonic k
//   attenuated by exp(-k^2 s^2 / 2)). docs/NOISE.md measures it against footprint averages.
// - phase: not filtered. A wrapped angle has no footprint average (averaging across the
//   jump from pi to -pi gives angles that occur nowhere); filtering it is refused, and
//   the phasor output with the saw profile (phi / pi, the same field) is its filtered twin.
#pragma once
#include <string>

#include "noise/params.h"

namespace gabor {

struct Phasor {
  float re = 0.0f, im = 0.0f;
};

// Whether an output can be filtered (everything but the phase), and the message that
// refuses it otherwise.
bool filterable(NoiseOutput o);
std::string phaseFilterRefusal();

// The phase in (-pi, pi] (0 where z = 0).
float phaseOf(Phasor z);
// The profile at phase phi in (-pi, pi]: sin(phi), sign(sin phi), or phi / pi.
float profileOf(float phi, PhasorProfile p);
// E[profile(phi + s Z)], Z ~ N(0, 1): closed form by erf over the profile's jumps for
// s <= 1, its Fourier series (harmonic k times exp(-k^2 s^2 / 2)) above. s = 0: profileOf.
double blurredProfile(double phi, double s, PhasorProfile p);
// The unfiltered output of z.
float outputOf(Phasor z, NoiseOutput o, PhasorProfile p);
// The filtered value or phasor profile: z the unfiltered phasor at the point, zf the
// filtered one. Phase is refused by the parsers (filterable); given here it returns the
// unfiltered phase. Intensity needs more than z and zf: SurfaceGaborNoise and
// GaborNoise3D::filteredIntensity; given here it returns |zf|.
float filteredOutputOf(Phasor z, Phasor zf, NoiseOutput o, PhasorProfile p);

// Mean and variance of each output of an unfiltered noise whose real and imaginary parts
// each have variance sigma2 and are uncorrelated (E[Re Im] = 0 by the odd symmetry of the
// sine kernel), in the Gaussian limit: value N(0, sigma2); phase uniform on (-pi, pi];
// intensity Rayleigh; phasor profiles of a uniform phase. (The imaginary part's energy
// lacks the kernel's DC term, e^{-2 pi F0^2 / a^2} of the real part's: negligible above
// F0 ~ a, as in every band the paper shows.)
struct OutputMoments {
  double mean = 0.0, variance = 0.0;
};
OutputMoments outputMoments(NoiseOutput o, PhasorProfile p, double sigma2);

}  // namespace gabor
