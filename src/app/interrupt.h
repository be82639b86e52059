// SIGINT, SIGTERM and SIGHUP during a long command: the first asks it to stop (the
// render takes no new tiles and writes what it has, marked incomplete), a second exits
// at once with status 130, removing temporaries in flight so no file is half-written.
#pragma once
#include <atomic>

namespace gt::app {

class InterruptScope {
 public:
  InterruptScope();   // installs the handlers
  ~InterruptScope();  // restores the previous ones
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  // Set by the first signal; what RenderOptions::cancel points at.
  static const std::atomic<bool>& requested();
  static int signalNumber();  // the first signal's number, 0 if none
};

}  // namespace gt::app
