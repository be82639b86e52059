// A progress bar on stderr with elapsed time and ETA, redrawn at most ten times a
// second from whichever worker finishes a unit; silent when disabled or when stderr is
// not a terminal (so logs and CI output stay clean).
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>

namespace gt::render {

class Progress {
 public:
  Progress(int64_t totalUnits, bool enabled);
  ~Progress();
  void advance(int64_t units = 1);
  void finish();
  double elapsedSeconds() const;

 private:
  void draw(int64_t done, bool final);
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<int64_t> done_{0};
  std::mutex drawMutex_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace gt::render
