// Conversions between gt::io::Image and OpenImageIO's ImageBuf, for the analysis
// functions that hand the work to ImageBufAlgo.
#pragma once
#include <OpenImageIO/imagebuf.h>

#include "imageio/image.h"

namespace gt::io {

OIIO::ImageBuf toImageBuf(const Image& image);
// Reads every channel of `buf` as float; names come from the buffer's spec.
Image fromImageBuf(const OIIO::ImageBuf& buf);

}  // namespace gt::io
