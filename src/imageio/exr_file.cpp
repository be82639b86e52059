#include "imageio/exr_file.h"

#include <OpenEXR/openexr.h>

#include <Imath/half.h>
#include <libdeflate.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>
#include <vector>

namespace gt::io {

namespace {

// ZIP chunks hold 16 scanlines (the EXR format's rule for ZIP_COMPRESSION).
constexpr int kZipLines = 16;
// libdeflate's level 4: the files are as small as zlib's level 4 made them (OpenEXR's
// default) to 0.1 %, in half the time (docs/PERFORMANCE.md); float AOVs barely compress
// at any level.
constexpr int kDeflateLevel = 4;

// The core library reports through a callback; the last message of this thread's write.
thread_local std::string lastExrError;
void keepError(exr_const_context_t, exr_result_t, const char* message) { lastExrError = message ? message : ""; }

// A write context, finished (and freed) on every path; finish() reports the result of the
// last step, which writes the chunk offsets.
struct WriteContext {
  exr_context_t c = nullptr;
  ~WriteContext() {
    if (c) exr_finish(&c);
  }
  exr_result_t finish() {
    exr_context_t done = c;
    c = nullptr;
    return exr_finish(&done);
  }
};

struct CompressorFree {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// One chunk's bytes as the format lays them out before compression: line by line, and in
// each line every channel in the header's (sorted) order, its pixels little-endian.
void packChunk(const Image& image, bool half, const std::vector<int>& order, int y0, int lines,
               std::vector<uint8_t>& out) {
  const std::size_t size = half ? 2 : 4, w = std::size_t(image.width), channels = std::size_t(image.channels);
  out.resize(std::size_t(lines) * channels * w * size);
  uint8_t* p = out.data();
  for (int y = y0; y < y0 + lines; ++y) {
    const float* row = image.pixels.data() + std::size_t(y) * w * channels;
    for (int c : order)
      for (std::size_t x = 0; x < w; ++x) {
        const float v = row[x * channels + std::size_t(c)];
        if (half) {
          // Rounded by Imath (to nearest even), as OpenImageIO and OpenEXR's own writer did.
          const uint16_t h = Imath::half(v).bits();
          std::memcpy(p, &h, 2);
        } else {
          std::memcpy(p, &v, 4);
        }
        p += size;
      }
  }
}

// EXR's ZIP: bytes split into even and odd halves, then each byte stored as its difference
// from the one before (+128), then a zlib stream. Stored as packed when that is not smaller,
// which readers recognise by the sizes being equal.
void zipChunk(libdeflate_compressor* z, const std::vector<uint8_t>& packed, std::vector<uint8_t>& scratch,
              std::vector<uint8_t>& out) {
  const std::size_t n = packed.size(), half = (n + 1) / 2;
  scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch[(i & 1) ? half + i / 2 : i / 2] = packed[i];
  uint8_t previous = n ? scratch[0] : 0;
  for (std::size_t i = 1; i < n; ++i) {
    const uint8_t b = scratch[i];
    scratch[i] = uint8_t(int(b) - int(previous) + 128 + 256);
    previous = b;
  }
  out.resize(n);
  const std::size_t m = n > 1 ? libdeflate_zlib_compress(z, scratch.data(), n, out.data(), n - 1) : 0;
  if (m == 0) out = packed;  // did not fit in fewer bytes than packed
  else out.resize(m);
}

void check(exr_result_t r, const std::string& path, const char* what) {
  if (r == EXR_ERR_SUCCESS) return;
  std::string message = lastExrError.empty() ? exr_get_default_error_message(r) : lastExrError;
  throw IoError("cannot write '" + path + "': " + what + ": " + message);
}

}  // namespace

void writeExr(const std::string& temp, const std::string& path, const Image& image, bool half) {
  lastExrError.clear();
  // The header's channel order is by name; pixels are packed in that order.
  std::vector<int> order(std::size_t(image.channels));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return image.channelNames[std::size_t(a)] < image.channelNames[std::size_t(b)];
  });

  // Chunks are packed and compressed in parallel (ZIP is most of a small render's write),
  // then written in order.
  const int chunks = (image.height + kZipLines - 1) / kZipLines;
  std::vector<std::vector<uint8_t>> data(static_cast<std::size_t>(chunks));
  tbb::parallel_for(0, chunks, [&](int i) {
    thread_local std::unique_ptr<libdeflate_compressor, CompressorFree> z;
    if (!z) z.reset(libdeflate_alloc_compressor(kDeflateLevel));
    if (!z) return;  // out of memory: data[i] stays empty, caught below
    std::vector<uint8_t> packed, scratch;
    const int y0 = i * kZipLines;
    packChunk(image, half, order, y0, std::min(kZipLines, image.height - y0), packed);
    zipChunk(z.get(), packed, scratch, data[std::size_t(i)]);
  });
  for (const auto& d : data)
    if (d.empty()) throw IoError("cannot write '" + path + "': out of memory while compressing");

  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = keepError;
  WriteContext ctx;
  check(exr_start_write(&ctx.c, temp.c_str(), EXR_WRITE_FILE_DIRECTLY, &init), path, "cannot create the file");
  const exr_context_t c = ctx.c;
  int part = 0;
  check(exr_add_part(c, nullptr, EXR_STORAGE_SCANLINE, &part), path, "header");
  const int x0 = image.isPart() ? image.originX : 0, y0 = image.isPart() ? image.originY : 0;
  const exr_attr_box2i_t display = image.isPart()
                                       ? exr_attr_box2i_t{{0, 0}, {image.fullWidth - 1, image.fullHeight - 1}}
                                       : exr_attr_box2i_t{{0, 0}, {image.width - 1, image.height - 1}};
  const exr_attr_box2i_t window{{x0, y0}, {x0 + image.width - 1, y0 + image.height - 1}};
  const exr_attr_v2f_t centre{0.0f, 0.0f};
  check(exr_initialize_required_attr(c, part, &display, &window, 1.0f, &centre, 1.0f, EXR_LINEORDER_INCREASING_Y,
                                     EXR_COMPRESSION_ZIP),
        path, "header");
  for (int ch : order)
    check(exr_add_channel(c, part, image.channelNames[std::size_t(ch)].c_str(),
                          half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1),
          path, "channel");
  for (const auto& [name, value] : image.attributes)
    check(exr_attr_set_string(c, part, name.c_str(), value.c_str()), path, "attribute");
  check(exr_write_header(c), path, "header");
  for (int i = 0; i < chunks; ++i) {
    const auto& d = data[std::size_t(i)];
    check(exr_write_scanline_chunk(c, part, y0 + i * kZipLines, d.data(), d.size()), path, "pixels");
  }
  check(ctx.finish(), path, "finishing");
}

}  // namespace gt::io
