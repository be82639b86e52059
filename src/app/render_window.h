// Which pixels of the image a `gabortrace render` makes: the whole image, pbrt's
// --cropwindow (fractions), --pixelbounds (pixels), or tile I of N for a job array.
// Every error is a CommandError naming the flag.
#pragma once
#include <string>

#include "render/renderer.h"

namespace gt::app {

// "x0,x1,y0,y1" as fractions in [0,1]: pixels [ceil(W x0), ceil(W x1)) x [ceil(H y0), ceil(H y1)).
render::PixelWindow parseCrop(const std::string& text, int width, int height);

// "x0,x1,y0,y1" in pixels: [x0, x1) x [y0, y1), inside the image.
render::PixelWindow parsePixelBounds(const std::string& text, int width, int height);

// "I/N": the I-th (0-based, as Slurm's and OpenJD's array indices run) of N bands of
// whole rows, rows [floor(I H / N), floor((I+1) H / N)). N <= H so no band is empty.
render::PixelWindow parseTile(const std::string& text, int width, int height);

}  // namespace gt::app
