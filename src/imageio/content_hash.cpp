#include "imageio/content_hash.h"

#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <vector>

#include "imageio/image.h"

namespace gt::io {

namespace {

// SHA-1 through OpenSSL's libcrypto (already in the process for the design server's
// cpp-httplib). It replaced OpenImageIO_Util's SHA1, whose start-up (a ustring table
// built by static constructors) cost every gabortrace process ~14 ms. The digest is
// printed as OpenImageIO printed it, upper-case hex, so existing manifests still match.
class Sha1 {
 public:
  Sha1() : ctx_(EVP_MD_CTX_new()) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha1(), nullptr) != 1) throw IoError("SHA-1 is not available");
  }
  void append(const void* data, std::size_t size) {
    if (EVP_DigestUpdate(ctx_.get(), data, size) != 1) throw IoError("SHA-1 update failed");
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md, &n) != 1) throw IoError("SHA-1 digest failed");
    static const char digits[] = "0123456789ABCDEF";
    std::string out;
    for (unsigned int k = 0; k < n; ++k) out += digits[md[k] >> 4], out += digits[md[k] & 15];
    return out;
  }

 private:
  struct Free {
    void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
  };
  std::unique_ptr<EVP_MD_CTX, Free> ctx_;
};

}  // namespace

std::string hashFiles(const std::vector<std::string>& paths) {
  Sha1 sha;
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
  return sha.hex();
}

std::string hashText(const std::string& text) {
  Sha1 sha;
  sha.append(text.data(), text.size());
  return sha.hex();
}

}  // namespace gt::io
