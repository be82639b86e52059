// Parameters of a Gabor noise: spectral bands (Sec. 2.4, 3.1, 3.2), their linear
// combination (Sec. 3.3), the evaluation mode and the seeding. Plain data, validated by
// validate() with JSON-pointer-style field paths so every front end reports alike.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gabor {

enum class BandType : uint8_t {
  Anisotropic,  // fixed F0, w0 (Eq. 8)
  Isotropic,    // fixed F0, w0 uniform on [0, 2pi) per impulse (Eq. 11)
  Sector,       // F0 uniform on [F0min, F0max), w0 uniform on [w0min, w0max) (Sec. 3.2)
};

enum class EvalMode : uint8_t {
  Classic,  // the paper exactly: Poisson count per cell, weights U[-1, 1], hard cut-off
  Fast,     // Tavernier et al. 2019: fixed count per cell, weights +-1, optional C1 window
};

// What a Gabor noise outputs (Tricard et al. 2019, Sec. 3): the sum of complex kernels
// z = sum w K e^{-pi a^2 |x - x_i|^2} e^{i 2 pi F_i.(x - x_i)} (noise/phasor.h) gives
// the paper's noise as its real part (Eq. 8), the phase arg z and the intensity |z|;
// "phasor" is a periodic profile of the phase, a pattern of constant contrast.
enum class NoiseOutput : uint8_t { Value, Phase, Intensity, Phasor };
// The phasor output's profile of the phase phi in (-pi, pi]: sin(phi); the square wave
// sign(sin phi); the saw phi / pi. All three lie in [-1, 1] with mean 0.
enum class PhasorProfile : uint8_t { Sine, Square, Saw };

struct Band {
  BandType type = BandType::Anisotropic;
  float F0min = 0.0625f, F0max = 0.0625f;  // cycles per unit length
  float w0min = 0.785398163f, w0max = 0.785398163f;  // radians
  // Solid (3D) noise only: polar angle of the frequency direction from +z, so that
  // mu = F0 (sin th cos w0, sin th sin w0, cos th). The default pi/2 lies in the xy
  // plane, where a 3D anisotropic noise sliced by z = const looks like its 2D namesake.
  // Sectors draw cos(th) uniformly between cos(th0max) and cos(th0min) (uniform on
  // the sphere's zone); isotropic solid noise draws directions uniformly on the sphere.
  float th0min = 1.570796327f, th0max = 1.570796327f;

  static Band anisotropic(float F0, float w0) { return {BandType::Anisotropic, F0, F0, w0, w0}; }
  static Band isotropic(float F0) { return {BandType::Isotropic, F0, F0, 0.0f, 6.283185307f}; }
  static Band sector(float F0lo, float F0hi, float w0lo, float w0hi) {
    return {BandType::Sector, F0lo, F0hi, w0lo, w0hi};
  }
};

struct LayerParams {
  float weight = 1.0f;     // coefficient in the linear combination
  float K = 1.0f;          // kernel magnitude (Eq. 6)
  float a = 0.05f;         // envelope width / bandwidth (Eq. 6)
  float impulses = 64.0f;  // expected impulses per kernel area pi r^2 (Sec. 4)
  Band band;
};

struct NoiseParams {
  std::vector<LayerParams> layers = std::vector<LayerParams>(1);  // one default layer (not an initializer list: GCC 12 warns falsely)
  EvalMode mode = EvalMode::Classic;
  uint32_t seed = 0;       // global seed offset o (Sec. 4); each layer derives its own
  uint32_t period = 0;     // periodic seeding with this many cells per tile (Eq. 16); 0 = off
  float tileSize = 0.0f;   // alternative to period: exact spatial period in units; 0 = off
  float cutoff = 0.05f;    // envelope value (relative to K) at the truncation radius
  bool window = false;     // fast mode: C1 window (1 - d^2/r^2)^2 on the envelope
  bool stratified = false; // fast mode: impulses jittered on an m x m grid in each cell
  NoiseOutput output = NoiseOutput::Value;
  PhasorProfile profile = PhasorProfile::Sine;  // output Phasor only
};

// Thrown for invalid parameters; `field` is a JSON pointer such as "/layers/0/a".
class ParamError : public std::invalid_argument {
 public:
  ParamError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Throws ParamError for NaN/inf, non-positive sizes, empty ranges, absurd densities.
void validate(const NoiseParams& params);

const char* toString(BandType t);
const char* toString(EvalMode m);
const char* toString(NoiseOutput o);
const char* toString(PhasorProfile p);

}  // namespace gabor
