// What a render's EXR says about how it was made, so parts rendered apart (tiles on a
// farm, re-queued jobs) can be checked before they are assembled or skipped: the
// scene's content hash, the options that change pixels, spp, seed, frame, exposure and
// the gabortrace version, as "gabortrace:*" string attributes in the header.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "imageio/image.h"
#include "render/renderer.h"

namespace gt::render {

using Attributes = std::vector<std::pair<std::string, std::string>>;

struct RenderIdentity {
  std::string sceneHash;  // io::hashFiles(scene.inputFiles), or of the built-in scene
  std::string sceneName;  // informational only (paths differ between machines)
  int frame = 0;
  float exposure = 0.0f;  // of the PNG preview
};

// The attributes a render with these options writes. Threads, tile size and the crop do
// not change a pixel, so they are not recorded (the crop is the EXR data window).
Attributes renderAttributes(const RenderOptions& options, const RenderIdentity& id);

// The attributes two renders must share to be parts of one image (all but the name).
const std::vector<std::string>& identityAttributeNames();

// Why `image` is not the render these attributes describe, or "" if it is: a missing or
// different identity attribute, or no gabortrace attributes at all.
std::string identityMismatch(const io::Image& image, const Attributes& expected);

// Why `existing` (read back from disk) is not the output a render of `window` of a
// width x height image with `expected` attributes would write, or "" if it is: identity,
// channels, data and display window, and (unless allowIncomplete) completeness. What
// --skip-existing and --resume check.
std::string outputMismatch(const io::Image& existing, const Attributes& expected, const PixelWindow& window,
                           int width, int height, bool allowIncomplete = false);

// An interrupted or checkpointed render: "gabortrace:incomplete" and which tiles it
// holds ("gabortrace:tile_size", "gabortrace:tiles" = "XxY", "gabortrace:tiles_done" as
// ranges "0-13,15", "gabortrace:tiles_done_count" = "N of M").
Attributes incompleteAttributes(const TileProgress& tiles);
bool isIncomplete(const io::Image& image);
// The tiles an incomplete render holds; throws RenderError if the attributes are
// missing or malformed.
TileProgress tilesOf(const io::Image& image);

}  // namespace gt::render
