// What `gabortrace render` does with its output files: decides whether an existing
// output is skipped (--skip-existing), continued (--resume) or rendered again; writes
// complete renders, checkpoints and interrupted renders (marked incomplete) with their
// identity attributes; and reports each on stderr or as JSON lines (--progress json).
#pragma once
#include <functional>
#include <string>

#include "imageio/image.h"
#include "render/part_metadata.h"
#include "render/renderer.h"

namespace gt::app {

struct OutputSettings {
  bool skipExisting = false, resume = false;
  bool json = false;   // JSON lines on stdout
  bool quiet = false;  // no human summary
};

class RenderOutputs {
 public:
  RenderOutputs(const render::RenderOptions& options, render::RenderIdentity identity, float exposure,
                OutputSettings settings);

  enum class Start { Render, Skip, Resume };
  struct Plan {
    Start start = Start::Render;
    io::Image image;             // Resume: the partial render
    render::TileProgress tiles;  // Resume: the tiles it holds
  };
  // For the output `exr` of `frame`. Throws CommandError when --resume meets an output
  // of another render (it is not overwritten).
  Plan plan(const std::string& exr, int frame);

  // Writes `result` (complete, or cancelled: then marked incomplete) and reports it.
  // Returns false if the render was incomplete.
  bool write(render::RenderResult& result, const std::string& exr, int frame, const std::string& what);

  // A checkpoint writer for RenderOptions::onCheckpoint: writes the snapshot as an
  // incomplete render; failures are warnings, the render goes on.
  std::function<void(const render::RenderResult&)> checkpointWriter(const std::string& exr, int frame);

 private:
  render::Attributes attributes(int frame) const;
  void event(const std::string& json) const;

  const render::RenderOptions& options_;
  render::RenderIdentity identity_;
  float exposure_;
  OutputSettings settings_;
};

// A JSON string literal (paths in --progress json lines).
std::string jsonString(const std::string& s);

}  // namespace gt::app
