// `gabortrace design`: the interactive noise design tool (docs/DESIGN_TOOL.md), a local
// web page served on 127.0.0.1 by design_server.h; the request handling is design_api.h.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

#include "app/commands.h"
#include "app/design_api.h"
#include "app/design_server.h"
#include "config/noise_json.h"
#include "scene/scene_loader.h"

#ifndef GABORTRACE_DESIGN_WEB_DIR
#define GABORTRACE_DESIGN_WEB_DIR ""
#endif

namespace gt::app {
namespace {

using nlohmann::json;

struct DesignOptions {
  std::string file, spec, webDir;
  int port = 8765;
};

[[noreturn]] void fail(const std::string& message) { throw CommandError(message); }

// The page's files: beside the executable (CMake copies them to build/src/app/design_web),
// else in the source tree the build was configured from.
std::string findWebDir(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path beside = exe.parent_path() / "design_web";
    if (std::filesystem::exists(beside / "index.html", ec)) return beside.string();
  }
  return GABORTRACE_DESIGN_WEB_DIR;
}

bool looksLikeScene(const json& j) {
  return j.is_object() && (j.contains("shapes") || j.contains("materials") || j.contains("camera"));
}

void runDesign(const DesignOptions& o) {
  if (o.port < 0 || o.port > 65535) fail("--port: must lie in [0, 65535], got " + std::to_string(o.port));
  if (!o.file.empty() && !o.spec.empty()) fail("give either --spec or a file, not both");
  json startSpec = config::toJson(gabor::NoiseParams{});
  json sceneJson = nullptr;
  std::string scenePath;
  const std::string path = o.spec.empty() ? o.file : o.spec;
  if (!path.empty()) {
    json doc;
    try {
      doc = config::readJsonFile(path);
    } catch (const config::ConfigError& e) {
      fail(e.what());
    }
    if (looksLikeScene(doc)) {
      try {
        scene::loadJsonScene(path);  // every error, with its pointer, before serving
      } catch (const scene::SceneError& e) {
        fail(e.what());
      }
      sceneJson = doc;
      scenePath = path;
      // Start from the scene's first noise slot.
      for (const char* section : {"textures", "noises"})
        if (doc.contains(section) && doc[section].is_object())
          for (auto it = doc[section].begin(); it != doc[section].end(); ++it)
            if (startSpec == config::toJson(gabor::NoiseParams{}) && it.value().contains("noise"))
              startSpec = config::toJson(config::parseNoiseSpec(it.value()["noise"], "", config::kSceneDefaultMode));
    } else {
      try {
        startSpec = config::toJson(config::parseNoiseSpec(doc));
      } catch (const config::ConfigError& e) {
        fail(path + ": " + e.what());
      }
    }
  }
  const std::string webDir = findWebDir(o.webDir);
  design::WebFiles files;
  try {
    files = design::WebFiles::load(webDir);
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  design::DesignServer server(design::DesignApi(startSpec, sceneJson, scenePath), std::move(files));
  int port = 0;
  try {
    port = server.bind(o.port);
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  std::printf("gabortrace design: open http://127.0.0.1:%d/ (serving on 127.0.0.1 only; Ctrl-C stops)\n", port);
  std::fflush(stdout);
  server.run();
}

}  // namespace

void addDesignCommand(CLI::App& app) {
  auto o = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design", "Interactive noise design tool: a local web page (127.0.0.1) with spectral widgets, live noise, "
                "spectrum and surface preview (docs/DESIGN_TOOL.md)");
  cmd->add_option("file", o->file, "a noise spec or a scene .json to start from (its noise slots go in the preview)");
  cmd->add_option("--spec", o->spec, "noise spec (docs/NOISE_FORMAT.md) or scene .json to start from");
  cmd->add_option("--port", o->port, "TCP port on 127.0.0.1; 0 = any free port")->capture_default_str();
  cmd->add_option("--web-dir", o->webDir, "directory holding index.html, design.js, design.css (default: beside the executable)");
  cmd->callback([o] { runDesign(*o); });
}

}  // namespace gt::app
