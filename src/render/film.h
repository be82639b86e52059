// The film: one crop window of the image, each pixel the average of its own samples
// (box filter, samples jittered inside the pixel: no pixel reads another's samples, so
// tiles are independent). Holds the beauty image and the first-hit AOVs.
#pragma once
#include <string>
#include <vector>

#include "imageio/image.h"
#include "render/integrator.h"

namespace gt::render {

// Channel layout of the EXR: beauty, then the AOV layers.
const std::vector<std::string>& filmChannelNames();

class Film {
 public:
  // The window [x0,x1) x [y0,y1) of the full image.
  Film(int x0, int y0, int x1, int y1);
  int x0() const { return x0_; }
  int y0() const { return y0_; }
  int width() const { return image_.width; }
  int height() const { return image_.height; }

  // Averages accumulated samples into pixel (x, y) (full-image coordinates). Each pixel is
  // written exactly once, by the thread that rendered it.
  void setPixel(int x, int y, const PathSample& mean);
  const io::Image& image() const { return image_; }
  io::Image& image() { return image_; }

 private:
  int x0_, y0_;
  io::Image image_;
};

// Accumulates a pixel's samples; NaN/Inf radiance samples are dropped and counted.
struct PixelAccumulator {
  PathSample sum;
  int count = 0;
  int rejected = 0;
  void add(const PathSample& s);
  PathSample mean() const;
};

// 8-bit-ready preview: beauty x 2^exposure, sRGB transfer curve, clamped to [0,1].
io::Image previewImage(const io::Image& film, float exposureStops);

}  // namespace gt::render
