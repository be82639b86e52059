// End-to-end test of `gabortrace study filtering` at a tiny size: it runs, writes its
// images, CSV and montage, filtered 1 spp beats unfiltered 1 spp, and bad input fails.
#include <gtest/gtest.h>

#include "test_env.h"
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <map>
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
  ASSERT_EQ(gabortrace(dir, "study filtering --quiet --res 64x40 --reference-spp 32 --spp 1,4 --sigmas 0.35,0.5 --out '" + out + "'"), 0);
  std::ifstream csv(out + "/results.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "name,filtered,sigma,spp,seconds,rmse,psnr");
  std::map<std::string, double> rmse;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string field[7];
    for (auto& f : field) std::getline(ss, f, ',');
    rmse[field[0]] = std::stod(field[5]);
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
  EXPECT_EQ(gt::io::readImage(out + "/filtered_1spp.exr").width, 64);
}

TEST(StudyCommand, BadInputFailsClearly) {
  gt::test::ScratchDir dir;
  std::string err;
  EXPECT_EQ(gabortrace(dir, "study filtering --sigmas -1 --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("--sigmas"), std::string::npos) << err;
  // A scene without procedural textures has nothing to study.
  const std::string scene = std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/cornell.json";
  EXPECT_EQ(gabortrace(dir, "study filtering '" + scene + "' --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("no procedural textures"), std::string::npos) << err;
}
