// 8-bit PNG files written through libpng itself, without OpenImageIO (oiio_module.h says
// why): 1-4 channels (grey, grey+alpha, RGB, RGBA), the same bytes OpenImageIO wrote.
#pragma once
#include <string>

#include "imageio/image.h"

namespace gt::io {

// Writes `image` (already checked by writeImage; at most 4 channels) to `temp`, quantised
// to 8 bits; messages name `path`. As OpenImageIO did, a channel named "A" is the alpha
// and colour is stored un-premultiplied by it (PNG alpha is straight).
void writePng(const std::string& temp, const std::string& path, const Image& image);

}  // namespace gt::io
