// FLIP (NVIDIA's perceptual error metric) for the filtering study, through the PyPI
// package flip-evaluator in the repo's .venv (scripts/install-deps.sh), run as a
// subprocess on images the study has written. Nothing is downloaded at run time.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gt::app {

// The venv interpreter install-deps.sh creates (<source>/.venv/bin/python).
std::string defaultFlipPython();

// Mean FLIP of each (reference, test) PNG pair, in order, or nullopt with `why` set
// (interpreter missing, flip_evaluator not installed, a file unreadable). `jsonOut` is
// where the helper script writes its result (kept beside the images).
std::optional<std::vector<double>> flipScores(const std::string& python,
                                              const std::vector<std::pair<std::string, std::string>>& pairs,
                                              const std::string& jsonOut, std::string& why);

}  // namespace gt::app
