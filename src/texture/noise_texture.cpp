#include "texture/noise_texture.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gt::tex {
namespace {

// A unit tangent for the noise's frame: the direction field projected onto the plane.
Vec3 fieldTangent(const NoiseTextureDesc& d, Vec3 n, Vec3 meshTangent) {
  auto project = [&](Vec3 v) { return v - gabor::dot(v, n) * n; };
  if (d.field == DirectionField::MeshTangent) {
    const Vec3 t = project(meshTangent);
    if (gabor::length(t) > 1e-4f && gabor::isFinite(t)) return gabor::normalize(t);
  }
  const Vec3 t = project(d.direction);
  if (gabor::length(t) > 1e-4f) return gabor::normalize(t);
  // The direction is (nearly) normal to the surface: any tangent; the noise there is
  // not oriented anyway (the projection of the field vanishes).
  const Vec3 helper = std::abs(n.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return gabor::normalize(project(helper));
}

}  // namespace

NoiseTexture::NoiseTexture(const NoiseTextureDesc& desc) : desc_(desc) {
  if (!std::isfinite(desc_.scale) || desc_.scale <= 0.0f)
    throw gabor::ParamError("/scale", "must be a positive finite number");
  if (!std::isfinite(desc_.filterWidth) || desc_.filterWidth < 0.0f)
    throw gabor::ParamError("/filter_width", "must be a non-negative finite number");
  if (!gabor::isFinite(desc_.direction) || gabor::length(desc_.direction) == 0.0f)
    throw gabor::ParamError("/direction", "must be a non-zero finite vector");
  desc_.direction = gabor::normalize(desc_.direction);
  if (desc_.kind != NoiseKind::Gabor && desc_.noise.output != gabor::NoiseOutput::Value)
    throw gabor::ParamError("/output", "only Gabor noise has phasor outputs (a sum of complex kernels)");
  if (desc_.filter && !gabor::filterable(desc_.noise.output)) throw gabor::ParamError("/output", gabor::phaseFilterRefusal());
  if (desc_.kind == NoiseKind::Perlin) {
    perlin_ = std::make_unique<gabor::PerlinNoise>(desc_.perlin);  // solid in either domain
    referenceVariance_ = perlin_->variance();
    return;
  }
  if (desc_.kind == NoiseKind::SparseConvolution) {
    sparse_ = std::make_unique<gabor::SparseConvolutionNoise>(desc_.sparse);  // solid in either domain
    referenceVariance_ = sparse_->variance();
    return;
  }
  if (desc_.kind == NoiseKind::Wavelet) {
    wavelet_ = std::make_unique<gabor::WaveletNoise>(desc_.wavelet);  // 3D in either domain
    wavelet_->tile3();  // build (or share) the tile now, not in the first render thread
    referenceVariance_ = wavelet_->variance();
    return;
  }
  switch (desc_.domain) {
    case NoiseDomain::Surface:
      surface_ = std::make_unique<gabor::SurfaceGaborNoise>(desc_.noise);
      referenceVariance_ = surface_->untruncatedVariance();
      break;
    case NoiseDomain::Solid:
      solid_ = std::make_unique<gabor::GaborNoise3D>(desc_.noise);
      solidIsotropic_ = true;
      for (const gabor::LayerParams& l : desc_.noise.layers)
        solidIsotropic_ = solidIsotropic_ && l.band.type == gabor::BandType::Isotropic;
      referenceVariance_ = solid_->sliceVariance(gabor::SurfacePoint{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {}, 0.0f);
      break;
  }
}

double NoiseTexture::variance() const {
  if (perlin_) return perlin_->variance();
  if (sparse_) return sparse_->variance();
  if (wavelet_) return wavelet_->variance();
  return surface_ ? surface_->variance() : solid_->variance();
}

double NoiseTexture::sigma() const { return std::sqrt(variance()); }

NoiseTexture::Where NoiseTexture::where(const ShadingPoint& sp) const {
  // The fields of the texture's space (world, object or rest).
  const bool object = desc_.space == NoiseSpace::Object, rest = desc_.space == NoiseSpace::Rest;
  auto pick = [&](const Vec3& w, const Vec3& o, const Vec3& r) { return rest ? r : object ? o : w; };
  const float s = desc_.scale;
  const Vec3 p = s * pick(sp.p, sp.pObject, sp.pRest);
  // The unit normal and the field's tangent are a pure function of the normal, the mesh
  // tangent and the field (kind, direction), as bits: each thread keeps its last (a
  // plane's samples ask for the same again; a normalise and a projection per sample were
  // ~2 % of the study's reference).
  struct Last {
    uint32_t in[10] = {};
    bool valid = false;
    Vec3 n, t;
  };
  thread_local Last last;
  const Vec3 nIn = pick(sp.n, sp.nObject, sp.nRest), tIn = pick(sp.tangent, sp.tangentObject, sp.tangentRest);
  uint32_t in[10];
  std::memcpy(in, &nIn, sizeof nIn);
  std::memcpy(in + 3, &tIn, sizeof tIn);
  std::memcpy(in + 6, &desc_.direction, sizeof desc_.direction);
  in[9] = uint32_t(desc_.field);
  if (!last.valid || std::memcmp(in, last.in, sizeof in) != 0) {
    last.n = gabor::normalize(nIn);
    last.t = fieldTangent(desc_, last.n, tIn);
    last.valid = true;
    std::memcpy(last.in, in, sizeof in);
  }
  Where w;
  w.fp = {s * pick(sp.dpdx, sp.dpdxObject, sp.dpdxRest), s * pick(sp.dpdy, sp.dpdyObject, sp.dpdyRest)};
  w.sigma = desc_.filter ? desc_.filterWidth : 0.0f;
  w.q = {p, last.n, last.t};
  return w;
}

float NoiseTexture::output(const ShadingPoint& sp) const {
  const gabor::NoiseOutput o = desc_.noise.output;
  const gabor::PhasorProfile prof = desc_.noise.profile;
  if (o == gabor::NoiseOutput::Value || !(surface_ || solid_)) return sample(sp, false, false).value;
  const Where w = where(sp);
  const bool filter = w.sigma > 0.0f && gabor::filterable(o);
  if (filter && o == gabor::NoiseOutput::Intensity)
    return float(surface_ ? surface_->filteredIntensity(w.q, w.fp, w.sigma) : solid_->filteredIntensity(w.q, w.fp, w.sigma));
  const gabor::Phasor z = surface_ ? surface_->evaluatePhasor(w.q) : solid_->evaluatePhasor(w.q.p);
  if (!filter) return gabor::outputOf(z, o, prof);
  const gabor::Phasor zf = surface_ ? surface_->evaluatePhasor(w.q, &w.fp, w.sigma)
                                    : solid_->evaluatePhasorFiltered(w.q, w.fp, w.sigma);
  return gabor::filteredOutputOf(z, zf, o, prof);
}

NoiseSample NoiseTexture::sample(const ShadingPoint& sp, bool wantRemoved, bool wantGradient) const {
  NoiseSample out;
  const bool object = desc_.space == NoiseSpace::Object, rest = desc_.space == NoiseSpace::Rest;
  const float s = desc_.scale;
  const Where w = where(sp);
  const Vec3 p = w.q.p, n = w.q.n;
  const gabor::Footprint& fp = w.fp;
  const float sigma = w.sigma;
  const gabor::SurfacePoint& q = w.q;
  if (perlin_) {
    // pbrt-v4's clamping: fewer octaves for larger footprints; no footprint, all of them.
    const double octaves = perlin_->octaveCount(fp, sigma);
    Vec3 g;
    out.value = perlin_->fractal3(p, octaves, wantGradient ? &g : nullptr);
    if (wantGradient) out.gradient = s * (g - gabor::dot(g, n) * n);  // along the surface
    if (wantRemoved && sigma > 0.0f)
      out.removedVariance = float(std::max(0.0, referenceVariance_ - perlin_->clampedVariance(octaves)));
  } else if (sparse_) {
    const float w = sparse_->fadeWeight(fp, sigma);
    Vec3 g;
    out.value = sparse_->evaluateFiltered(p, fp, sigma, wantGradient ? &g : nullptr);
    if (wantGradient) out.gradient = s * (g - gabor::dot(g, n) * n);  // along the surface
    if (wantRemoved && sigma > 0.0f) out.removedVariance = float(referenceVariance_ * (1.0 - double(w) * w));
  } else if (wavelet_) {
    // Bands finer than the footprint dropped; the projection along the shading normal
    // keeps the surface noise band-limited (a plain slice would not be).
    const double bands = wavelet_->bandCount(fp, sigma);
    Vec3 g;
    out.value = desc_.wavelet.projected ? wavelet_->bandsProjected(p, n, bands, wantGradient ? &g : nullptr)
                                        : wavelet_->bands3(p, bands, wantGradient ? &g : nullptr);
    if (wantGradient) out.gradient = s * (g - gabor::dot(g, n) * n);  // along the surface
    if (wantRemoved && sigma > 0.0f)
      out.removedVariance = float(std::max(0.0, referenceVariance_ - wavelet_->clampedVariance(bands)));
  } else if (surface_) {
    if (wantGradient) {
      // One pass: the value and the gradient of the same (filtered) kernels.
      const gabor::SurfaceValueGrad vg = surface_->evaluateGrad(q, sigma > 0.0f ? &fp : nullptr, sigma);
      out.value = vg.value;
      out.gradient = s * vg.gradient;
    } else if (wantRemoved && sigma > 0.0f) {
      double filtered;  // from the value's own pass: its filters are built once
      out.value = surface_->evaluateFiltered(q, fp, sigma, filtered);
      out.removedVariance = float(std::max(0.0, referenceVariance_ - filtered));
    } else {
      out.value = sigma > 0.0f ? surface_->evaluateFiltered(q, fp, sigma) : surface_->evaluate(q);
    }
    if (wantGradient && wantRemoved && sigma > 0.0f)
      out.removedVariance = float(std::max(0.0, referenceVariance_ - surface_->filteredVariance(q, fp, sigma)));
  } else {
    double filtered = 0.0;  // the slice variance, from the value's own pass when asked for
    const bool fused = wantRemoved && sigma > 0.0f;
    out.value = fused ? solid_->evaluateFiltered(q, fp, sigma, filtered)
                      : sigma > 0.0f ? solid_->evaluateFiltered(q, fp, sigma) : solid_->evaluate(q.p);
    if (wantGradient) {
      Vec3 g;
      solid_->evaluateGrad(q.p, g);
      out.gradient = s * (g - gabor::dot(g, n) * n);  // along the surface
    }
    if (wantRemoved && sigma > 0.0f) {
      // The unfiltered slice's variance depends on n only for oriented bands.
      const double unfiltered = solidIsotropic_ ? referenceVariance_ : solid_->sliceVariance(q, {}, 0.0f);
      out.removedVariance = float(std::max(0.0, unfiltered - filtered));
    }
  }
  if ((object || rest) && wantGradient) {
    const float* M = rest ? sp.restGradientToWorld : sp.gradientToWorld;
    const Vec3 g = out.gradient;
    out.gradient = Vec3{M[0] * g.x + M[1] * g.y + M[2] * g.z, M[3] * g.x + M[4] * g.y + M[5] * g.z,
                        M[6] * g.x + M[7] * g.y + M[8] * g.z};
  }
  return out;
}

}  // namespace gt::tex
