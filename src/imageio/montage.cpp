#include "imageio/montage.h"

#include "imageio/oiio_module.h"

namespace gt::io {

Image montage(const std::vector<MontageTile>& tiles, int columns) {
  if (tiles.empty() || columns < 1) throw IoError("montage: no tiles");
  for (const MontageTile& t : tiles)
    if (t.image.channels != 3) throw IoError("montage: tiles must have 3 channels");
  // ImageBufAlgo::paste and render_text, in the OpenImageIO module.
  return oiioImageio("to lay out a montage").montage(tiles, columns);
}

}  // namespace gt::io
