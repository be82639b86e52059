// `gabortrace render model.obj` with an MTL file: each face group shows its own Kd in the
// albedo AOV.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../imageio/test_dir.h"
#include "run_gabortrace.h"
#include "imageio/image.h"
#include "test_env.h"

TEST(MtlRender, TwoMaterialQuadsShowBothKdInTheAlbedo) {
  gt::test::ScratchDir dir;
  std::ofstream(dir.file("pair.obj")) << "mtllib pair.mtl\n"
                                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                                         "usemtl red\nf 1 2 3 4\nusemtl green\nf 2 5 6 3\n";
  std::ofstream(dir.file("pair.mtl")) << "newmtl red\nKd 0.9 0.1 0.1\nnewmtl green\nKd 0.1 0.8 0.2\n";
  const gt::test::RunResult r = gt::test::runGabortrace(
      dir, "render '" + dir.file("pair.obj") + "' -o '" + dir.file("pair.exr") + "' --res 64x48 --spp 1 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const gt::io::Image a =
      gt::io::withChannels(gt::io::readImage(dir.file("pair.exr")), {"albedo.R", "albedo.G", "albedo.B"});
  // The albedo AOV is the first hit's base colour, noise-free: pixels fully inside a
  // quad show its Kd exactly (edge pixels mix, hence the tolerance and the counts).
  auto near = [&](int x, int y, float r, float g, float b) {
    return std::abs(a.at(x, y, 0) - r) < 0.01f && std::abs(a.at(x, y, 1) - g) < 0.01f &&
           std::abs(a.at(x, y, 2) - b) < 0.01f;
  };
  int red = 0, green = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      red += near(x, y, 0.9f, 0.1f, 0.1f);
      green += near(x, y, 0.1f, 0.8f, 0.2f);
    }
  // The camera frames the 2x1 pair: each quad covers far more than 5 % of the image.
  const int enough = a.width * a.height / 20;
  EXPECT_GT(red, enough);
  EXPECT_GT(green, enough);
}
