// Runs the gabortrace binary (GABORTRACE_BIN, tests/test_env.h) as a user would, with its
// stdout and stderr captured through files in the test's scratch directory.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../imageio/test_dir.h"
#include "test_env.h"

namespace gt::test {

struct RunResult {
  int code = -1;  // exit status; -1 if it did not exit normally
  std::string out, err;
};

// `args` are passed to the shell as they are: quote paths with '...'.
inline RunResult runGabortrace(const ScratchDir& dir, const std::string& args) {
  const char* bin = testEnv("GABORTRACE_BIN");
  if (!bin) throw std::runtime_error("GABORTRACE_BIN is not set");
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = std::string("'") + bin + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

}  // namespace gt::test
