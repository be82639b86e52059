// libFuzzer target: the noise spec parser (config/noise_json.cpp) and the 2D noise it
// builds. Accepted specs are evaluated at a few points: parameters that pass validation
// must not make the noise crash, hang or return NaN.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "config/noise_json.h"
#include "noise/gabor_noise2d.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gabor::NoiseParams params;
  try {
    params = gt::config::parseNoiseSpec(gt::config::parseJsonText(text, "fuzz.json"));
  } catch (const gt::config::ConfigError&) {  // the config layer's errors, with JSON pointers
    return 0;
  }
  const gabor::GaborNoise2D noise(params);
  for (float p : {0.0f, 0.37f, -12.5f, 1000.25f}) {
    const float v = noise.evaluate(p, 0.5f * p + 3.0f);
    if (!std::isfinite(v)) std::abort();  // a finding: validated parameters gave NaN/Inf
  }
  return 0;
}
