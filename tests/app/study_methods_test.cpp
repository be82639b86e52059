// `gabortrace study filtering` comparing methods (issue 11, item 5): Gabor, Perlin fBm
// and wavelet noise, each filtered at 1 spp and unfiltered, against its own reference,
// scored by RMSE and FLIP (flip-evaluator in the repo's .venv).
#include <gtest/gtest.h>

#include "test_env.h"
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "../imageio/test_dir.h"
#include "run_gabortrace.h"
#include "imageio/image.h"

namespace {

int gabortrace(const gt::test::ScratchDir& dir, const std::string& args, std::string* err = nullptr) {
  const gt::test::RunResult r = gt::test::runGabortrace(dir, args);
  if (err) *err = r.err;
  return r.code;
}

struct Row {
  double rmse = 0;
  std::string flip;
};

// "method/name" -> row of results.csv.
std::map<std::string, Row> readResults(const std::string& path) {
  std::ifstream csv(path);
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "method,name,filtered,sigma,spp,seconds,rmse,psnr,flip");
  std::map<std::string, Row> rows;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string f[9];
    for (auto& x : f) std::getline(ss, x, ',');
    rows[f[0] + "/" + f[1]] = {std::stod(f[6]), f[8]};
  }
  return rows;
}

// Tiny: the run's cost is mostly wavelet noise's tile precomputation (~0.45 s per render).
const char* kSmallRun = "study filtering --quiet --res 48x30 --reference-spp 16 --sigmas 0.5 ";

}  // namespace

TEST(StudyMethods, EveryMethodAgainstItsReferenceWithFlip) {
  const std::string venvPython = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/.venv/bin/python";
  gt::test::ScratchDir dir;
  const std::string out = dir.file("study");
  std::string err;
  ASSERT_EQ(gabortrace(dir, std::string(kSmallRun) + "--spp 1,4 --out '" + out + "'", &err), 0) << err;
  const auto rows = readResults(out + "/results.csv");
  // Per method: reference, filtered, filtered without map prefiltering, 2 unfiltered, 1 sweep.
  ASSERT_EQ(rows.size(), 3u * 6u);
  // flip-evaluator present exactly when install-deps.sh's check passes: FLIP or a skip.
  const bool haveFlip = std::system(("'" + venvPython + "' -c 'import numpy, flip_evaluator' 2>/dev/null").c_str()) == 0;
  for (const char* method : {"gabor", "perlin", "wavelet"}) {
    SCOPED_TRACE(method);
    const std::string m = method;
    EXPECT_EQ(rows.at(m + "/reference_16spp").rmse, 0.0);
    EXPECT_GT(rows.at(m + "/unfiltered_1spp").rmse, 0.0);
    EXPECT_TRUE(std::filesystem::exists(out + "/" + m + "/filtered_1spp.png"));
    for (const auto& [name, row] : rows) {
      if (name.rfind(m + "/", 0) != 0) continue;
      if (!haveFlip) {
        EXPECT_EQ(row.flip, "") << name;
        continue;
      }
      ASSERT_FALSE(row.flip.empty()) << name;
      const double flip = std::stod(row.flip);
      EXPECT_GE(flip, 0.0) << name;
      EXPECT_LE(flip, 1.0) << name;
      // FLIP of the reference against itself is 0; any other render differs somewhere.
      if (name == m + "/reference_16spp") EXPECT_EQ(flip, 0.0);
      else EXPECT_GT(flip, 0.0) << name;
    }
  }
  if (haveFlip) {
    // Unfiltered 1 spp aliases at grazing angles far more than 4 spp: FLIP sees it too.
    EXPECT_LT(std::stod(rows.at("gabor/unfiltered_4spp").flip), std::stod(rows.at("gabor/unfiltered_1spp").flip));
    EXPECT_LT(std::stod(rows.at("gabor/filtered_1spp").flip), std::stod(rows.at("gabor/unfiltered_1spp").flip));
  } else {
    EXPECT_NE(err.find("FLIP skipped"), std::string::npos) << err;
  }
  // Gabor's analytic filtering at 1 spp beats unfiltered 1 spp (measured ~10x at full
  // size; demand 2x at this tiny size, as study_command_test does).
  EXPECT_LT(rows.at("gabor/filtered_1spp").rmse, 0.5 * rows.at("gabor/unfiltered_1spp").rmse);
  const gt::io::Image montage = gt::io::readImage(out + "/montage.png");
  EXPECT_GT(montage.height, 6 * 30);  // per method an image row over an error-map row
}

TEST(StudyMethods, MissingFlipPythonIsSkippedWithOneWarning) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("study");
  std::string err;
  ASSERT_EQ(gabortrace(dir, std::string(kSmallRun) + "--spp 1 --methods perlin --flip-python '" + dir.file("no_python") +
                                "' --out '" + out + "'", &err), 0) << err;
  std::size_t warnings = 0;
  for (std::size_t at = err.find("warning"); at != std::string::npos; at = err.find("warning", at + 1)) ++warnings;
  EXPECT_EQ(warnings, 1u) << err;
  EXPECT_NE(err.find("FLIP skipped"), std::string::npos) << err;
  const auto rows = readResults(out + "/results.csv");
  ASSERT_EQ(rows.size(), 5u);  // reference, filtered, no prefilter, unfiltered 1 spp, sweep
  for (const auto& [name, row] : rows) EXPECT_EQ(row.flip, "") << name;
}
