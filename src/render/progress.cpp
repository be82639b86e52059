#include "render/progress.h"

#include <unistd.h>

#include <algorithm>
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

Progress::Progress(int64_t totalUnits, Mode mode, int samplesPerUnit)
    : total_(totalUnits > 0 ? totalUnits : 1),
      enabled_(mode == Mode::Bar && isatty(fileno(stderr))),
      json_(mode == Mode::Json),
      samplesPerUnit_(samplesPerUnit),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {}

Progress::~Progress() { finish(); }

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::advance(int64_t units) {
  int64_t done = done_.fetch_add(units) + units;
  if (!enabled_ && !json_) return;
  std::unique_lock<std::mutex> lock(drawMutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another worker is drawing; skip, never wait
  auto now = std::chrono::steady_clock::now();
  if (now - lastDraw_ < std::chrono::milliseconds(json_ ? 1000 : 100)) return;
  lastDraw_ = now;
  if (json_) printJson(done);
  else draw(done, false);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(drawMutex_);
  if (finished_) return;
  finished_ = true;
  if (json_) printJson(done_.load());
  if (enabled_) {
    draw(done_.load(), true);
    std::fputc('\n', stderr);
  }
}

void Progress::printJson(int64_t done) {
  const double elapsed = elapsedSeconds();
  const double fraction = std::min(1.0, double(done) / double(total_));
  const double rate = elapsed > 0 ? double(done) * samplesPerUnit_ / elapsed : 0.0;
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : -1;
  std::fprintf(stdout,
               "{\"event\":\"progress\",\"done_pixels\":%lld,\"total_pixels\":%lld,\"fraction\":%.4f,"
               "\"samples_per_second\":%.0f,\"elapsed_seconds\":%.3f,\"eta_seconds\":%.3f}\n",
               (long long)done, (long long)total_, fraction, rate, elapsed, eta);
  std::fflush(stdout);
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
