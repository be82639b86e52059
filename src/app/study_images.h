// Image helpers the studies share: a render's beauty channels, sRGB display encoding,
// error heat maps for montages, and printf-style number formatting for their tables.
#pragma once
#include <string>

#include "imageio/image.h"
#include "render/renderer.h"

namespace gt::app {

// The render's R, G, B channels as a 3-channel image.
io::Image beautyOf(const render::RenderResult& r);
// Linear to sRGB-encoded (IEC 61966-2-1), clamped to [0, 1].
float toSrgb(float v);
// Every channel of `linear` encoded with toSrgb.
io::Image display(const io::Image& linear);
// |image - reference| (mean over RGB) mapped through inferno, 0 .. `scale`; sRGB.
io::Image heatMap(const io::Image& img, const io::Image& ref, double scale);
// snprintf(f, v) as a string.
std::string fmt(const char* f, double v);

}  // namespace gt::app
