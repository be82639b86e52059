// Interrupted and checkpointed renders (docs/RELIABILITY.md): SIGINT/SIGTERM write a
// valid EXR marked incomplete and exit 130; --resume finishes it bit-identically to an
// uninterrupted render; a second signal exits at once leaving no temporary and no
// broken output; --checkpoint writes resumable snapshots while rendering.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "../imageio/test_dir.h"
#include "imageio/image.h"
#include "test_env.h"

namespace fs = std::filesystem;

namespace {

// Long enough (several seconds on one thread) that a signal lands mid-render.
std::vector<std::string> renderArgs(const std::string& out, const std::string& spp = "24") {
  return {"render", std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/scenes/snake.json", "--res", "160x120", "--spp",
          spp, "--threads", "1", "--quiet", "-o", out};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

pid_t spawn(std::vector<std::string> args, const std::string& errFile) {
  args.insert(args.begin(), testEnv("GABORTRACE_BIN"));
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int waitStatus(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits (up to 60 s) for `path` to exist: the first checkpoint, proof that the render
// is under way with its signal handlers installed.
bool waitForFile(const std::string& path) {
  for (int i = 0; i < 6000; ++i) {
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

int run(std::vector<std::string> args, const std::string& errFile) { return waitStatus(spawn(std::move(args), errFile)); }

std::vector<std::string> with(std::vector<std::string> args, std::initializer_list<const char*> more) {
  for (const char* m : more) args.push_back(m);
  return args;
}

}  // namespace

TEST(Interrupt, SignalWritesAMarkedPartialAndResumeFinishesItBitIdentically) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("long.exr"), err = dir.path().string() + ".err";
  for (int sig : {SIGINT, SIGTERM}) {
    fs::remove(out);
    const pid_t pid = spawn(with(renderArgs(out), {"--checkpoint", "0.002"}), err);
    ASSERT_TRUE(waitForFile(out));
    kill(pid, sig);
    ASSERT_EQ(waitStatus(pid), 130) << "signal " << sig;
    const gt::io::Image partial = gt::io::readImage(out);  // valid: it reads back whole
    EXPECT_EQ(partial.attribute("gabortrace:incomplete"), "1");
    const std::string count = partial.attribute("gabortrace:tiles_done_count");  // "N of 20"
    EXPECT_NE(count.find(" of 20"), std::string::npos) << count;
    EXPECT_NE(count, "20 of 20");
    EXPECT_TRUE(fs::exists(dir.file("long.png")));
  }
  // Assemble does not take an incomplete render as a part (nor --skip-existing as done:
  // tests/render/part_metadata_test.cpp).
  EXPECT_NE(run({"assemble", out, "-o", dir.file("asm.exr")}, err), 0);
  EXPECT_NE(slurp(err).find("incomplete"), std::string::npos) << slurp(err);
  EXPECT_FALSE(fs::exists(dir.file("asm.exr")));

  ASSERT_EQ(run(with(renderArgs(out), {"--resume"}), err), 0);
  const gt::io::Image resumed = gt::io::readImage(out);
  EXPECT_EQ(resumed.attribute("gabortrace:incomplete"), "");
  ASSERT_EQ(run(renderArgs(dir.file("straight.exr")), err), 0);
  const gt::io::Image straight = gt::io::readImage(dir.file("straight.exr"));
  ASSERT_EQ(resumed.channelNames, straight.channelNames);
  EXPECT_EQ(std::memcmp(resumed.pixels.data(), straight.pixels.data(), straight.pixels.size() * sizeof(float)), 0);
  EXPECT_EQ(resumed.attributes, straight.attributes);
  fs::remove(err);
}

TEST(Interrupt, ResumeRefusesAnotherRendersOutputAndLeavesIt) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("a.exr"), err = dir.path().string() + ".err";
  ASSERT_EQ(run(renderArgs(out, "1"), err), 0);
  const std::string before = slurp(out);
  EXPECT_EQ(run(with(renderArgs(out, "2"), {"--resume"}), err), 1);
  EXPECT_NE(slurp(err).find("--resume: '" + out + "' is not this render's output: spp is '1', expected '2'"),
            std::string::npos)
      << slurp(err);
  EXPECT_EQ(slurp(out), before);
  // A complete output of the same render is left as it is.
  EXPECT_EQ(run(with(renderArgs(out, "1"), {"--resume"}), err), 0);
  EXPECT_EQ(slurp(out), before);
  fs::remove(err);
}

TEST(Interrupt, SecondSignalExitsAtOnceLeavingNoTemporaryOrBrokenFile) {
  gt::test::ScratchDir dir;
  const std::string out = dir.file("twice.exr"), err = dir.path().string() + ".err";
  const pid_t pid = spawn(with(renderArgs(out), {"--checkpoint", "0.001"}), err);
  ASSERT_TRUE(waitForFile(out));
  kill(pid, SIGINT);
  kill(pid, SIGINT);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(waitStatus(pid), 130);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));  // not the rest of the render
  for (const std::string& name : dir.entries()) EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
  const gt::io::Image left = gt::io::readImage(out);  // the last checkpoint, whole
  EXPECT_EQ(left.attribute("gabortrace:incomplete"), "1");
  fs::remove(err);
}
