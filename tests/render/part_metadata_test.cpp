// A render's identity attributes: everything that changes a pixel is recorded, and
// what --skip-existing and assemble compare tells a matching output from each kind of
// mismatch.
#include "render/part_metadata.h"

#include <gtest/gtest.h>

#include "render/film.h"
#include "render/render_error.h"

using namespace gt::render;

namespace {

RenderOptions options() {
  RenderOptions o;
  o.width = 64, o.height = 48, o.spp = 8, o.maxDepth = 3, o.seed = 5;
  return o;
}

gt::io::Image outputOf(const RenderOptions& o, const RenderIdentity& id, const PixelWindow& w) {
  gt::io::Image img(w.x1 - w.x0, w.y1 - w.y0, filmChannelNames());
  if (w.x0 != 0 || w.y0 != 0 || w.x1 != o.width || w.y1 != o.height)
    img.originX = w.x0, img.originY = w.y0, img.fullWidth = o.width, img.fullHeight = o.height;
  img.attributes = renderAttributes(o, id);
  return img;
}

}  // namespace

TEST(PartMetadata, EveryPixelChangingOptionChangesTheIdentity) {
  const RenderIdentity id{"abc", "scene.json", 2, 0.5f};
  const Attributes base = renderAttributes(options(), id);
  const gt::io::Image img = outputOf(options(), id, {0, 64, 0, 48});
  EXPECT_EQ(identityMismatch(img, base), "");
  auto differs = [&](RenderOptions o, RenderIdentity i) { return identityMismatch(img, renderAttributes(o, i)); };
  RenderOptions o = options();
  o.spp = 9;
  EXPECT_NE(differs(o, id).find("spp is '8', expected '9'"), std::string::npos);
  o = options(), o.seed = 6;
  EXPECT_NE(differs(o, id).find("seed"), std::string::npos);
  o = options(), o.maxDepth = 4;
  EXPECT_NE(differs(o, id).find("max_depth=3"), std::string::npos);
  o = options(), o.width = 65;
  EXPECT_NE(differs(o, id).find("res=64x48"), std::string::npos);
  o = options(), o.pixelFilterSigma = 0.5f;
  EXPECT_NE(differs(o, id).find("pixel_sigma"), std::string::npos);
  RenderIdentity j = id;
  j.sceneHash = "abd";
  EXPECT_NE(differs(options(), j).find("scene_hash"), std::string::npos);
  j = id, j.frame = 3;
  EXPECT_NE(differs(options(), j).find("frame"), std::string::npos);
  // Threads, tile size and the scene's path do not change a pixel.
  o = options(), o.threads = 7, o.tileSize = 8;
  j = id, j.sceneName = "/elsewhere/scene.json";
  EXPECT_EQ(differs(o, j), "");
  EXPECT_NE(identityMismatch(gt::io::Image(4, 4, {"R"}), base).find("not a gabortrace render"), std::string::npos);
}

TEST(PartMetadata, OutputMismatchChecksTheWindowAndChannels) {
  const RenderIdentity id{"abc", "scene.json", 0, 0.0f};
  const RenderOptions o = options();
  const Attributes want = renderAttributes(o, id);
  const PixelWindow band{0, 64, 12, 24};
  EXPECT_EQ(outputMismatch(outputOf(o, id, band), want, band, 64, 48), "");
  EXPECT_EQ(outputMismatch(outputOf(o, id, {0, 64, 0, 48}), want, PixelWindow{}, 64, 48), "");
  EXPECT_NE(outputMismatch(outputOf(o, id, band), want, PixelWindow{0, 64, 24, 36}, 64, 48).find("holds pixels"),
            std::string::npos);
  EXPECT_NE(outputMismatch(outputOf(o, id, band), want, PixelWindow{}, 64, 48), "");  // a part is not the whole
  gt::io::Image rgb = outputOf(o, id, band);
  rgb = gt::io::Image(rgb.width, rgb.height, {"R", "G", "B"});
  rgb.attributes = want;
  EXPECT_NE(outputMismatch(rgb, want, band, 64, 48).find("channels"), std::string::npos);
}

TEST(PartMetadata, IncompleteRendersRoundTripTheirTilesAndAreNotTakenAsDone) {
  TileProgress t{16, 5, 3, std::vector<uint8_t>(15, 0)};
  for (int i : {0, 1, 2, 4, 7, 8, 9, 14}) t.done[i] = 1;
  const RenderIdentity id{"abc", "scene.json", 0, 0.0f};
  const RenderOptions o = options();
  gt::io::Image img = outputOf(o, id, {0, 64, 0, 48});
  for (const auto& a : incompleteAttributes(t)) img.attributes.push_back(a);
  EXPECT_EQ(img.attribute("gabortrace:tiles_done"), "0-2,4,7-9,14");
  EXPECT_EQ(img.attribute("gabortrace:tiles_done_count"), "8 of 15");
  ASSERT_TRUE(isIncomplete(img));
  const TileProgress back = tilesOf(img);
  EXPECT_EQ(back.tileSize, 16);
  EXPECT_EQ(back.tilesX, 5);
  EXPECT_EQ(back.tilesY, 3);
  EXPECT_EQ(back.done, t.done);
  // --skip-existing re-renders it; --resume (allowIncomplete) takes it.
  const Attributes want = renderAttributes(o, id);
  EXPECT_NE(outputMismatch(img, want, PixelWindow{}, 64, 48).find("incomplete"), std::string::npos);
  EXPECT_EQ(outputMismatch(img, want, PixelWindow{}, 64, 48, true), "");
  // Malformed tile lists are refused, not guessed.
  for (const char* bad : {"3-1", "15", "0-2,x", "-1"}) {
    gt::io::Image m = img;
    for (auto& a : m.attributes)
      if (a.first == "gabortrace:tiles_done") a.second = bad;
    EXPECT_THROW(tilesOf(m), RenderError) << bad;
  }
}
