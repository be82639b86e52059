#include "app/design_server.h"

#include <httplib.h>

#include <exception>
#include <stdexcept>

namespace gt::app::design {

struct DesignServer::Impl {
  DesignApi api;
  WebFiles files;
  httplib::Server server;
  int port = 0;
};

namespace {

void send(const Reply& r, httplib::Response& res) {
  res.status = r.status;
  for (const auto& [k, v] : r.headers) res.set_header(k, v);
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_content(r.body, r.contentType);
}

}  // namespace

DesignServer::DesignServer(DesignApi api, WebFiles files, std::size_t maxBody)
    : impl_(new Impl{std::move(api), std::move(files), {}, 0}) {
  httplib::Server& s = impl_->server;
  Impl* self = impl_.get();
  s.set_payload_max_length(maxBody);
  // Only requests addressed to this server by name (no DNS rebinding of some other host
  // name onto 127.0.0.1 can drive it from a web page).
  s.set_pre_routing_handler([self](const httplib::Request& req, httplib::Response& res) {
    const std::string host = req.get_header_value("Host"), port = ":" + std::to_string(self->port);
    if (host == "127.0.0.1" + port || host == "localhost" + port) return httplib::Server::HandlerResponse::Unhandled;
    send(badRequest("unexpected Host header (use http://127.0.0.1" + port + "/)"), res);
    res.status = 403;
    return httplib::Server::HandlerResponse::Handled;
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    send(Reply{500, "application/json", R"({"error":"internal error while handling the request"})", {}}, res);
  });
  s.Get("/api/state", [self](const httplib::Request&, httplib::Response& res) { send(self->api.state(), res); });
  s.Post("/api/spec", [self](const httplib::Request& req, httplib::Response& res) { send(self->api.canonical(req.body), res); });
  s.Post("/api/noise", [self](const httplib::Request& req, httplib::Response& res) { send(self->api.noise(req.body), res); });
  s.Post("/api/spectrum",
         [self](const httplib::Request& req, httplib::Response& res) { send(self->api.spectrum(req.body), res); });
  s.Post("/api/preview",
         [self](const httplib::Request& req, httplib::Response& res) { send(self->api.preview(req.body), res); });
  // Every other GET is a file lookup by name in the page's table (never a file-system path).
  s.Get(".*", [self](const httplib::Request& req, httplib::Response& res) { send(self->files.serve(req.path), res); });
}

DesignServer::~DesignServer() { stop(); }

int DesignServer::bind(int port) {
  httplib::Server& s = impl_->server;
  const int bound = port == 0 ? s.bind_to_any_port("127.0.0.1") : (s.bind_to_port("127.0.0.1", port) ? port : -1);
  if (bound <= 0)
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(port) + " (is the port in use?)");
  impl_->port = bound;
  return bound;
}

void DesignServer::run() { impl_->server.listen_after_bind(); }

bool DesignServer::running() const { return impl_->server.is_running(); }

void DesignServer::stop() {
  if (impl_ && impl_->server.is_running()) impl_->server.stop();
}

}  // namespace gt::app::design
