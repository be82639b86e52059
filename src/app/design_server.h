// The HTTP side of `gabortrace design`: cpp-httplib bound to 127.0.0.1 only, routing
// requests to DesignApi (design_api.h) and to the page's files. httplib stays inside
// design_server.cpp.
#pragma once
#include <cstddef>
#include <memory>
#include <string>

#include "app/design_api.h"

namespace gt::app::design {

class DesignServer {
 public:
  // Requests with a body larger than `maxBody` bytes get 413 unread.
  DesignServer(DesignApi api, WebFiles files, std::size_t maxBody = 4u << 20);
  ~DesignServer();
  DesignServer(const DesignServer&) = delete;
  DesignServer& operator=(const DesignServer&) = delete;

  // Binds 127.0.0.1:port (0: any free port) and returns the port; throws
  // std::runtime_error if it cannot.
  int bind(int port);
  // Serves until stop() (blocking; call bind() first).
  void run();
  void stop();
  bool running() const;  // run() is accepting connections

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gt::app::design
