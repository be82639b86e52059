#include "imageio/content_hash.h"

#include <OpenImageIO/hash.h>

#include <fstream>
#include <vector>

#include "imageio/image.h"

namespace gt::io {

std::string hashFiles(const std::vector<std::string>& paths) {
  OIIO::SHA1 sha;
  std::vector<char> buffer(1 << 16);
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      const std::string marker = "unreadable:" + path;
      sha.append(marker.data(), marker.size());
      continue;
    }
    in.seekg(0, std::ios::end);
    const long long size = static_cast<long long>(in.tellg());
    in.seekg(0, std::ios::beg);
    sha.append(&size, sizeof size);
    while (in) {
      in.read(buffer.data(), std::streamsize(buffer.size()));
      if (in.gcount() > 0) sha.append(buffer.data(), std::size_t(in.gcount()));
    }
    if (in.bad()) throw IoError("cannot hash '" + path + "': read error");
  }
  return sha.digest();
}

std::string hashText(const std::string& text) {
  OIIO::SHA1 sha(text.data(), text.size());
  return sha.digest();
}

}  // namespace gt::io
