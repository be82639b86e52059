// Noise specs as strict JSON (format: docs/NOISE_FORMAT.md) <-> gabor::NoiseParams.
// Strict: unknown keys, wrong types, duplicate keys and out-of-range values are errors,
// each reported as "<json pointer>: <what is wrong>" so scenes embedding a spec can say
// exactly where the problem is.
#pragma once
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "noise/params.h"

namespace gt::config {

class ConfigError : public std::runtime_error {
 public:
  // `pointer` is the JSON pointer of the offending value ("" for a whole document).
  ConfigError(std::string pointer, const std::string& message)
      : std::runtime_error(message), pointer_(std::move(pointer)) {}
  const std::string& pointer() const { return pointer_; }

 private:
  std::string pointer_;
};

// Parses and validates (gabor::validate) a spec. Every pointer in an error message starts
// with `pointerPrefix` (e.g. "/objects/2/noise" when a scene embeds the spec). A spec
// without "mode" gets `defaultMode`.
gabor::NoiseParams parseNoiseSpec(const nlohmann::json& spec, const std::string& pointerPrefix = "",
                                  gabor::EvalMode defaultMode = gabor::EvalMode::Classic);

// The mode of a scene's noise when its spec does not say: fast, which `gabortrace study
// modes` measured 5-17x faster than classic at equal Gaussianity (docs/NOISE.md). The
// `noise` command and bare specs keep the paper's classic mode.
constexpr gabor::EvalMode kSceneDefaultMode = gabor::EvalMode::Fast;

// Parses JSON text strictly (duplicate keys are errors). `source` names the text in
// messages: "<source>:<line>:<column>: syntax error: ...".
nlohmann::json parseJsonText(const std::string& text, const std::string& source);

// Reads a JSON file ("cannot open '<path>'" if it cannot be read).
nlohmann::json readJsonFile(const std::string& path);

// readJsonFile + parseNoiseSpec; errors are prefixed with the path: "noise.json: /a: ...".
gabor::NoiseParams loadNoiseSpecFile(const std::string& path);

// Canonical form: every key, always a "layers" array, floats in their shortest decimal
// form. parseNoiseSpec(toJson(p)) == p.
nlohmann::json toJson(const gabor::NoiseParams& params);

// The double whose shortest decimal form reads back as exactly `f`, so canonical JSON
// shows 0.05, not 0.05000000074505806 (every spec's toJson uses it).
double asDouble(float f);

// Escapes a key for use in a JSON pointer ("~" -> "~0", "/" -> "~1").
std::string pointerToken(const std::string& key);

}  // namespace gt::config
