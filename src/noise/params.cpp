#include "noise/params.h"

#include "noise/spectrum.h"

#include <cmath>
#include <sstream>

namespace gabor {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void requirePositive(const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) throw ParamError(field, "must be a positive finite number, got " + fmt(v));
}
void requireNonNegative(const std::string& field, double v) {
  if (!std::isfinite(v) || v < 0.0) throw ParamError(field, "must be a non-negative finite number, got " + fmt(v));
}
void requireFinite(const std::string& field, double v) {
  if (!std::isfinite(v)) throw ParamError(field, "must be a finite number, got " + fmt(v));
}

// Limits that keep the evaluation bounded. Beyond them a noise is either meaningless or
// would take minutes per pixel, so we refuse rather than hang.
constexpr double kMaxImpulses = 2000.0;     // per kernel area (the paper uses 16 to 100)
constexpr double kMinA = 1e-6, kMaxA = 1e6; // bandwidth in 1/units
constexpr uint32_t kMaxPeriod = 1u << 16;   // cells per tile side; seeds are 32-bit

void validateLayer(const LayerParams& l, const std::string& at) {
  requireFinite(at + "/weight", l.weight);
  requirePositive(at + "/K", l.K);
  requirePositive(at + "/a", l.a);
  if (l.a < kMinA || l.a > kMaxA)
    throw ParamError(at + "/a", "must lie in [" + fmt(kMinA) + ", " + fmt(kMaxA) + "], got " + fmt(l.a));
  requirePositive(at + "/impulses", l.impulses);
  if (l.impulses > kMaxImpulses)
    throw ParamError(at + "/impulses", "at most " + fmt(kMaxImpulses) + " impulses per kernel, got " + fmt(l.impulses));
  const Band& b = l.band;
  requireNonNegative(at + "/F0", b.F0min);
  requireNonNegative(at + "/F0", b.F0max);
  requireFinite(at + "/omega0", b.w0min);
  requireFinite(at + "/omega0", b.w0max);
  if (b.F0max < b.F0min) throw ParamError(at + "/F0", "range is empty: max " + fmt(b.F0max) + " < min " + fmt(b.F0min));
  if (b.w0max < b.w0min) throw ParamError(at + "/omega0", "range is empty: max " + fmt(b.w0max) + " < min " + fmt(b.w0min));
  requireFinite(at + "/theta0", b.th0min);
  requireFinite(at + "/theta0", b.th0max);
  if (b.th0max < b.th0min || b.th0min < 0.0f || b.th0max > float(M_PI) + 1e-6f)
    throw ParamError(at + "/theta0", "must satisfy 0 <= min <= max <= pi, got [" + fmt(b.th0min) + ", " + fmt(b.th0max) + "]");
  if (b.w0max - b.w0min > 2.0 * M_PI + 1e-5)
    throw ParamError(at + "/omega0", "range wider than 2 pi: " + fmt(b.w0max - b.w0min));
  // Frequencies beyond a cycles per envelope width are still valid noise, but F0 * r must
  // stay small enough for the float phase; 1e5 cycles across a kernel is far past useful.
  if (b.F0max / l.a > 1e5) throw ParamError(at + "/F0", "absurdly high for a = " + fmt(l.a) + ": " + fmt(b.F0max));
}

}  // namespace

void validate(const NoiseParams& p) {
  if (p.layers.empty()) throw ParamError("/layers", "at least one layer is required");
  if (p.layers.size() > 64) throw ParamError("/layers", "at most 64 layers, got " + fmt(double(p.layers.size())));
  for (std::size_t i = 0; i < p.layers.size(); ++i) validateLayer(p.layers[i], "/layers/" + std::to_string(i));
  if (!std::isfinite(p.cutoff) || p.cutoff <= 0.0f || p.cutoff >= 1.0f)
    throw ParamError("/cutoff", "must lie strictly between 0 and 1, got " + fmt(p.cutoff));
  if (p.cutoff < 1e-12f) throw ParamError("/cutoff", "below 1e-12 the kernel radius is needlessly large");
  if (p.period > kMaxPeriod) throw ParamError("/period", "at most " + fmt(kMaxPeriod) + " cells, got " + fmt(p.period));
  requireNonNegative("/tile_size", p.tileSize);
  if (p.tileSize > 0.0f && p.period > 0) throw ParamError("/tile_size", "give either period or tile_size, not both");
  if (p.mode == EvalMode::Classic && (p.window || p.stratified))
    throw ParamError(p.window ? "/window" : "/stratified", "only available in fast mode");
  if (p.output != NoiseOutput::Phasor && p.profile != PhasorProfile::Sine)
    throw ParamError("/profile", "only for output \"phasor\" (this spec's output is \"" +
                                     std::string(toString(p.output)) + "\")");
  // The impulse grid of each layer (cells per tile, impulses per cell): refused here, by
  // the parsers, rather than later by a noise constructor (fuzzing found the gap).
  for (std::size_t i = 0; i < p.layers.size(); ++i) layerGrid(p.layers[i], p, i);
}

const char* toString(BandType t) {
  switch (t) {
    case BandType::Anisotropic: return "anisotropic";
    case BandType::Isotropic: return "isotropic";
    case BandType::Sector: return "sector";
  }
  return "?";
}

const char* toString(EvalMode m) { return m == EvalMode::Classic ? "classic" : "fast"; }

const char* toString(NoiseOutput o) {
  switch (o) {
    case NoiseOutput::Value: return "value";
    case NoiseOutput::Phase: return "phase";
    case NoiseOutput::Intensity: return "intensity";
    case NoiseOutput::Phasor: return "phasor";
  }
  return "?";
}

const char* toString(PhasorProfile p) {
  switch (p) {
    case PhasorProfile::Sine: return "sine";
    case PhasorProfile::Square: return "square";
    case PhasorProfile::Saw: return "saw";
  }
  return "?";
}

}  // namespace gabor
