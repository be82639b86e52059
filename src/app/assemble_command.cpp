// `gabortrace assemble parts... -o full.exr`: joins render parts (tiles from --tile,
// --crop or --pixelbounds, rendered anywhere) into the image one render would have
// made, bit for bit, after checking they are parts of the same render (scene hash,
// options, spp, seed, frame, version) and tile the image exactly. Writes nothing on error.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/memory_budget.h"
#include "imageio/assemble.h"
#include "imageio/image.h"
#include "render/film.h"
#include "render/part_metadata.h"
#include "render/renderer.h"

namespace gt::app {
namespace {

struct AssembleOptions {
  std::vector<std::string> parts;
  std::string output, maxMemory;
  bool quiet = false;
};

[[noreturn]] void fail(const std::string& message) { throw CommandError(message); }

std::vector<std::string> sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

void run(const AssembleOptions& o) {
  const std::filesystem::path out(o.output);
  std::string ext = out.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".exr") fail("-o: the output must be an .exr file (a .png preview is written beside it), got '" + o.output + "'");
  if (!out.parent_path().empty() && !std::filesystem::is_directory(out.parent_path()))
    fail("-o: directory '" + out.parent_path().string() + "' does not exist");

  // Every part and the full image are in memory at once: check the headers' sizes first.
  {
    double needed = 0, fullPixels = 0;
    for (const std::string& path : o.parts) {
      io::ImageSize size;
      try {
        size = io::readImageSize(path);
      } catch (const io::IoError& e) {
        fail(std::string("assemble: ") + e.what());
      }
      needed += double(size.width) * size.height * size.channels * sizeof(float);
      fullPixels = double(size.fullWidth) * size.fullHeight;
    }
    needed += fullPixels * (double(render::filmChannelNames().size()) * 2 + 3) * sizeof(float);
    requireMemory(needed, parseMemoryBudget("--max-memory", o.maxMemory), "assembling " + std::to_string(o.parts.size()) + " parts",
                  "raise --max-memory");
  }
  std::vector<io::Image> parts;
  for (const std::string& path : o.parts) {
    try {
      parts.push_back(io::readImage(path));
    } catch (const std::exception& e) {
      fail(std::string("assemble: ") + e.what() + " (a truncated or missing part: render it again)");
    }
  }
  // Same render: every identity attribute as the first part's; a render's channels.
  const std::vector<std::string> filmChannels = sorted(render::filmChannelNames());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (sorted(parts[i].channelNames) != filmChannels)
      fail("assemble: '" + o.parts[i] + "' does not have a gabortrace render's channels (" +
           std::to_string(parts[i].channels) + " channels; expected R,G,B and the albedo, normal, depth, position, "
           "footprint layers)");
    if (render::isIncomplete(parts[i]))
      fail("assemble: '" + o.parts[i] + "' is an incomplete render (" +
           parts[i].attribute("gabortrace:tiles_done_count") + " tiles); finish it with render --resume");
    const std::string why = render::identityMismatch(parts[i], parts[0].attributes);
    if (!why.empty()) {
      if (i == 0) fail("assemble: '" + o.parts[0] + "': " + why);
      fail("assemble: '" + o.parts[i] + "' and '" + o.parts[0] + "' are parts of different renders: " + why);
    }
  }
  render::RenderResult result;
  try {
    result.image = io::assembleParts(parts, o.parts);
  } catch (const io::IoError& e) {
    fail(e.what());
  }
  result.image = io::withChannels(result.image, render::filmChannelNames());
  result.window = {0, result.image.width, 0, result.image.height};
  float exposure = 0.0f;
  try {
    exposure = std::stof(result.image.attribute("gabortrace:exposure"));
  } catch (const std::exception&) {
    fail("assemble: '" + o.parts[0] + "': unreadable exposure '" + result.image.attribute("gabortrace:exposure") + "'");
  }
  std::string png;
  try {
    png = render::writeOutputs(result, o.output, exposure);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (!o.quiet)
    std::fprintf(stderr, "assembled %zu parts into %dx%d: %s, %s\n", parts.size(), result.image.width,
                 result.image.height, o.output.c_str(), png.c_str());
}

}  // namespace

void addAssembleCommand(CLI::App& app) {
  auto o = std::make_shared<AssembleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "assemble",
      "Join render parts (EXRs from render --tile, --crop or --pixelbounds) into the full image, bit-identical to "
      "rendering it whole, with its PNG preview. The parts must come from the same scene, settings and version "
      "and tile the image exactly; otherwise nothing is written.");
  cmd->add_option("parts", o->parts, "part EXRs")->required()->type_name("PART.exr");
  cmd->add_option("-o,--output", o->output, "the assembled EXR (the PNG preview gets the same name)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--max-memory", o->maxMemory, "refuse to assemble more than this in memory (default: half of RAM)")
      ->type_name("SIZE");
  cmd->add_flag("--quiet", o->quiet, "no summary");
  cmd->callback([o] { run(*o); });
}

}  // namespace gt::app
