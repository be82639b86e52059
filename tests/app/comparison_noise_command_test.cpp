// `gabortrace noise` with the comparison noises (Perlin, sparse convolution, wavelet): the binary
// is run as a user would run it.
#include <gtest/gtest.h>

#include "test_env.h"
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "../imageio/test_dir.h"
#include "run_gabortrace.h"
#include "imageio/image.h"
#include "noise/perlin_noise.h"
#include "noise/sparse_convolution_noise.h"
#include "noise/wavelet_noise.h"

namespace {


std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using Result = gt::test::RunResult;

Result gabortrace(const gt::test::ScratchDir& dir, const std::string& args) {
  return gt::test::runGabortrace(dir, "noise " + args);
}

}  // namespace

TEST(PerlinNoiseCommand, SpecWritesTheDocumentedImage) {
  gt::test::ScratchDir dir;
  const std::string spec = dir.file("perlin.json");
  std::ofstream(spec) << R"({"type": "perlin", "seed": 3, "octaves": 4, "frequency": 0.05, "gain": 0.6})";
  const Result r = gabortrace(dir, "--spec '" + spec + "' --size 128x96 --scale 1.5 --origin 4,-2 -o '" +
                                       dir.file("p.exr") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("128x96"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("expected variance 1"), std::string::npos) << r.out;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"p.exr", "p.png", "perlin.json"}));
  const gt::io::Image img = gt::io::readImage(dir.file("p.exr"));
  ASSERT_EQ(img.width, 128);
  ASSERT_EQ(img.height, 96);
  gabor::PerlinParams p;
  p.seed = 3, p.octaves = 4, p.frequency = 0.05f, p.gain = 0.6f;
  const gabor::PerlinNoise noise(p);
  // Pixel centres as for Gabor: x = origin.x + (i + 0.5) scale, row 0 on top.
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 128; ++x)
      ASSERT_EQ(img.at(x, y, 0), noise.evaluate(float(4 + (x + 0.5) * 1.5), float(-2 + (y + 0.5) * 1.5))) << x << "," << y;
  EXPECT_EQ(gt::io::readImage(dir.file("p.png")).width, 128);
}

TEST(PerlinNoiseCommand, FlagsSetThePerlinParametersAndSpectrumHasNoAnalyticColumn) {
  gt::test::ScratchDir dir;
  const Result printed =
      gabortrace(dir, "--type perlin --octaves 3 --lacunarity 2.5 --gain 0.4 --frequency 0.1 --fractal turbulence "
                      "--seed 9 --print-spec");
  ASSERT_EQ(printed.code, 0) << printed.err;
  for (const char* s : {"\"octaves\": 3", "\"lacunarity\": 2.5", "\"gain\": 0.4", "\"frequency\": 0.1",
                        "\"fractal\": \"turbulence\"", "\"seed\": 9", "\"type\": \"perlin\""})
    EXPECT_NE(printed.out.find(s), std::string::npos) << s << " in " << printed.out;
  EXPECT_TRUE(dir.entries().empty());

  const Result r = gabortrace(dir, "--type perlin --size 64 --spectrum --quiet -o '" + dir.file("s.png") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"s.png", "s_spectrum.csv", "s_spectrum.exr", "s_spectrum.png"}));
  const std::string csv = slurp(dir.file("s_spectrum.csv"));
  EXPECT_EQ(csv.rfind("frequency,measured,analytic,samples\n", 0), 0u);
  const std::string firstRow = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_NE(firstRow.find(",,"), std::string::npos) << firstRow;  // no closed-form spectrum for Perlin
}

TEST(PerlinNoiseCommand, ImpossibleParametersFailNamingFlagOrPointerAndWriteNothing) {
  gt::test::ScratchDir dir;
  const std::string spec = dir.file("bad.json");
  std::ofstream(spec) << "{\n  \"type\": \"perlin\",\n  \"octaves\": -1\n}\n";
  const Result file = gabortrace(dir, "--spec '" + spec + "' -o '" + dir.file("o.exr") + "'");
  EXPECT_NE(file.code, 0);
  EXPECT_NE(file.err.find(spec + ": /octaves: must be an integer in [1, 32]"), std::string::npos) << file.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"bad.json"});

  const std::string out = " -o '" + dir.file("o.exr") + "'";
  const std::pair<std::string, std::string> cases[] = {
      {"--type perlin --octaves 0", "--octaves: must be an integer"},
      {"--type perlin --lacunarity 1", "--lacunarity: must be a number in (1, 16]"},
      {"--type perlin --gain 1.5", "--gain: must be a number strictly between 0 and 1"},
      {"--type perlin --frequency nan", "--frequency: must be a finite number"},
      {"--type perlin --fractal ridged", "--fractal: must be \"fbm\" or \"turbulence\""},
      {"--type perlin --mode fast", "--mode: unknown key (a perlin spec has"},
      {"--type voronoi", "--type: must be \"anisotropic\", \"isotropic\" or \"sector\" (Gabor), or \"perlin\""},
      {"--type sparse_convolution --radius 0", "--radius: must be a number in [1e-6, 1e6]"},
      {"--type sparse_convolution --impulses 1e5", "--impulses: must be a number in (0, 2000]"},
      {"--type sparse_convolution --octaves 2", "--octaves: unknown key (a sparse_convolution spec has"},
      {"--octaves 3", "--octaves: unknown key (a noise spec has"},  // a Gabor spec has no octaves
  };
  for (const auto& [args, message] : cases) {
    const Result r = gabortrace(dir, args + out);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"bad.json"});
}

TEST(SparseConvolutionNoiseCommand, FlagsWriteTheDocumentedImageWithAnAnalyticSpectrum) {
  gt::test::ScratchDir dir;
  const Result r = gabortrace(dir, "--type sparse_convolution --radius 6 --impulses 20 --seed 4 --size 96x64 "
                                   "--spectrum -o '" + dir.file("s.exr") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("analytic variance 1"), std::string::npos) << r.out;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"s.exr", "s.png", "s_spectrum.csv", "s_spectrum.exr",
                                                     "s_spectrum.png"}));
  gabor::SparseConvolutionParams p;
  p.radius = 6.0f, p.impulses = 20.0f, p.seed = 4;
  const gabor::SparseConvolutionNoise noise(p);
  const gt::io::Image img = gt::io::readImage(dir.file("s.exr"));
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 96; ++x) ASSERT_EQ(img.at(x, y, 0), noise.evaluate(x + 0.5f, y + 0.5f)) << x << "," << y;
  // The CSV's analytic column is the closed-form spectrum at each ring's frequency.
  std::istringstream csv(slurp(dir.file("s_spectrum.csv")));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    double f, measured, analytic;
    char c;
    std::istringstream row(line);
    ASSERT_TRUE(row >> f >> c >> measured >> c >> analytic) << line;
    EXPECT_NEAR(analytic, noise.spectrum2D(f), 1e-6 * noise.spectrum2D(0.0)) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 32);
}

TEST(WaveletNoiseCommand, FlagsWriteTheDocumentedImageAndBadValuesWriteNothing) {
  gt::test::ScratchDir dir;
  const Result printed = gabortrace(dir, "--type wavelet --bands 3 --gain 0.6 --frequency 0.25 --tile-size 16 --seed 2 "
                                         "--print-spec");
  ASSERT_EQ(printed.code, 0) << printed.err;
  for (const char* s : {"\"bands\": 3", "\"gain\": 0.6", "\"frequency\": 0.25", "\"tile_size\": 16", "\"seed\": 2",
                        "\"type\": \"wavelet\"", "\"projected\": true"})
    EXPECT_NE(printed.out.find(s), std::string::npos) << s << " in " << printed.out;

  const Result r = gabortrace(dir, "--type wavelet --bands 3 --gain 0.6 --frequency 0.25 --tile-size 16 --seed 2 "
                                   "--size 80x48 --scale 0.5 --origin -3,5 --spectrum -o '" + dir.file("w.exr") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("expected variance 1"), std::string::npos) << r.out;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"w.exr", "w.png", "w_spectrum.csv", "w_spectrum.exr",
                                                     "w_spectrum.png"}));
  gabor::WaveletParams p;
  p.bands = 3, p.gain = 0.6f, p.frequency = 0.25f, p.tileSize = 16, p.seed = 2;
  const gabor::WaveletNoise noise(p);
  const gt::io::Image img = gt::io::readImage(dir.file("w.exr"));
  ASSERT_EQ(img.width, 80);
  ASSERT_EQ(img.height, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 80; ++x)
      ASSERT_EQ(img.at(x, y, 0), noise.evaluate(float(-3 + (x + 0.5) * 0.5), float(5 + (y + 0.5) * 0.5))) << x << "," << y;
  const std::string csv = slurp(dir.file("w_spectrum.csv"));
  const std::string firstRow = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_NE(firstRow.find(",,"), std::string::npos) << firstRow;  // no closed-form spectrum

  gt::test::ScratchDir bad;
  const std::string spec = bad.file("bad.json");
  std::ofstream(spec) << "{\"type\": \"wavelet\", \"weights\": [1, -0.5]}";
  const Result file = gabortrace(bad, "--spec '" + spec + "' -o '" + bad.file("o.exr") + "'");
  EXPECT_NE(file.code, 0);
  EXPECT_NE(file.err.find(spec + ": /weights/1: must be a finite number >= 0"), std::string::npos) << file.err;
  const std::string out = " -o '" + bad.file("o.exr") + "'";
  // Each case is a process start (~0.7 s on the loaded CI machine); the config tests cover
  // the other values.
  const std::pair<std::string, std::string> cases[] = {
      {"--type wavelet --bands 0", "--bands: must be an integer in [1, 24]"},
      {"--type wavelet --tile-size 15", "--tile-size: must be an even integer in [8, 256]"},
      {"--bands 2", "--bands: unknown key (a noise spec has"},  // a Gabor spec has no bands
  };
  for (const auto& [args, message] : cases) {
    const Result e = gabortrace(bad, args + out);
    EXPECT_NE(e.code, 0) << args;
    EXPECT_NE(e.err.find(message), std::string::npos) << args << ": " << e.err;
  }
  EXPECT_EQ(bad.entries(), std::vector<std::string>{"bad.json"});
}
