#include "render/filtered_textures.h"

#include "imageio/oiio_module.h"
#include "render/filtered_textures_module.h"

namespace gt::render {

struct FilteredTextures::Impl {
  std::unique_ptr<TextureLookup> lookup;
};

FilteredTextures::FilteredTextures(const scene::Scene& scene) : impl_(std::make_unique<Impl>()) {
  const auto& table = io::oiioModuleTable<OiioFilteredTextures>("gabortrace_oiio_render", "to filter image textures");
  impl_->lookup.reset(table.create(scene));
}

FilteredTextures::~FilteredTextures() = default;

bool FilteredTextures::lookup(int index, const V2f& uv, const UvFootprint& d, scene::TextureWrap wrapS,
                              scene::TextureWrap wrapT, Imath::V4f& out) const {
  return impl_->lookup->lookup(index, uv, d, wrapS, wrapT, out);
}

}  // namespace gt::render
