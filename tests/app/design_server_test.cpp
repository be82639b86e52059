// The design tool's HTTP server (src/app/design_server.h) over a real socket: bound to
// 127.0.0.1, 400s and 413s for bad requests, no file outside its own page served, and
// still serving after all of them.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "app/design_server.h"
#include "config/noise_json.h"
#include "test_env.h"

namespace {

using gt::app::design::DesignApi;
using gt::app::design::DesignServer;
using gt::app::design::WebFiles;
using nlohmann::json;

class DesignServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<DesignServer>(
        DesignApi(gt::config::toJson(gabor::NoiseParams{})),
        WebFiles::load(std::string(testEnv("GABORTRACE_SOURCE_DIR")) + "/src/app/design_web"), 64 * 1024);
    port_ = server_->bind(0);
    thread_ = std::thread([this] { server_->run(); });
    for (int i = 0; i < 500 && !server_->running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ASSERT_TRUE(server_->running());
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    return c;
  }
  std::unique_ptr<DesignServer> server_;
  std::thread thread_;
  int port_ = 0;
};

TEST_F(DesignServerTest, ServesThePage) {
  auto c = client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("design.js"), std::string::npos);
  r = c.Get("/design.css");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/css; charset=utf-8");
}

TEST_F(DesignServerTest, PathTraversalGetsNothing) {
  auto c = client();
  for (const char* p : {"/../CMakeLists.txt", "/../../src/app/design_api.cpp", "/%2e%2e/%2e%2e/CMakeLists.txt",
                        "/..%2fCMakeLists.txt", "/design_web/../../README.md", "/etc/passwd", "/%2fetc%2fpasswd",
                        "/index.html%00.js", "/api/../../CMakeLists.txt", "/.git/config", "/design.js/.."}) {
    auto r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_TRUE(r->status == 404 || r->status == 400) << p << " -> " << r->status;
    EXPECT_EQ(r->body.find("cmake_minimum_required"), std::string::npos) << p;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << p;
  }
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(DesignServerTest, BadRequestsAre400AndTheServerKeepsServing) {
  auto c = client();
  auto r = c.Post("/api/noise", "{\"spec\": {\"a\": NaN}}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_TRUE(json::parse(r->body).contains("error"));
  r = c.Post("/api/noise", R"({"spec": {"layers": [{"a": -1}]}})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(json::parse(r->body)["pointer"], "/spec/layers/0/a");
  r = c.Post("/api/spectrum", "not json", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  r = c.Post("/api/preview", R"({"spec": {}, "width": 100000})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  // Still serving, and a good request works.
  r = c.Post("/api/noise", R"({"spec": {"impulses": 30}, "size": 32})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body.size(), 32u * 32u * 4u);
}

TEST_F(DesignServerTest, OversizedBodyIs413) {
  auto c = client();
  const std::string big(200 * 1024, ' ');
  auto r = c.Post("/api/noise", "{\"spec\": {}" + big + "}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(DesignServerTest, ForeignHostHeaderIsRefused) {
  auto c = client();
  auto r = c.Get("/", {{"Host", "evil.example:80"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
}

TEST(DesignServer, BindsLoopbackOnly) {
  DesignServer s(DesignApi(gt::config::toJson(gabor::NoiseParams{})), WebFiles{});
  const int port = s.bind(0);
  ASSERT_GT(port, 0);
  std::thread t([&] { s.run(); });
  for (int i = 0; i < 500 && !s.running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  // Reachable on loopback...
  httplib::Client local("127.0.0.1", port);
  auto r = local.Get("/api/state");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  // ...and on no other address of this machine.
  int others = 0;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    for (ifaddrs* i = list; i; i = i->ifa_next) {
      if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
      sockaddr_in a = *reinterpret_cast<sockaddr_in*>(i->ifa_addr);
      if ((ntohl(a.sin_addr.s_addr) >> 24) == 127) continue;
      a.sin_port = htons(uint16_t(port));
      const int fd = socket(AF_INET, SOCK_STREAM, 0);
      ASSERT_GE(fd, 0);
      EXPECT_NE(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << "reachable on " << inet_ntoa(a.sin_addr);
      close(fd);
      ++others;
    }
    freeifaddrs(list);
  }
  std::printf("checked %d non-loopback IPv4 addresses\n", others);
  s.stop();
  t.join();
}

}  // namespace
