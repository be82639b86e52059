// End-to-end tests of `gabortrace noise`: the binary is run as a user would run it.
#include <gtest/gtest.h>

#include "test_env.h"
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "../imageio/test_dir.h"
#include "config/noise_json.h"
#include "imageio/image.h"
#include "noise/gabor_noise2d.h"
#include "noise/phasor.h"
#include "noise/spectrum.h"

namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result gabortrace(const gt::test::ScratchDir& dir, const std::string& args) {
  const char* bin = testEnv("GABORTRACE_BIN");
  if (!bin) throw std::runtime_error("GABORTRACE_BIN is not set");
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = std::string("'") + bin + "' noise " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

struct Moments {
  double mean = 0.0, variance = 0.0;
};
Moments moments(const gt::io::Image& img) {
  Moments m;
  for (float v : img.pixels) m.mean += v;
  m.mean /= img.pixels.size();
  for (float v : img.pixels) m.variance += (v - m.mean) * (v - m.mean);
  m.variance /= img.pixels.size();
  return m;
}

}  // namespace

TEST(NoiseCommand, DefaultRunWritesExrAndPngWithPlausibleStatistics) {
  gt::test::ScratchDir dir;
  const Result r = gabortrace(dir, "-o '" + dir.file("n.exr") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("512x512"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("analytic variance"), std::string::npos) << r.out;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"n.exr", "n.png"}));

  const gt::io::Image exr = gt::io::readImage(dir.file("n.exr"));
  ASSERT_EQ(exr.width, 512);
  ASSERT_EQ(exr.height, 512);
  ASSERT_EQ(exr.channelNames, std::vector<std::string>{"Y"});

  // Sampling error of the moments over an area A (one unit per pixel): for a stationary
  // field Var(mean) ~ S(0) / A and, if near Gaussian (64 impulses per kernel), Var(s^2) ~
  // 2 int S^2 df / A. Both integrals come from the analytic spectrum; 5 sd bounds.
  const gabor::NoiseParams params;
  const gabor::GaborNoise2D noise(params);
  const gabor::AnalyticSpectrum S(params, /*exact=*/false);
  const double A = 512.0 * 512.0, df = 0.002;
  double intS2 = 0.0;
  for (double fy = -0.25; fy < 0.25; fy += df)
    for (double fx = -0.25; fx < 0.25; fx += df) intS2 += S(fx, fy) * S(fx, fy) * df * df;
  const double sdMean = std::sqrt(S(0.0, 0.0) / A), sdVar = std::sqrt(2.0 * intS2 / A);
  const Moments m = moments(exr);
  EXPECT_NEAR(m.mean, 0.0, 5.0 * sdMean + 1e-6);
  EXPECT_NEAR(m.variance, noise.variance(), 5.0 * sdVar) << "sd of the sample variance " << sdVar;
  EXPECT_LT(sdVar, 0.1 * noise.variance());  // the test would be toothless otherwise

  // The PNG is the display mapping 0.5 + 0.5 n / (3 sigma), clamped and quantised.
  const gt::io::Image png = gt::io::readImage(dir.file("n.png"));
  ASSERT_EQ(png.width, 512);
  ASSERT_EQ(png.channels, 1);
  const double sigma = noise.sigma();
  for (std::size_t i = 0; i < png.pixels.size(); ++i) {
    const double shown = std::min(1.0, std::max(0.0, 0.5 + 0.5 * exr.pixels[i] / (3.0 * sigma)));
    ASSERT_NEAR(png.pixels[i], shown, 0.5 / 255 + 1e-4) << "pixel " << i;
  }
}

TEST(NoiseCommand, SpectrumWritesThreeFilesAndAMatchingRadialProfile) {
  gt::test::ScratchDir dir;
  const Result r = gabortrace(dir, "--type isotropic --size 256 --spectrum --quiet -o '" + dir.file("s.exr") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // --quiet
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"s.exr", "s.png", "s_spectrum.csv", "s_spectrum.exr",
                                                     "s_spectrum.png"}));
  const gt::io::Image psd = gt::io::readImage(dir.file("s_spectrum.exr"));
  EXPECT_EQ(psd.width, 256);

  std::istringstream csv(slurp(dir.file("s_spectrum.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "frequency,measured,analytic,samples");
  std::vector<double> f, measured, analytic, samples;
  while (std::getline(csv, line)) {
    double v[4];
    char comma;
    std::istringstream row(line);
    row >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3];
    ASSERT_FALSE(row.fail()) << line;
    f.push_back(v[0]);
    measured.push_back(v[1]);
    analytic.push_back(v[2]);
    samples.push_back(v[3]);
  }
  ASSERT_EQ(f.size(), 128u);  // min(W, H) / 2 bins up to Nyquist
  // Around the ring (|f - F0| < 0.02, i.e. about one lobe width a / sqrt(2 pi) each side)
  // the summed measured power matches the analytic one. Periodogram ordinates are about
  // independent with relative sd 1 (Hermitian pairs: n / 2 independent), so the sum over n
  // samples has relative sd sqrt(2 / n); 5 sd plus 5 % for the periodogram's smoothing bias.
  const double F0 = 0.0625;
  double sumMeasured = 0.0, sumAnalytic = 0.0, n = 0.0;
  for (std::size_t b = 0; b < f.size(); ++b) {
    if (std::fabs(f[b] - F0) >= 0.02) continue;
    sumMeasured += measured[b] * samples[b];
    sumAnalytic += analytic[b] * samples[b];
    n += samples[b];
  }
  ASSERT_GT(n, 100.0);
  EXPECT_NEAR(sumMeasured / sumAnalytic, 1.0, 5.0 * std::sqrt(2.0 / n) + 0.05);
  // And the profile peaks at the ring's radius.
  std::size_t peak = 0;
  for (std::size_t b = 0; b < f.size(); ++b)
    if (analytic[b] > analytic[peak]) peak = b;
  EXPECT_NEAR(f[peak], F0, 0.01);
}

TEST(NoiseCommand, BadSpecFailsNamingFileAndKeyAndWritesNothing) {
  gt::test::ScratchDir dir;
  const std::string spec = dir.file("bad.json");
  {
    std::ofstream(spec) << "{\n  \"layers\": [ {\"a\": 0.05}, {\"a\": -2} ]\n}\n";
  }
  const Result r = gabortrace(dir, "--spec '" + spec + "' -o '" + dir.file("o.exr") + "'");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(spec), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/layers/1/a"), std::string::npos) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"bad.json"});

  {
    std::ofstream(spec) << "{\n  \"a\": 0.05,\n  \"K\": 2 3\n}\n";
  }
  const Result syntax = gabortrace(dir, "--spec '" + spec + "' -o '" + dir.file("o.exr") + "'");
  EXPECT_NE(syntax.code, 0);
  EXPECT_NE(syntax.err.find(spec + ":3:"), std::string::npos) << syntax.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"bad.json"});

  const Result missing = gabortrace(dir, "--spec '" + dir.file("none.json") + "' -o '" + dir.file("o.exr") + "'");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
}

TEST(NoiseCommand, BadFlagValuesFailNamingTheFlag) {
  gt::test::ScratchDir dir;
  const std::string out = " -o '" + dir.file("o.exr") + "'";
  const std::pair<std::string, std::string> cases[] = {
      {"--size 0", "--size"},          {"--size 20000x16", "--size"},     {"--size 9000x9000", "--size"},
      {"--size 12x", "--size"},        {"--scale -1", "--scale"},        {"--scale 0", "--scale"},
      {"--a nan", "--a"},              {"--a -2", "--a"},                 {"--K abc", "--K"},
      {"--mode quick", "--mode"},      {"--seed -1", "--seed"},          {"--impulses 1e9", "--impulses"},
      {"--F0-max 0.2", "--F0-max"},    {"--type isotropic --omega0 1", "--omega0"},
      {"--window", "--window"},        {"--origin 3", "--origin"},       {"--threads -3", "--threads"},
      {"--cutoff 1", "--cutoff"},
  };
  for (const auto& [args, flag] : cases) {
    const Result r = gabortrace(dir, args + out);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.err.find(flag), std::string::npos) << args << ": " << r.err;
  }
  const Result ext = gabortrace(dir, "-o '" + dir.file("o.tif") + "'");
  EXPECT_NE(ext.code, 0);
  EXPECT_NE(ext.err.find("--output"), std::string::npos) << ext.err;
  const Result nodir = gabortrace(dir, "-o '" + dir.file("missing/o.exr") + "'");
  EXPECT_NE(nodir.code, 0);
  EXPECT_NE(nodir.err.find("does not exist"), std::string::npos) << nodir.err;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(NoiseCommand, LayerFlagWithMultiLayerSpecIsAnError) {
  gt::test::ScratchDir dir;
  const std::string spec = dir.file("two.json");
  {
    std::ofstream(spec) << R"({"layers": [{"a": 0.05}, {"type": "isotropic", "F0": 0.1}]})";
  }
  const Result r = gabortrace(dir, "--spec '" + spec + "' --K 2 -o '" + dir.file("o.exr") + "'");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--K"), std::string::npos) << r.err;
  // Global flags are fine with any number of layers.
  const Result ok = gabortrace(dir, "--spec '" + spec + "' --seed 3 --print-spec");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const auto p = gt::config::parseNoiseSpec(nlohmann::json::parse(ok.out));
  EXPECT_EQ(p.seed, 3u);
  EXPECT_EQ(p.layers.size(), 2u);
}

TEST(NoiseCommand, PrintSpecShowsFlagsOverSpec) {
  gt::test::ScratchDir dir;
  const std::string spec = dir.file("one.json");
  {
    std::ofstream(spec) << R"({"type": "anisotropic", "F0": 0.1, "omega0": 1, "a": 0.03})";
  }
  const Result r = gabortrace(dir, "--spec '" + spec + "' --a 0.04 --type sector --F0-max 0.2 --mode fast --print-spec");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto p = gt::config::parseNoiseSpec(nlohmann::json::parse(r.out));
  ASSERT_EQ(p.layers.size(), 1u);
  EXPECT_EQ(p.layers[0].a, 0.04f);  // flag wins
  EXPECT_EQ(p.mode, gabor::EvalMode::Fast);
  EXPECT_EQ(p.layers[0].band.type, gabor::BandType::Sector);
  EXPECT_EQ(p.layers[0].band.F0min, 0.1f);  // the spec's F0 became the range's minimum
  EXPECT_EQ(p.layers[0].band.F0max, 0.2f);
  EXPECT_EQ(p.layers[0].band.w0min, 1.0f);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"one.json"});  // nothing rendered
  // No spec, no flags: the defaults (the authors' example).
  const Result d = gabortrace(dir, "--print-spec");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(nlohmann::json::parse(d.out), gt::config::toJson(gabor::NoiseParams{}));
}

TEST(NoiseCommand, ResultDoesNotDependOnThreadCount) {
  gt::test::ScratchDir dir;
  ASSERT_EQ(gabortrace(dir, "--size 96x64 --threads 1 --quiet -o '" + dir.file("t1.exr") + "'").code, 0);
  ASSERT_EQ(gabortrace(dir, "--size 96x64 --threads 2 --quiet -o '" + dir.file("t2.exr") + "'").code, 0);
  EXPECT_EQ(gt::io::readImage(dir.file("t1.exr")).pixels, gt::io::readImage(dir.file("t2.exr")).pixels);
}

TEST(NoiseCommand, OriginAndScalePlacePixelCentres) {
  // Pixel (i, j) samples (origin.x + (i + 0.5) scale, origin.y + (j + 0.5) scale), row 0 on
  // top: shifting the origin by whole pixels shifts the image by as many pixels.
  gt::test::ScratchDir dir;
  ASSERT_EQ(gabortrace(dir, "--size 48x40 --quiet -o '" + dir.file("a.exr") + "'").code, 0);
  ASSERT_EQ(gabortrace(dir, "--size 48x40 --origin 10,6 --quiet -o '" + dir.file("b.exr") + "'").code, 0);
  ASSERT_EQ(gabortrace(dir, "--size 24x20 --scale 2 --quiet -o '" + dir.file("c.exr") + "'").code, 0);
  const auto a = gt::io::readImage(dir.file("a.exr")), b = gt::io::readImage(dir.file("b.exr")),
             c = gt::io::readImage(dir.file("c.exr"));
  for (int y = 0; y + 6 < 40; ++y)
    for (int x = 0; x + 10 < 48; ++x) ASSERT_EQ(b.at(x, y, 0), a.at(x + 10, y + 6, 0)) << x << "," << y;
  // Direct evaluation at the documented positions (scale 2: centres at 1, 3, 5, ...).
  const gabor::GaborNoise2D noise{gabor::NoiseParams{}};
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 24; ++x)
      ASSERT_EQ(c.at(x, y, 0), noise.evaluate(float((x + 0.5) * 2.0), float((y + 0.5) * 2.0))) << x << "," << y;
}

TEST(NoiseCommand, PngOutputWritesOnlyThePng) {
  gt::test::ScratchDir dir;
  const Result r = gabortrace(dir, "--size 32 --quiet -o '" + dir.file("p.png") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"p.png"});
  EXPECT_EQ(gt::io::readImage(dir.file("p.png")).width, 32);
}

// --signal / --profile (or "output" / "profile" in the spec): the EXR holds the output
// itself, computed from the same complex sum as GaborNoise2D::evaluatePhasor; the PNG
// maps phase (-pi, pi] and phasor profiles [-1, 1] onto [0, 1].
TEST(NoiseCommand, PhasorOutputsWriteTheOutputItself) {
  gt::test::ScratchDir dir;
  gabor::NoiseParams params;
  const gabor::GaborNoise2D noise(params);
  struct Case {
    const char* flags;
    gabor::NoiseOutput out;
    gabor::PhasorProfile prof;
  };
  for (const Case& c : {Case{"--signal phase", gabor::NoiseOutput::Phase, gabor::PhasorProfile::Sine},
                        Case{"--signal intensity", gabor::NoiseOutput::Intensity, gabor::PhasorProfile::Sine},
                        Case{"--signal phasor --profile square", gabor::NoiseOutput::Phasor, gabor::PhasorProfile::Square}}) {
    SCOPED_TRACE(c.flags);
    const Result r = gabortrace(dir, std::string(c.flags) + " --size 64 --origin 10,20 -o '" + dir.file("o.exr") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(std::string("(") + gabor::toString(c.out) + ")"), std::string::npos) << r.out;
    const gt::io::Image exr = gt::io::readImage(dir.file("o.exr")), png = gt::io::readImage(dir.file("o.png"));
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const float v = exr.pixels[j * 64 + i];
        const float expect = gabor::outputOf(noise.evaluatePhasor(float(10 + i + 0.5), float(20 + j + 0.5)), c.out, c.prof);
        ASSERT_NEAR(v, expect, 1e-5f * (1.0f + std::abs(expect))) << i << "," << j;
        if (c.out == gabor::NoiseOutput::Phase) {
          ASSERT_NEAR(png.pixels[j * 64 + i], v / (2 * M_PI) + 0.5, 0.5 / 255 + 1e-4);
        } else if (c.out == gabor::NoiseOutput::Phasor) {
          ASSERT_TRUE(v == -1.0f || v == 1.0f || v == 0.0f) << v;
          ASSERT_NEAR(png.pixels[j * 64 + i], 0.5 + 0.5 * v, 0.5 / 255 + 1e-4);
        }
      }
  }
  const Result bad = gabortrace(dir, "--profile saw -o '" + dir.file("bad.exr") + "'");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("--profile"), std::string::npos) << bad.err;
  const Result unknown = gabortrace(dir, "--signal imaginary -o '" + dir.file("bad.exr") + "'");
  EXPECT_NE(unknown.code, 0);
  EXPECT_NE(unknown.err.find("--signal"), std::string::npos) << unknown.err;
  EXPECT_FALSE(std::ifstream(dir.file("bad.exr")).good());
}
