// Specs of the comparison noises (docs/NOISE_FORMAT.md) as strict JSON: Perlin
// ({"type": "perlin", ...} <-> gabor::PerlinParams), sparse convolution
// ({"type": "sparse_convolution", ...} <-> gabor::SparseConvolutionParams) and wavelet
// ({"type": "wavelet", ...} <-> gabor::WaveletParams). Same rules and messages as the Gabor specs of noise_json.h:
// unknown keys, wrong types and impossible values are ConfigErrors naming the JSON
// pointer ("<pointer>: <what is wrong>") under the caller's prefix.
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "config/noise_json.h"
#include "noise/perlin_noise.h"
#include "noise/sparse_convolution_noise.h"
#include "noise/wavelet_noise.h"

namespace gt::config {

// True for an object whose "type" is "perlin": the spec is a Perlin noise, not a Gabor one.
bool isPerlinSpec(const nlohmann::json& spec);

// Parses and validates (gabor::validate) a Perlin spec.
gabor::PerlinParams parsePerlinSpec(const nlohmann::json& spec, const std::string& pointerPrefix = "");

// Canonical form: every key; parsePerlinSpec(toJson(p)) == p.
nlohmann::json toJson(const gabor::PerlinParams& params);

// The same for sparse convolution noise ("type": "sparse_convolution").
bool isSparseConvolutionSpec(const nlohmann::json& spec);
gabor::SparseConvolutionParams parseSparseConvolutionSpec(const nlohmann::json& spec,
                                                          const std::string& pointerPrefix = "");
nlohmann::json toJson(const gabor::SparseConvolutionParams& params);

// And for wavelet noise ("type": "wavelet"); "weights", when given, must have one entry
// per band ("bands" defaults to its length).
bool isWaveletSpec(const nlohmann::json& spec);
gabor::WaveletParams parseWaveletSpec(const nlohmann::json& spec, const std::string& pointerPrefix = "");
nlohmann::json toJson(const gabor::WaveletParams& params);

// True for any comparison noise spec (Perlin, sparse convolution, wavelet).
bool isComparisonNoiseSpec(const nlohmann::json& spec);

}  // namespace gt::config
