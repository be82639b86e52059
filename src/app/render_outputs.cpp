#include "app/render_outputs.h"

#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "render/film.h"
#include "render/render_error.h"

namespace gt::app {

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

RenderOutputs::RenderOutputs(const render::RenderOptions& options, render::RenderIdentity identity, float exposure,
                             OutputSettings settings)
    : options_(options), identity_(std::move(identity)), exposure_(exposure), settings_(settings) {}

render::Attributes RenderOutputs::attributes(int frame) const {
  render::RenderIdentity id = identity_;
  id.frame = frame;
  return render::renderAttributes(options_, id);
}

void RenderOutputs::event(const std::string& json) const {
  if (!settings_.json) return;
  std::printf("%s\n", json.c_str());
  std::fflush(stdout);
}

RenderOutputs::Plan RenderOutputs::plan(const std::string& exr, int frame) {
  Plan plan;
  std::error_code ec;
  if ((!settings_.skipExisting && !settings_.resume) || !std::filesystem::exists(exr, ec)) return plan;
  std::string why;
  io::Image existing;
  try {
    existing = io::readImage(exr);
    why = render::outputMismatch(existing, attributes(frame), options_.crop, options_.width, options_.height,
                                 settings_.resume);
  } catch (const std::exception& e) {
    why = std::string("it cannot be read (") + e.what() + ")";
  }
  if (!why.empty() && settings_.resume && why.rfind("it cannot be read", 0) != 0)
    throw CommandError("--resume: '" + exr + "' is not this render's output: " + why +
                       " (remove it, or render without --resume to replace it)");
  if (!why.empty()) {
    std::fprintf(stderr, "%s: exists but %s; rendering it again\n", exr.c_str(), why.c_str());
    return plan;
  }
  if (render::isIncomplete(existing)) {
    try {
      plan.tiles = render::tilesOf(existing);
    } catch (const render::RenderError& e) {
      throw CommandError("--resume: '" + exr + "': " + e.what());
    }
    plan.start = Start::Resume;
    plan.image = io::withChannels(existing, render::filmChannelNames());  // the film's channel order
    if (!settings_.quiet)
      std::fprintf(stderr, "%s: resuming with %lld of %zu tiles done\n", exr.c_str(), (long long)plan.tiles.count(),
                   plan.tiles.done.size());
    event("{\"event\":\"resumed\",\"frame\":" + std::to_string(frame) + ",\"exr\":" + jsonString(exr) +
          ",\"tiles_done\":" + std::to_string(plan.tiles.count()) + ",\"tiles\":" +
          std::to_string(plan.tiles.done.size()) + "}");
    return plan;
  }
  // Complete and matching: done. Remake a missing preview.
  const std::string png = std::filesystem::path(exr).replace_extension(".png").string();
  if (!std::filesystem::exists(png, ec)) {
    try {
      io::writeImage(png, render::previewImage(existing, exposure_));
    } catch (const std::exception& e) {
      throw CommandError(e.what());
    }
  }
  plan.start = Start::Skip;
  if (!settings_.quiet && !settings_.json) std::fprintf(stderr, "%s: already rendered with these settings; skipped\n", exr.c_str());
  event("{\"event\":\"skipped\",\"frame\":" + std::to_string(frame) + ",\"exr\":" + jsonString(exr) + "}");
  return plan;
}

bool RenderOutputs::write(render::RenderResult& result, const std::string& exr, int frame, const std::string& what) {
  const bool complete = result.tiles.complete();
  result.image.attributes = attributes(frame);
  if (!complete)
    for (auto& a : render::incompleteAttributes(result.tiles)) result.image.attributes.push_back(a);
  std::string png;
  try {
    png = render::writeOutputs(result, exr, exposure_);
  } catch (const std::exception& e) {
    throw CommandError(e.what());
  }
  if (result.nonFiniteSamples > 0)
    std::fprintf(stderr, "warning: %s%llu NaN/Inf samples were discarded\n", what.c_str(),
                 (unsigned long long)result.nonFiniteSamples);
  const std::string count = std::to_string(result.tiles.count()) + " of " + std::to_string(result.tiles.done.size());
  event(std::string("{\"event\":\"") + (complete ? "written" : "incomplete") + "\",\"frame\":" +
        std::to_string(frame) + ",\"exr\":" + jsonString(exr) + ",\"png\":" + jsonString(png) +
        ",\"seconds\":" + std::to_string(result.seconds) +
        (complete ? std::string() : ",\"tiles_done\":" + std::to_string(result.tiles.count())) + "}");
  if (!complete) {
    std::fprintf(stderr, "%swrote the incomplete render %s (%s tiles); run the same command with --resume to finish it\n",
                 what.c_str(), exr.c_str(), count.c_str());
  } else if (!settings_.quiet) {
    const double samples = double(result.image.width) * result.image.height * options_.spp;
    std::fprintf(stderr, "%srendered %dx%d, %d spp in %.2f s (%.2f Msamples/s): %s, %s\n", what.c_str(),
                 result.image.width, result.image.height, options_.spp, result.seconds,
                 samples / result.seconds * 1e-6, exr.c_str(), png.c_str());
  }
  return complete;
}

std::function<void(const render::RenderResult&)> RenderOutputs::checkpointWriter(const std::string& exr, int frame) {
  return [this, exr, frame](const render::RenderResult& snapshot) {
    render::RenderResult r = snapshot;
    r.image.attributes = attributes(frame);
    for (auto& a : render::incompleteAttributes(r.tiles)) r.image.attributes.push_back(a);
    try {
      render::writeOutputs(r, exr, exposure_);
      event("{\"event\":\"checkpoint\",\"frame\":" + std::to_string(frame) + ",\"exr\":" + jsonString(exr) +
            ",\"tiles_done\":" + std::to_string(r.tiles.count()) + "}");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: checkpoint not written: %s\n", e.what());
    }
  };
}

}  // namespace gt::app
