#include "imageio/exr_file.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <Imath/half.h>

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace gt::io {

void writeExr(const std::string& temp, const std::string& path, const Image& image, bool half) {
  // OpenEXR compresses blocks of scanlines on its own threads (ZIP is most of a small
  // render's write); as many as there are cores, set once.
  static const bool threads = [] {
    Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
    return true;
  }();
  (void)threads;
  try {
    const Imath::Box2i display =
        image.isPart() ? Imath::Box2i({0, 0}, {image.fullWidth - 1, image.fullHeight - 1})
                       : Imath::Box2i({0, 0}, {image.width - 1, image.height - 1});
    const int x0 = image.isPart() ? image.originX : 0, y0 = image.isPart() ? image.originY : 0;
    const Imath::Box2i data({x0, y0}, {x0 + image.width - 1, y0 + image.height - 1});
    Imf::Header header(display, data, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y, Imf::ZIP_COMPRESSION);
    for (const auto& [name, value] : image.attributes) header.insert(name, Imf::StringAttribute(value));
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    for (const std::string& name : image.channelNames) header.channels().insert(name, Imf::Channel(type));
    // OpenEXR does not convert float to half on output: half channels get a copy,
    // rounded by Imath's half(float) (to nearest even), as OpenImageIO rounded them.
    // Slices address pixel (x, y) of the data window as base + x * xs + y * ys, so the
    // base is moved back by the window's origin.
    std::vector<Imath::half> halves;
    if (half) halves.assign(image.pixels.begin(), image.pixels.end());
    const std::size_t size = half ? sizeof(Imath::half) : sizeof(float);
    const std::size_t xs = size * std::size_t(image.channels), ys = xs * std::size_t(image.width);
    const char* base =
        half ? reinterpret_cast<const char*>(halves.data()) : reinterpret_cast<const char*>(image.pixels.data());
    const char* origin = base - std::ptrdiff_t(x0) * std::ptrdiff_t(xs) - std::ptrdiff_t(y0) * std::ptrdiff_t(ys);
    Imf::FrameBuffer frame;
    for (int c = 0; c < image.channels; ++c)
      frame.insert(image.channelNames[std::size_t(c)],
                   Imf::Slice(type, const_cast<char*>(origin) + size * std::size_t(c), xs, ys));
    Imf::OutputFile file(temp.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    throw IoError("cannot write '" + path + "': " + e.what());
  }
}

}  // namespace gt::io
