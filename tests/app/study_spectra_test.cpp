// End-to-end test of `gabortrace study spectra` at a small size: it writes its CSV,
// summary and montage; the Gabor noises' and their FFT references' averaged periodograms
// match the analytic spectra within what 16 realisations allow; bad flags fail clearly.
#include <gtest/gtest.h>

#include "test_env.h"
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "../imageio/test_dir.h"
#include "run_gabortrace.h"
#include "imageio/image.h"

namespace {

int gabortrace(const gt::test::ScratchDir& dir, const std::string& args, std::string* err = nullptr) {
  const gt::test::RunResult r = gt::test::runGabortrace(dir, args);
  if (err) *err = r.err;
  return r.code;
}

// results.csv as noise -> column -> text.
std::map<std::string, std::map<std::string, std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
  }
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) std::getline(ss, row[header[i]], ',');
    rows[row["noise"]] = row;
  }
  return rows;
}

}  // namespace

TEST(StudySpectra, SmallRunMatchesTheAnalyticSpectra) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("spectra");
  const int N = 128;
  // Not the sector band: its analytic spectrum (numeric quadrature per frequency) alone
  // takes seconds; docs/SPECTRA.md reports the full run. The layered spec has an
  // isotropic layer.
  ASSERT_EQ(gabortrace(dir, "study spectra --quiet --size 128 --seeds 16 --only gabor-anisotropic,fft-anisotropic,"
                            "gabor-layered,fft-layered,perlin,sparse-convolution --out '" + out + "'"),
            0);
  const auto rows = readCsv(out + "/results.csv");
  ASSERT_EQ(rows.size(), 6u);
  for (const char* band : {"anisotropic", "layered"})
    for (const std::string prefix : {"gabor-", "fft-"}) {
      const std::string name = prefix + band;
      ASSERT_EQ(rows.count(name), 1u) << name;
      const auto& r = rows.at(name);
      const double block = std::stod(r.at("block_rel_l2")), blockFloor = std::stod(r.at("block_floor"));
      const double radial = std::stod(r.at("radial_rel_l2")), radialFloor = std::stod(r.at("radial_floor"));
      // The floors are the expected distances from 16 realisations' estimation noise
      // (~4-10 % at 128^2). A squared distance is a sum over the blocks (annuli) carrying
      // the energy, only a handful for a narrow band (and P_-k = P_k halves them), so the
      // distance fluctuates by a good part of itself: measured up to 1.96x (gabor-layered
      // radial, 10.1 % against 5.2 %). 2x plus 2 %; a wrong scale, orientation or pixel
      // size gives >= 50 %. The seeds are fixed, so the run is deterministic.
      EXPECT_LT(block, 2.0 * blockFloor + 0.02) << name << " block floor " << blockFloor;
      EXPECT_LT(radial, 2.0 * radialFloor + 0.02) << name << " radial floor " << radialFloor;
      // Mean square against Eq. 9: 5 standard deviations of the estimate.
      const double ratio = std::stod(r.at("variance_ratio")), sd = std::stod(r.at("variance_rel_sd"));
      EXPECT_NEAR(ratio, 1.0, 5.0 * sd + 0.01) << name;
      if (prefix == "fft-") {
        // Gabor and its reference have the same distribution: a KS p-value below 1e-3
        // happens once in 1000 runs when they do (the seeds are fixed, so never here).
        EXPECT_EQ(r.at("histogram_reference"), "gabor-" + std::string(band));
        EXPECT_GT(std::stod(r.at("ks_p")), 1e-3) << name << " KS D " << r.at("ks_d");
        EXPECT_GE(std::stoi(r.at("ks_points")), 64) << name;  // 2 x 2 points per image or more
      }
    }
  EXPECT_TRUE(rows.at("perlin").at("block_rel_l2").empty());  // no closed form to compare
  EXPECT_FALSE(rows.at("sparse-convolution").at("block_rel_l2").empty());
  const gt::io::Image montage = gt::io::readImage(out + "/montage.png");
  EXPECT_GE(montage.width, 5 * N / 2);    // image, histogram, periodogram, analytic, radial
  EXPECT_GE(montage.height, 6 * N / 2);  // one row per noise
  std::ifstream summary(out + "/summary.md");
  std::stringstream ss;
  ss << summary.rdbuf();
  EXPECT_NE(ss.str().find("| gabor-layered |"), std::string::npos);
}

TEST(StudySpectra, BadFlagsFailClearly) {
  gt::test::ScratchDir dir;
  std::string err;
  EXPECT_EQ(gabortrace(dir, "study spectra --size 100 --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("--size"), std::string::npos) << err;
  EXPECT_EQ(gabortrace(dir, "study spectra --seeds x --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("--seeds"), std::string::npos) << err;
  EXPECT_EQ(gabortrace(dir, "study spectra --size 64 --only gabor-isotropic,wavelets --out '" + dir.file("s") + "'", &err), 1);
  EXPECT_NE(err.find("unknown noise 'wavelets'"), std::string::npos) << err;
  EXPECT_NE(err.find("gabor-isotropic"), std::string::npos) << err;  // lists the known names
}
