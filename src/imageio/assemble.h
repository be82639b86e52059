// Assembling an image from parts (EXR data windows inside one display window), as
// pbrt's `imgtool assemble` does: the parts must share channels and display window and
// cover it exactly, each pixel once. The image layer checks geometry only; what makes
// parts compatible beyond that (same scene, options) is the caller's to check.
#pragma once
#include <string>
#include <vector>

#include "imageio/image.h"

namespace gt::io {

// The whole image the parts tile. names[i] names parts[i] in messages. Channels are
// matched by name (EXR stores them sorted) and come out in the first part's order; the
// first part's attributes are kept. Throws IoError naming the offending files when a part
// is not a part, channels or display windows differ, parts overlap or leave a gap.
Image assembleParts(const std::vector<Image>& parts, const std::vector<std::string>& names);

}  // namespace gt::io
