// The scene identity written into EXR headers and farm manifests: SHA-1 in upper-case
// hex, over each file's size (int64, little-endian) and bytes. The expected digests are
// FIPS 180's test vectors and, for files, Python's hashlib over the same bytes, so a
// change of library or of the framing would fail here rather than silently split parts
// rendered by different builds.
#include "imageio/content_hash.h"

#include <fstream>

#include <gtest/gtest.h>

#include "test_dir.h"

namespace gt::io {
namespace {

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

TEST(ContentHash, TextDigestsAreSha1InUpperCaseHex) {
  EXPECT_EQ(hashText(""), "DA39A3EE5E6B4B0D3255BFEF95601890AFD80709");
  EXPECT_EQ(hashText("abc"), "A9993E364706816ABA3E25717850C26C9CD0D89D");
  EXPECT_EQ(hashText("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "84983E441C3BD26EBAAE4AA1F95129E5E54670F1");
  const std::string million(1000000, 'a');  // longer than any one buffer
  EXPECT_EQ(hashText(million), "34AA973CD4C4DAA4F61EEB2BDBAD27316534016F");
}

TEST(ContentHash, FilesHashTheirSizesAndBytesInOrderNotTheirPaths) {
  test::ScratchDir dir;
  writeFile(dir.file("a.obj"), "abc");
  writeFile(dir.file("copy.obj"), "abc");
  writeFile(dir.file("empty.obj"), "");
  // hashlib.sha1(struct.pack('<q', 3) + b'abc'), and then + struct.pack('<q', 0).
  EXPECT_EQ(hashFiles({dir.file("a.obj")}), "5EF511CE7F60FE75173361A87BB91D36E30E9193");
  EXPECT_EQ(hashFiles({dir.file("copy.obj")}), hashFiles({dir.file("a.obj")}));
  EXPECT_EQ(hashFiles({dir.file("a.obj"), dir.file("empty.obj")}), "8F47A6DD18D48DDC8136543EAEBF6F39C5A42515");
  EXPECT_NE(hashFiles({dir.file("empty.obj"), dir.file("a.obj")}), hashFiles({dir.file("a.obj"), dir.file("empty.obj")}));
  // The size framing: "ab" + "c" is not "abc".
  writeFile(dir.file("ab.obj"), "ab");
  writeFile(dir.file("c.obj"), "c");
  EXPECT_NE(hashFiles({dir.file("ab.obj"), dir.file("c.obj")}), hashFiles({dir.file("a.obj")}));
  // A file larger than the 64 KiB read buffer.
  const std::string big(200000, 'x');
  writeFile(dir.file("big.obj"), big);
  EXPECT_EQ(hashFiles({dir.file("big.obj")}), hashText(std::string("\x40\x0d\x03\0\0\0\0\0", 8) + big));
}

TEST(ContentHash, AnUnreadableFileCountsByNameAndDiffersFromAnyContent) {
  EXPECT_EQ(hashFiles({"/nonexistent/x.obj"}), "F805AE50C105DCA45B479F32A0BB2025FC8EAA9C");
  EXPECT_EQ(hashFiles({"/nonexistent/x.obj"}), hashText("unreadable:/nonexistent/x.obj"));
  EXPECT_NE(hashFiles({"/nonexistent/x.obj"}), hashFiles({"/nonexistent/y.obj"}));
}

}  // namespace
}  // namespace gt::io
