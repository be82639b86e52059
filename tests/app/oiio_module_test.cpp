// OpenImageIO is a module loaded on first use (imageio/oiio_module.h): a render of
// procedural textures must not need it, and what does need it must say so clearly when it
// cannot be loaded.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "run_gabortrace.h"

namespace {

// Points the module search at `path` (by default a file that does not exist), for one test.
struct MissingModule {
  explicit MissingModule(const char* path = "/nonexistent/gabortrace_oiio.so") {
    setenv("GABORTRACE_OIIO_MODULE", path, 1);
  }
  ~MissingModule() { unsetenv("GABORTRACE_OIIO_MODULE"); }
};

}  // namespace

TEST(OiioModule, RenderWritesExrAndPngWithoutIt) {
  gt::test::ScratchDir dir;
  MissingModule missing;
  const auto r = gt::test::runGabortrace(dir, "render --res 32x24 --spp 1 --quiet -o '" + dir.file("r.exr") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"r.exr", "r.png"}));
}

TEST(OiioModule, WhatNeedsItSaysWhereItLookedAndFails) {
  gt::test::ScratchDir dir;
  MissingModule missing;
  // The spectrum's FFT is OpenImageIO's.
  const auto r = gt::test::runGabortrace(dir, "noise --size 32 --spectrum --quiet -o '" + dir.file("n.exr") + "'");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("gabortrace_oiio.so"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/gabortrace_oiio.so: no such file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("GABORTRACE_OIIO_MODULE"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("std::"), std::string::npos) << r.err;
  EXPECT_TRUE(dir.entries().empty());  // not even the noise image: the command failed
}

// A shared object that is not gabortrace's module (no interface number) is refused by
// name, not called into.
TEST(OiioModule, ASharedObjectOfAnotherKindIsRefused) {
  const char* other = "/lib/x86_64-linux-gnu/libz.so.1";  // zlib: loadable, no entry points of ours
  if (!std::filesystem::exists(other)) GTEST_SKIP() << other << " is not on this machine";
  gt::test::ScratchDir dir;
  MissingModule missing(other);
  const auto r = gt::test::runGabortrace(dir, "noise --size 32 --spectrum --quiet -o '" + dir.file("n.exr") + "'");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(std::string(other) + ": from another gabortrace build (module interface unknown"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

// The quickest start: nothing but the version (and no OpenImageIO to load for it).
TEST(OiioModule, VersionPrintsWithoutIt) {
  gt::test::ScratchDir dir;
  MissingModule missing;
  const auto r = gt::test::runGabortrace(dir, "--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "gabortrace " GABORTRACE_TEST_VERSION "\n");
}
