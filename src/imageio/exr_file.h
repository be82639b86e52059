// OpenEXR files written through OpenEXR itself, without OpenImageIO (oiio_module.h says
// why): float or half channels with their names, the data and display windows and the
// string attributes, ZIP-compressed scanlines, as OpenImageIO wrote them before.
#pragma once
#include <string>

#include "imageio/image.h"

namespace gt::io {

// Writes `image` (already checked by writeImage) to `temp`; messages name `path`.
void writeExr(const std::string& temp, const std::string& path, const Image& image, bool half);

}  // namespace gt::io
