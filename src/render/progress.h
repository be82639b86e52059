// Render progress in pixels. Human: a bar on stderr with elapsed time and ETA, redrawn at
// most ten times a second from whichever worker finishes a tile; silent when disabled or
// when stderr is not a terminal (so logs and CI output stay clean). Machine: one JSON
// object per line on stdout, at most one a second plus a final one, for farm managers:
//   {"event":"progress","done_pixels":..,"total_pixels":..,"fraction":..,
//    "samples_per_second":..,"elapsed_seconds":..,"eta_seconds":..}
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>

namespace gt::render {

class Progress {
 public:
  enum class Mode { None, Bar, Json };
  // samplesPerUnit: samples per pixel, for the JSON rate.
  Progress(int64_t totalUnits, Mode mode, int samplesPerUnit = 1);
  Progress(int64_t totalUnits, bool enabled) : Progress(totalUnits, enabled ? Mode::Bar : Mode::None) {}
  ~Progress();
  void advance(int64_t units = 1);
  void finish();
  double elapsedSeconds() const;

 private:
  void draw(int64_t done, bool final);
  void printJson(int64_t done);
  int64_t total_;
  bool enabled_;  // the bar
  bool json_;
  int samplesPerUnit_;
  bool finished_ = false;
  std::atomic<int64_t> done_{0};
  std::mutex drawMutex_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace gt::render
