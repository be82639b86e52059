// Runs src/app/flip_score.py with the venv's python and reads the JSON it writes.
#include "app/study_flip.h"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

namespace gt::app {
namespace {

std::string quote(const std::string& s) {  // one shell word
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string defaultFlipPython() { return GABORTRACE_VENV_PYTHON; }

std::optional<std::vector<double>> flipScores(const std::string& python,
                                              const std::vector<std::pair<std::string, std::string>>& pairs,
                                              const std::string& jsonOut, std::string& why) {
  namespace fs = std::filesystem;
  if (!fs::exists(python)) {
    why = "no Python at " + python + " (scripts/install-deps.sh creates the .venv with flip-evaluator)";
    return std::nullopt;
  }
  const std::string errFile = jsonOut + ".stderr";
  std::string cmd = quote(python) + " " + quote(GABORTRACE_FLIP_SCRIPT) + " " + quote(jsonOut);
  for (const auto& [ref, test] : pairs) cmd += " " + quote(ref) + " " + quote(test);
  cmd += " >/dev/null 2>" + quote(errFile);
  std::error_code ec;
  fs::remove(jsonOut, ec);
  const int status = std::system(cmd.c_str());
  std::ifstream errIn(errFile);
  std::stringstream err;
  err << errIn.rdbuf();
  errIn.close();
  fs::remove(errFile, ec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string msg = err.str();
    while (!msg.empty() && msg.back() == '\n') msg.pop_back();
    const auto nl = msg.rfind('\n');  // the last line: the script's own message
    why = nl == std::string::npos ? msg : msg.substr(nl + 1);
    if (why.empty()) why = python + " " + GABORTRACE_FLIP_SCRIPT + " failed";
    return std::nullopt;
  }
  try {
    std::ifstream in(jsonOut);
    const nlohmann::json j = nlohmann::json::parse(in);
    std::vector<double> scores = j.at("flip").get<std::vector<double>>();
    if (scores.size() != pairs.size()) throw std::runtime_error("wrong number of scores");
    return scores;
  } catch (const std::exception& e) {
    why = jsonOut + ": unreadable FLIP result (" + e.what() + ")";
    return std::nullopt;
  }
}

}  // namespace gt::app
