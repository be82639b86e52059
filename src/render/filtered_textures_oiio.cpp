// FilteredTextures' OpenImageIO side (filtered_textures_module.h), compiled into the
// module gabortrace_oiio.so only.
#include "render/filtered_textures_module.h"

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "imageio/oiio_module.h"

namespace gt::render {

namespace {

// Tile edge of every MIP level: OIIO caches and evicts textures tile by tile.
constexpr int kTile = 64;
// The config attribute that hands our ImageInput its pyramid (ImageCache passes the
// add_file config to ImageInput::open).
constexpr const char* kPyramidAttribute = "gabortrace:pyramid";

// For n source cells resampled onto m <= n destination cells over the same interval:
// the source cells each destination cell covers and their share of it (a box filter,
// exact for any ratio, so odd sizes do not shift or alias the level).
std::vector<std::vector<std::pair<int, float>>> boxWeights(int n, int m) {
  std::vector<std::vector<std::pair<int, float>>> w(m);
  const double scale = double(n) / m;
  for (int i = 0; i < m; ++i) {
    const double a = i * scale, b = (i + 1) * scale;
    for (int j = int(std::floor(a)); j < std::min(n, int(std::ceil(b))); ++j) {
      const double overlap = std::min(b, j + 1.0) - std::max(a, double(j));
      if (overlap > 0) w[i].push_back({j, float(overlap / scale)});
    }
  }
  return w;
}

// A texture's MIP levels: level 0 is the scene's pixels; each coarser level (half size,
// rounded down, at least 1, as OIIO's own MIP maps) is built from the one above on its
// first read, once.
class Pyramid {
 public:
  explicit Pyramid(const scene::Texture& t) : tex_(t), channels_(std::clamp(t.channels, 1, 4)) {
    int w = t.width, h = t.height;
    width_.push_back(w), height_.push_back(h);
    while (w > 1 || h > 1) {
      w = std::max(1, w / 2), h = std::max(1, h / 2);
      width_.push_back(w), height_.push_back(h);
    }
    data_.resize(width_.size());
    once_ = std::make_unique<std::once_flag[]>(width_.size());
  }
  int levels() const { return int(width_.size()); }
  int width(int l) const { return width_[l]; }
  int height(int l) const { return height_[l]; }
  int channels() const { return channels_; }

  // Pixels of level l, row-major, top row first, channels() floats each.
  const float* level(int l) {
    if (l == 0) return tex_.pixels.data();
    std::call_once(once_[l], [&] { build(l); });
    return data_[l].data();
  }

 private:
  void build(int l) {
    const float* src = level(l - 1);
    const int sw = width_[l - 1], sh = height_[l - 1], dw = width_[l], dh = height_[l], c = channels_;
    const auto wx = boxWeights(sw, dw), wy = boxWeights(sh, dh);
    std::vector<float> rows(std::size_t(dw) * sh * c, 0.0f);  // horizontal pass
    for (int y = 0; y < sh; ++y)
      for (int x = 0; x < dw; ++x)
        for (const auto& [j, w] : wx[x])
          for (int k = 0; k < c; ++k) rows[(std::size_t(y) * dw + x) * c + k] += w * src[(std::size_t(y) * sw + j) * c + k];
    std::vector<float>& out = data_[l];
    out.assign(std::size_t(dw) * dh * c, 0.0f);
    for (int y = 0; y < dh; ++y)
      for (const auto& [j, w] : wy[y])
        for (int x = 0; x < dw; ++x)
          for (int k = 0; k < c; ++k) out[(std::size_t(y) * dw + x) * c + k] += w * rows[(std::size_t(j) * dw + x) * c + k];
  }

  const scene::Texture& tex_;
  int channels_;
  std::vector<int> width_, height_;
  std::vector<std::vector<float>> data_;  // [0] unused: level 0 is tex_.pixels
  std::unique_ptr<std::once_flag[]> once_;
};

// An ImageInput that "reads" a Pyramid: one subimage, its MIP levels as tiled float
// images. Reads only immutable texels (and the levels' call_once), so concurrent reads
// are safe.
class PyramidInput final : public OIIO::ImageInput {
 public:
  const char* format_name() const override { return "gabortrace_memory"; }
  int supports(OIIO::string_view feature) const override { return feature == "procedural"; }
  bool open(const std::string& name, OIIO::ImageSpec&) override {
    errorfmt("{}: an in-memory texture needs its pyramid in the open config", name);
    return false;
  }
  bool open(const std::string& name, OIIO::ImageSpec& newspec, const OIIO::ImageSpec& config) override {
    const OIIO::ParamValue* p = config.find_attribute(kPyramidAttribute, OIIO::TypeDesc::PTR);
    if (!p) return open(name, newspec);
    pyramid_ = *static_cast<Pyramid* const*>(p->data());
    if (!seek_subimage(0, 0)) return false;
    newspec = m_spec;
    return true;
  }
  bool close() override { return true; }
  int current_miplevel() const override { return level_; }
  bool seek_subimage(int subimage, int miplevel) override {
    if (!pyramid_ || subimage != 0 || miplevel < 0 || miplevel >= pyramid_->levels()) return false;
    level_ = miplevel;
    m_spec = OIIO::ImageSpec(pyramid_->width(miplevel), pyramid_->height(miplevel), pyramid_->channels(),
                             OIIO::TypeDesc::FLOAT);
    m_spec.tile_width = m_spec.tile_height = kTile;
    m_spec.tile_depth = 1;
    // Marks it as a texture made to be one (no automatic MIP levels: it has its own).
    m_spec.attribute("textureformat", "Plain Texture");
    return true;
  }
  bool read_native_scanline(int subimage, int miplevel, int y, int, void* data) override {
    if (!pyramid_ || subimage != 0 || miplevel < 0 || miplevel >= pyramid_->levels()) return false;
    const int w = pyramid_->width(miplevel), c = pyramid_->channels();
    if (y < 0 || y >= pyramid_->height(miplevel)) return false;
    std::memcpy(data, pyramid_->level(miplevel) + std::size_t(y) * w * c, sizeof(float) * w * c);
    return true;
  }
  bool read_native_tile(int subimage, int miplevel, int x, int y, int, void* data) override {
    if (!pyramid_ || subimage != 0 || miplevel < 0 || miplevel >= pyramid_->levels()) return false;
    const int w = pyramid_->width(miplevel), h = pyramid_->height(miplevel), c = pyramid_->channels();
    const float* src = pyramid_->level(miplevel);
    float* dst = static_cast<float*>(data);
    // The part of the tile past the image's edge is zero (OIIO never reads it).
    std::fill(dst, dst + std::size_t(kTile) * kTile * c, 0.0f);
    const int nx = std::clamp(w - x, 0, kTile);
    for (int ty = 0; ty < kTile && y + ty < h; ++ty)
      if (nx > 0)
        std::memcpy(dst + std::size_t(ty) * kTile * c, src + (std::size_t(y + ty) * w + x) * c, sizeof(float) * nx * c);
    return true;
  }

 private:
  Pyramid* pyramid_ = nullptr;
  int level_ = 0;
};

OIIO::ImageInput* createPyramidInput() { return new PyramidInput; }

OIIO::TextureOpt::Wrap oiioWrap(scene::TextureWrap w) {
  switch (w) {
    case scene::TextureWrap::ClampToEdge: return OIIO::TextureOpt::WrapClamp;
    case scene::TextureWrap::MirroredRepeat: return OIIO::TextureOpt::WrapMirror;  // glTF's = OpenGL's = OIIO's
    case scene::TextureWrap::Repeat:
    default: return OIIO::TextureOpt::WrapPeriodic;
  }
}

// Moves a coordinate to an equivalent one near [0, 1] so that OIIO's float-to-texel
// conversion cannot overflow for huge uvs: by whole periods (1 repeating, 2 mirrored);
// clamping needs only to stay just outside [0, 1].
float reduce(float u, scene::TextureWrap w) {
  switch (w) {
    case scene::TextureWrap::ClampToEdge: return std::clamp(u, -1.0f, 2.0f);
    case scene::TextureWrap::MirroredRepeat: return u - 2.0f * std::floor(0.5f * u);
    case scene::TextureWrap::Repeat:
    default: return u - std::floor(u);
  }
}

std::atomic<uint64_t> nextId{1};

class OiioTextureLookup final : public TextureLookup {
 public:
  explicit OiioTextureLookup(const scene::Scene& scene);
  bool lookup(int index, const V2f& uv, const UvFootprint& d, scene::TextureWrap wrapS, scene::TextureWrap wrapT,
              Imath::V4f& out) const override;
  ~OiioTextureLookup() override {
    if (ts) OIIO::TextureSystem::destroy(ts);
  }

 private:
  OIIO::TextureSystem* ts = nullptr;
  uint64_t id = 0;  // tells this instance's per-thread info from an earlier one's
  std::vector<std::unique_ptr<Pyramid>> pyramids;
  std::vector<OIIO::TextureSystem::TextureHandle*> handles;

  // The calling thread's OIIO per-thread record, fetched once per thread and instance
  // (OIIO's own thread-specific lookup costs more than this check).
  OIIO::TextureSystem::Perthread* perthread() const {
    struct Cached {
      uint64_t owner = 0;
      OIIO::TextureSystem::Perthread* info = nullptr;
    };
    static thread_local Cached cached;
    if (cached.owner != id) cached = {id, ts->get_perthread_info()};
    return cached.info;
  }
};

OiioTextureLookup::OiioTextureLookup(const scene::Scene& scene) {
  id = nextId.fetch_add(1);
  ts = OIIO::TextureSystem::create(/*shared=*/false);
  ts->attribute("automip", 0);
  ts->attribute("deduplicate", 0);  // our "files" have no fingerprint; names are unique
  for (std::size_t i = 0; i < scene.textures.size(); ++i) {
    const scene::Texture& t = scene.textures[i];
    const bool valid = t.width > 0 && t.height > 0 && t.channels > 0 && t.channels <= 4 &&
                       t.pixels.size() >= std::size_t(t.width) * t.height * t.channels;
    pyramids.push_back(valid ? std::make_unique<Pyramid>(t) : nullptr);
    handles.push_back(nullptr);
    if (!valid) continue;
    const OIIO::ustring name("gabortrace-memory/" + std::to_string(id) + "/" + std::to_string(i));
    OIIO::ImageSpec config;
    Pyramid* p = pyramids.back().get();
    config.attribute(kPyramidAttribute, OIIO::TypeDesc::PTR, &p);
    if (ts->imagecache()->add_file(name, createPyramidInput, &config))
      handles.back() = ts->get_texture_handle(name);
  }
}

bool OiioTextureLookup::lookup(int index, const V2f& uv, const UvFootprint& d, scene::TextureWrap wrapS,
                               scene::TextureWrap wrapT, Imath::V4f& out) const {
  if (index < 0 || index >= int(handles.size()) || !handles[index]) return false;
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y) || !std::isfinite(d.dudx + d.dvdx + d.dudy + d.dvdy)) return false;
  const int channels = pyramids[index]->channels();
  OIIO::TextureOpt opt;
  opt.swrap = oiioWrap(wrapS);
  opt.twrap = oiioWrap(wrapT);
  opt.mipmode = OIIO::TextureOpt::MipModeAniso;        // elliptical footprint, probes along its major axis
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;   // glTF LINEAR within a level (not OIIO's bicubic)
  float r[4] = {0, 0, 0, 1};
  if (!ts->texture(handles[index], perthread(), opt, reduce(uv.x, wrapS), reduce(uv.y, wrapT), d.dudx, d.dvdx, d.dudy, d.dvdy, channels, r)) {
    (void)ts->geterror();  // the caller falls back; do not let errors pile up
    return false;
  }
  switch (channels) {
    case 1: out = {r[0], r[0], r[0], 1.0f}; break;
    case 2: out = {r[0], r[0], r[0], r[1]}; break;
    case 3: out = {r[0], r[1], r[2], 1.0f}; break;
    default: out = {r[0], r[1], r[2], r[3]}; break;
  }
  return true;
}

TextureLookup* create(const scene::Scene& scene) { return new OiioTextureLookup(scene); }
const OiioFilteredTextures kTable{create};

}  // namespace
}  // namespace gt::render

GT_OIIO_MODULE_ENTRY const gt::render::OiioFilteredTextures* gabortrace_oiio_render() { return &gt::render::kTable; }
