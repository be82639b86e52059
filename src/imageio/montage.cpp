#include "imageio/montage.h"

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>

#include "imageio/imagebuf_convert.h"

namespace gt::io {

Image montage(const std::vector<MontageTile>& tiles, int columns) {
  if (tiles.empty() || columns < 1) throw IoError("montage: no tiles");
  int cellW = 0, cellH = 0;
  for (const MontageTile& t : tiles) {
    if (t.image.channels != 3) throw IoError("montage: tiles must have 3 channels");
    cellW = std::max(cellW, t.image.width);
    cellH = std::max(cellH, t.image.height);
  }
  const int fontSize = std::clamp(cellW / 14, 11, 18);
  const int labelH = 2 * fontSize + fontSize / 2 + 4, pad = 6;
  const int rows = (int(tiles.size()) + columns - 1) / columns;
  const int W = columns * (cellW + pad) + pad, H = rows * (cellH + labelH + pad) + pad;
  OIIO::ImageBuf out(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  const float background[3] = {0.12f, 0.12f, 0.12f};
  OIIO::ImageBufAlgo::fill(out, background);
  const float white[3] = {0.95f, 0.95f, 0.95f};
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    const int cx = pad + int(k % columns) * (cellW + pad), cy = pad + int(k / columns) * (cellH + labelH + pad);
    OIIO::ImageBuf tile = toImageBuf(tiles[k].image);
    if (!OIIO::ImageBufAlgo::paste(out, cx, cy + labelH, 0, 0, tile)) throw IoError("montage: " + out.geterror());
    const std::string& label = tiles[k].label;
    const std::size_t nl = label.find('\n');
    const std::string lines[2] = {label.substr(0, nl), nl == std::string::npos ? "" : label.substr(nl + 1)};
    for (int l = 0; l < 2; ++l)
      if (!lines[l].empty() &&
          !OIIO::ImageBufAlgo::render_text(out, cx, cy + fontSize * (l + 1) + 2 * l, lines[l], fontSize, "DejaVuSans", white))
        throw IoError("montage: cannot draw labels (is fonts-dejavu-core installed?): " + out.geterror());
  }
  return fromImageBuf(out);
}

}  // namespace gt::io
