// A noise placed on surfaces: which noise (Gabor: setup-free surface or solid; or a
// comparison noise, Perlin, sparse convolution or wavelet, always 3D), in
// which space (world, or object so it moves with the object), at what scale, oriented by
// which direction field, filtered or not (Sec. 5.2). Renderers hand it a ShadingPoint
// and get the noise value, the variance the filter removed (for colour-map
// prefiltering) and the gradient (for bump mapping).
#pragma once
#include <memory>

#include "noise/gabor_noise3d.h"
#include "noise/params.h"
#include "noise/perlin_noise.h"
#include "noise/sparse_convolution_noise.h"
#include "noise/wavelet_noise.h"
#include "noise/surface_noise.h"
#include "noise/vec3.h"

namespace gt::tex {

using gabor::Vec3;

// Everything a texture reads at a hit, in three spaces. Object-space fields are the
// world ones mapped by the inverse of the shape's transform (normals by its transpose).
// Rest-space fields are the same point on the undeformed surface of a deforming mesh
// (its rest pose, object space); for anything that does not deform they equal the
// object ones. Fields of a space no texture uses may be left equal to the world ones.
struct ShadingPoint {
  Vec3 p, n;            // world position, unit smooth shading normal
  Vec3 pObject, nObject;
  Vec3 pRest, nRest;
  Vec3 tangent;         // unit tangent from the mesh (glTF TANGENT or dp/du), or zero
  Vec3 tangentObject, tangentRest;
  Vec3 dpdx, dpdy;      // pixel footprint (ray differentials), world
  Vec3 dpdxObject, dpdyObject;
  Vec3 dpdxRest, dpdyRest;
  // Map an object-space (rest-space) gradient, a covector, to world space: the transpose
  // of the world-to-object (world-to-rest) linear map, row-major. Identity for world use.
  float gradientToWorld[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  float restGradientToWorld[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
};

enum class NoiseDomain : uint8_t {
  Surface,  // setup-free surface noise (Sec. 5.1)
  Solid,    // 3D noise, filtered on the tangent-plane slice
};
// World: the surface slides through fixed noise. Object: noise moves with the shape's
// transform. Rest: noise is evaluated on the undeformed mesh, so it sticks to a
// deforming surface (equal to Object for shapes that do not deform).
enum class NoiseSpace : uint8_t { World, Object, Rest };
enum class DirectionField : uint8_t {
  Global,       // a fixed direction projected onto the tangent plane
  MeshTangent,  // the mesh's tangents (glTF TANGENT, or from uvs); Global where absent
};

// The image-space filter width sigma (pixels) of Eq. 17. 0.5 keeps |F|^2 at Nyquist
// (0.5 cycles/pixel) at exp(-pi^2 sigma^2) = 8.5 %: aliasing suppressed, detail below
// Nyquist kept; docs/FILTERING.md measures the choice against other widths.
constexpr float kDefaultFilterWidth = 0.5f;

// Which noise a texture evaluates. Perlin and sparse convolution are the comparison
// noises of docs/NOISE.md, both the 3D noise at the hit position for either domain:
// Perlin "filtered" by pbrt-v4's octave clamping from the footprint instead of Eq. 20-23,
// sparse convolution faded to its mean as the footprint outgrows its kernel. Wavelet
// noise (Cook & DeRose 2005) is the 3D noise projected onto the surface's tangent plane
// ("projected": true, the paper's Sec. 3.3) or the plain 3D noise at the hit, filtered by
// dropping the bands finer than the footprint (band-limited, so a true low-pass).
enum class NoiseKind : uint8_t { Gabor, Perlin, SparseConvolution, Wavelet };

struct NoiseTextureDesc {
  NoiseKind kind = NoiseKind::Gabor;
  gabor::NoiseParams noise;     // kind Gabor
  gabor::PerlinParams perlin;   // kind Perlin
  gabor::SparseConvolutionParams sparse;  // kind SparseConvolution
  gabor::WaveletParams wavelet;           // kind Wavelet
  NoiseDomain domain = NoiseDomain::Surface;
  NoiseSpace space = NoiseSpace::World;
  float scale = 1.0f;           // noise coordinates = position * scale
  DirectionField field = DirectionField::Global;
  Vec3 direction{1, 0, 0};      // for DirectionField::Global
  bool filter = true;
  float filterWidth = kDefaultFilterWidth;
};

struct NoiseSample {
  float value = 0.0f;
  float removedVariance = 0.0f;  // variance the filter removed at this footprint, >= 0
  Vec3 gradient;                 // d(value)/d(world position) along the surface
};

class NoiseTexture {
 public:
  // Throws gabor::ParamError for invalid noise parameters, a phasor output of a
  // comparison noise, or a filtered phase output.
  explicit NoiseTexture(const NoiseTextureDesc& desc);

  // `wantRemoved`: also compute the removed variance (costs a few filtered-energy
  // evaluations); `wantGradient`: the gradient (for bumps). Surface noise computes value
  // and gradient in one pass, of the filtered kernels when the texture filters, so a
  // bump fades out with the noise; solid noise's gradient is the unfiltered 3D one.
  // Perlin: the value, gradient and removed variance of the octave-clamped sum
  // (PerlinNoise::octaveCount of the footprint; filter_width sigma scales it, 0.5 being
  // pbrt-v4's rule), so its bump fades out with its octaves too. Sparse convolution:
  // value and gradient times the footprint fade, removed variance 1 - fade^2. Wavelet:
  // the bands kept by WaveletNoise::bandCount of the footprint, projected along the
  // shading normal when the spec says so; removed variance 1 - the kept bands' share.
  NoiseSample sample(const ShadingPoint& sp, bool wantRemoved, bool wantGradient) const;

  // The spec's output (gabor::NoiseOutput, noise/phasor.h) at the hit: the value (as
  // sample()), or for Gabor noise the phase, intensity or phasor profile of the sum of
  // complex kernels, filtered as phasor.h defines (the phase is never filtered: the
  // constructor refuses a filtered phase). A filtered phasor profile costs two phasor
  // evaluations (unfiltered and filtered: the attenuation is their ratio); a filtered
  // intensity a sum over pairs of the kernels reaching the point (intensity_filter.h).
  float output(const ShadingPoint& sp) const;

  double variance() const;  // unfiltered, analytic (of the value)
  double sigma() const;
  const NoiseTextureDesc& desc() const { return desc_; }

 private:
  struct Where {  // the hit in noise coordinates, with footprint and filter width (0: none)
    gabor::SurfacePoint q;
    gabor::Footprint fp;
    float sigma = 0.0f;
  };
  Where where(const ShadingPoint& sp) const;

  NoiseTextureDesc desc_;
  std::unique_ptr<gabor::SurfaceGaborNoise> surface_;
  std::unique_ptr<gabor::GaborNoise3D> solid_;
  std::unique_ptr<gabor::PerlinNoise> perlin_;
  std::unique_ptr<gabor::SparseConvolutionNoise> sparse_;
  std::unique_ptr<gabor::WaveletNoise> wavelet_;
  double referenceVariance_ = 0.0;  // untruncated: what filtered variances are compared to
  bool solidIsotropic_ = false;     // every solid layer isotropic: the unfiltered slice variance is constant
};

}  // namespace gt::tex
