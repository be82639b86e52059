#include "render/progress.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace gt::render {

namespace {
std::string clock(double seconds) {
  if (!(seconds >= 0) || seconds > 359999) return "--:--";
  int s = int(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%02d:%02d", s / 60, s % 60);
  return buf;
}
}  // namespace

Progress::Progress(int64_t totalUnits, bool enabled)
    : total_(totalUnits > 0 ? totalUnits : 1),
      enabled_(enabled && isatty(fileno(stderr))),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {}

Progress::~Progress() { finish(); }

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::advance(int64_t units) {
  int64_t done = done_.fetch_add(units) + units;
  if (!enabled_) return;
  std::unique_lock<std::mutex> lock(drawMutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another worker is drawing; skip, never wait
  auto now = std::chrono::steady_clock::now();
  if (now - lastDraw_ < std::chrono::milliseconds(100)) return;
  lastDraw_ = now;
  draw(done, false);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(drawMutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) {
    draw(done_.load(), true);
    std::fputc('\n', stderr);
  }
}

void Progress::draw(int64_t done, bool final) {
  constexpr int kWidth = 40;
  double fraction = double(done) / double(total_);
  if (fraction > 1) fraction = 1;
  int filled = int(fraction * kWidth);
  std::string bar(std::size_t(filled), '=');
  if (filled < kWidth) bar += '>', bar += std::string(std::size_t(kWidth - filled - 1), ' ');
  double elapsed = elapsedSeconds();
  double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : -1;
  std::fprintf(stderr, "\r[%s] %3d%%  elapsed %s  ETA %s ", bar.c_str(), int(fraction * 100 + 0.5),
               clock(elapsed).c_str(), final ? "00:00" : clock(eta).c_str());
  std::fflush(stderr);
}

}  // namespace gt::render
