#include "app/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include "imageio/atomic_file.h"

namespace gt::app {
namespace {

std::atomic<bool> stopRequested{false};
std::atomic<int> firstSignal{0};
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction previous[3];

extern "C" void onSignal(int sig) {
  if (stopRequested.exchange(true)) {
    // Second signal: no waiting for tiles or writes. Only async-signal-safe calls.
    io::removeTemporariesInFlight();
    _exit(130);
  }
  firstSignal.store(sig);
  static const char note[] = "\ninterrupted: finishing the tiles in flight and writing what is done (again to quit now)\n";
  [[maybe_unused]] ssize_t n = write(STDERR_FILENO, note, sizeof note - 1);
}

}  // namespace

InterruptScope::InterruptScope() {
  stopRequested.store(false);
  firstSignal.store(0);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &sa, &previous[i]);
}

InterruptScope::~InterruptScope() {
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &previous[i], nullptr);
}

const std::atomic<bool>& InterruptScope::requested() { return stopRequested; }
int InterruptScope::signalNumber() { return firstSignal.load(); }

}  // namespace gt::app
