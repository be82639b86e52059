// End-to-end test of `gabortrace study textures` at a tiny size: it writes its images,
// CSV, summary and montage, the filtered 1 spp render is closer to the reference than the
// bilinear one, and a scene without image textures is refused by name.
#include <gtest/gtest.h>

#include "test_env.h"
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "../imageio/test_dir.h"
#include "run_gabortrace.h"
#include "imageio/image.h"

namespace {

int gabortrace(const gt::test::ScratchDir& dir, const std::string& args, std::string* err = nullptr) {
  const gt::test::RunResult r = gt::test::runGabortrace(dir, args);
  if (err) *err = r.err;
  return r.code;
}

}  // namespace

TEST(StudyTextures, WritesResultsAndFilteringBeatsBilinearAtOneSample) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("study");
  ASSERT_EQ(gabortrace(dir, "study textures --quiet --res 80x50 --reference-spp 32 --spp 1 --out '" + out + "'"), 0);
  std::ifstream csv(out + "/results.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "name,filter,spp,seconds,rmse,psnr");
  std::map<std::string, double> rmse;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string field[6];
    for (auto& f : field) std::getline(ss, f, ',');
    rmse[field[0]] = std::stod(field[4]);
  }
  ASSERT_EQ(rmse.size(), 3u);  // reference, filtered and bilinear at 1 spp
  EXPECT_EQ(rmse.at("reference_bilinear_32spp"), 0.0);
  // The top of the image aliases with one bilinear sample; the filtered lookup there is
  // close to the pixel average the reference converges to. Measured 5x apart at full
  // size (0.027 against 0.132) and at this size (0.041 against 0.203), where the 32-spp
  // reference's own noise (~0.203 / sqrt(32) = 0.036) is most of the filtered error;
  // demand 2x.
  EXPECT_LT(2.0 * rmse.at("filtered_1spp"), rmse.at("bilinear_1spp"));
  std::ifstream summary(out + "/summary.md");
  std::stringstream ss;
  ss << summary.rdbuf();
  EXPECT_NE(ss.str().find("| filtered_1spp | anisotropic | 1 |"), std::string::npos) << ss.str();
  const gt::io::Image montage = gt::io::readImage(out + "/montage.png");
  EXPECT_GT(montage.width, 3 * 80);   // filtered, bilinear and reference side by side
  EXPECT_GT(montage.height, 2 * 50);  // images above their error maps
  EXPECT_EQ(gt::io::readImage(out + "/filtered_1spp.exr").width, 80);

  // A scene without image textures has nothing to study.
  std::string err;
  const std::string scene = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/cornell.json";
  EXPECT_EQ(gabortrace(dir, "study textures '" + scene + "' --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("no image textures"), std::string::npos) << err;
}
