// End-to-end test of `gabortrace study filtering` at a tiny size: it runs, writes its
// images, CSV and montage, filtered 1 spp beats unfiltered 1 spp, and bad input fails.
#include <gtest/gtest.h>

#include "test_env.h"
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <cmath>
#include <map>
#include <vector>
#include <sstream>

#include "../imageio/test_dir.h"
#include "imageio/image.h"

namespace {

int gabortrace(const gt::test::ScratchDir& dir, const std::string& args, std::string* err = nullptr) {
  const std::string errFile = dir.file("stderr.txt");
  const std::string cmd = std::string("'") + testEnv("GABORTRACE_BIN") + "' " + args + " >/dev/null 2>'" + errFile + "'";
  const int status = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(errFile);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  std::remove(errFile.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(StudyCommand, FilteringStudyWritesResultsAndFilteringHelps) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("study");
  ASSERT_EQ(gabortrace(dir, "study filtering --quiet --methods gabor --flip-python /nonexistent --res 64x40 --reference-spp 32 --spp 1,4 "
                           "--sigmas 0.35,0.5 --out '" + out + "'"), 0);
  std::ifstream csv(out + "/results.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "method,name,filtered,sigma,spp,seconds,rmse,psnr,flip");
  std::map<std::string, double> rmse;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string field[9];
    for (auto& f : field) std::getline(ss, f, ',');
    EXPECT_EQ(field[0], "gabor");
    EXPECT_EQ(field[8], "") << "FLIP without its Python is skipped";
    rmse[field[1]] = std::stod(field[6]);
  }
  ASSERT_EQ(rmse.size(), 1u + 2u + 2u + 2u);  // reference, filtered (with and without map
                                             // prefiltering), 2 unfiltered, 2 sweep
  EXPECT_EQ(rmse.at("reference_32spp"), 0.0);
  // At 1 spp the unfiltered plane aliases at grazing angles; filtering removes most of
  // that error (measured ~10x at full size; demand 2x at this tiny size).
  EXPECT_LT(rmse.at("filtered_1spp"), 0.5 * rmse.at("unfiltered_1spp"));
  const gt::io::Image montage = gt::io::readImage(out + "/montage.png");
  EXPECT_GT(montage.width, 4 * 64);  // filtered, 2 unfiltered, reference side by side
  EXPECT_GT(montage.height, 2 * 40);  // images above their error maps
  EXPECT_EQ(gt::io::readImage(out + "/gabor/filtered_1spp.exr").width, 64);
}

TEST(StudyCommand, BadInputFailsClearly) {
  gt::test::ScratchDir dir;
  std::string err;
  EXPECT_EQ(gabortrace(dir, "study filtering --sigmas -1 --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("--sigmas"), std::string::npos) << err;
  EXPECT_EQ(gabortrace(dir, "study filtering --methods gabor,simplex --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("--methods: unknown method 'simplex'"), std::string::npos) << err;
  // A scene without procedural textures has nothing to study.
  const std::string scene = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/cornell.json";
  EXPECT_EQ(gabortrace(dir, "study filtering '" + scene + "' --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("no procedural textures"), std::string::npos) << err;
}

// `study modes` at a small size. What it must show, with margins far beyond the
// sampling noise of 8192 points (kurtosis standard error sqrt(24/8192) = 0.054 for
// Gaussian values, ~0.15 for classic at N = 2 whose kurtosis is ~4): the classic mode's
// excess kurtosis falls with density (Poisson shot noise: ~8/N, measured 4.1 at N = 2
// and 0.5 at N = 16; surface and solid noise ~8 and ~0.8-1.0), the fast mode is closer to
// Gaussian than classic at equal N, and every variance is the analytic one (Eq. 9, or the
// surface and solid noises' own) within 15 % (5 standard errors of a variance estimated
// from 8192 values of kurtosis <= 8: sqrt((2 + 8) / 8192) = 0.035).
TEST(StudyCommand, ModesStudyMeasuresGaussianityAndSpectrum) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("modes");
  ASSERT_EQ(gabortrace(dir, "study modes --quiet --densities 2,16 --points 8192 --size 64 --seeds 2 --noise 2d,surface,solid "
                            "--out '" + out + "'"),
            0);
  std::ifstream csv(out + "/results.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "noise,band,mode,impulses,excess_kurtosis,cvm_omega2,variance_over_analytic,spectrum_rel_l2,"
            "spectrum_noise_floor,ns_per_eval");
  std::map<std::string, std::vector<std::string>> rows;  // "noise/band/mode/N" -> fields 4..9
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string f[10];
    for (auto& x : f) std::getline(ss, x, ',');
    rows[f[0] + "/" + f[1] + "/" + f[2] + "/" + f[3]] = {f[4], f[5], f[6], f[7], f[8], f[9]};
  }
  ASSERT_EQ(rows.size(), 3u * 2u * 4u * 2u);
  const auto at = [&](const std::string& key, int field) { return std::stod(rows.at(key)[field]); };
  for (const char* noise : {"2d", "surface", "solid"})
    for (const char* band : {"anisotropic", "isotropic"}) {
      SCOPED_TRACE(std::string(noise) + " " + band);
      const std::string b = std::string(noise) + "/" + band;
      EXPECT_GT(at(b + "/classic/2", 0), 2.0);
      EXPECT_LT(at(b + "/classic/16", 0), 1.4);
      EXPECT_LT(std::fabs(at(b + "/fast/16", 0)), at(b + "/classic/16", 0));
      EXPECT_LT(at(b + "/fast/16", 1), at(b + "/classic/16", 1));  // CvM too
    }
  for (const auto& [name, r] : rows) {
    EXPECT_NEAR(std::stod(r[2]), 1.0, 0.15) << name;
    if (name.rfind("solid/", 0) == 0) {  // no analytic slice spectrum: empty fields
      EXPECT_TRUE(r[3].empty() && r[4].empty()) << name;
      continue;
    }
    // Periodogram noise only: the error stays within 3x the estimator's own spread, an
    // estimate for Gaussian values; surface noise at N = 2 (kurtosis ~8) spreads more.
    if (name.rfind("surface/", 0) == 0 && name.substr(name.size() - 2) == "/2") continue;
    EXPECT_LT(std::stod(r[3]), 3.0 * std::stod(r[4])) << name;
  }
  std::ifstream summary(out + "/summary.md");
  std::stringstream ss;
  ss << summary.rdbuf();
  EXPECT_NE(ss.str().find("| 2d | isotropic | abs(kurtosis) <= 0.5 | fast |"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("| surface | anisotropic | abs(kurtosis) <= 0.5 | fast |"), std::string::npos) << ss.str();
  std::string err;
  EXPECT_EQ(gabortrace(dir, "study modes --points 5 --out '" + out + "'", &err), 1);
  EXPECT_NE(err.find("--points must be in 1000..10000000"), std::string::npos) << err;
  EXPECT_EQ(gabortrace(dir, "study modes --noise 2d,volume --out '" + out + "'", &err), 1);
  EXPECT_NE(err.find("unknown noise 'volume'"), std::string::npos) << err;
  EXPECT_EQ(gabortrace(dir, "study modes --noise surface,2d,surface --out '" + out + "'", &err), 1);
  EXPECT_NE(err.find("'surface' given twice"), std::string::npos) << err;
}
