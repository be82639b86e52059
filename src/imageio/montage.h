// Labelled image montages (OIIO paste + render_text), for study reports: tiles laid out
// in a grid, each with a caption above it.
#pragma once
#include <string>
#include <vector>

#include "imageio/image.h"

namespace gt::io {

struct MontageTile {
  Image image;         // 3 channels, display values in [0, 1] (already tone mapped)
  std::string label;   // one or two lines ('\n'), drawn above the image
};

// Tiles of possibly different sizes in `columns` columns; each cell is as large as the
// largest tile. Labels use the DejaVu Sans font (fonts-dejavu-core); throws IoError if
// the font is missing.
Image montage(const std::vector<MontageTile>& tiles, int columns);

}  // namespace gt::io
