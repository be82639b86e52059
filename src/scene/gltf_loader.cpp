#include "scene/gltf_loader.h"

#include <Imath/ImathMatrixAlgo.h>
#include <Imath/ImathQuat.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <map>
#include <set>
#include <tuple>

#include "geometry/input_file.h"
#include "geometry/mesh_validate.h"
#include "geometry/point_cloud_loader.h"
#include "geometry/tangents.h"
#include "scene/gltf_draco.h"
#include "scene/texture_image.h"

namespace gt::scene {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

class GltfReader {
 public:
  GltfReader(Scene& scene, const std::string& path, std::vector<std::string>* warnings, std::string animation)
      : scene_(scene), path_(path), warnings_(warnings), animationChoice_(std::move(animation)) {}

  GltfImport run(const M44f& placement, bool takeCamera) {
    load();
    GltfImport result;
    result.firstShape = scene_.shapes.size();
    takeCamera_ = takeCamera;
    placement_ = placement;
    std::vector<int> roots;
    const int sceneIndex = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (!model_.scenes.empty()) {
      if (sceneIndex >= int(model_.scenes.size())) fail("/scene", "scene " + std::to_string(sceneIndex) + " does not exist");
      roots = model_.scenes[sceneIndex].nodes;
    } else {
      // No scenes: every node that is nobody's child is a root.
      std::vector<bool> isChild(model_.nodes.size(), false);
      for (const auto& n : model_.nodes)
        for (int c : n.children)
          if (c >= 0 && c < int(isChild.size())) isChild[c] = true;
      for (size_t i = 0; i < model_.nodes.size(); ++i)
        if (!isChild[i]) roots.push_back(int(i));
    }
    std::set<int> onPath;
    for (int r : roots) visit(r, placement, onPath, "/scenes/" + std::to_string(sceneIndex) + "/nodes");
    result.shapeCount = scene_.shapes.size() - result.firstShape;
    importAnimations(placement);
    result.cameraSet = cameraSet_;
    for (const auto& a : model_.animations) result.animations.push_back(a.name);
    result.animation = clip_;
    result.worldBounds = bounds_;
    if (result.shapeCount == 0) fail("", "no triangle meshes or points in the scene");
    return result;
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const {
    throw SceneError(path_ + ": " + (pointer.empty() ? "" : pointer + ": ") + what);
  }
  void warn(const std::string& what) {
    if (warnings_) warnings_->push_back(path_ + ": " + what);
  }
  // Once per file for each `key`: features ignored on every material that has them.
  void warnOnce(const std::string& key, const std::string& what) {
    if (warnedOnce_.insert(key).second) warn(what);
  }

  // tinygltf's file access goes through these: every file it opens (the glTF, its
  // buffers and images) must be a regular file, and no larger than kMaxInputBytes, so
  // a symlink to /dev/zero or a 100 GB .bin is refused before it is read.
  static constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t(1) << 34;  // 16 GiB
  static bool fileExists(const std::string& path, void*) {
    std::error_code ec;
    return std::filesystem::exists(path, ec);
  }
  static std::string expandFilePath(const std::string& path, void*) { return path; }  // no shell expansion
  static bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    GltfReader& self = *static_cast<GltfReader*>(user);
    std::string why = geom::notARegularFile(path);
    std::error_code ec;
    const std::uintmax_t size = why.empty() ? std::filesystem::file_size(path, ec) : 0;
    if (why.empty() && (ec || size == 0 || size > kMaxInputBytes))
      why = ec ? "cannot read its size"
               : size == 0 ? "is empty" : "is " + std::to_string(size >> 20) + " MiB, more than the 16 GiB limit";
    if (why.empty()) {
      std::ifstream in(path, std::ios::binary);
      out->resize(size_t(size));
      if (size > 0 && !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) why = "cannot read it";
    }
    if (why.empty() && self.prepassPending_) {
      // The first file tinygltf reads is the glTF itself: see gltf_draco.h.
      self.prepassPending_ = false;
      self.prepass_ = detail::prepassGltf(*out, self.binary_);
      for (const std::string& ext : self.prepass_.extensionsRequired)
        if (!supportedExtensions().count(ext)) {
          self.requiredError_ = "required extension " + ext + " is not supported";
          return false;
        }
    }
    if (why.empty()) return true;
    if (self.ioError_.empty()) self.ioError_ = path + ": " + why;
    if (err) *err += path + ": " + why + "\n";
    return false;
  }
  static bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing is not supported\n";
    return false;
  }

  // Images are decoded here instead of by tinygltf's stb_image path, which computes
  // width*height*channels*bytes in int and asks for ~2^63 bytes when it overflows: OIIO
  // reads the header, and the size is checked against the per-image limit and what is
  // left of this file's texture budget (kMaxTexelsPerImage in total) before decoding.
  static bool decodeImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                          const unsigned char* bytes, int size, void* user) {
    GltfReader& self = *static_cast<GltfReader*>(user);
    const std::string name = "image " + std::to_string(index);
    // tinygltf hands over an image's bufferView bytes without checking that the view lies
    // in its buffer (fuzzing: an ASan read past the end). model_ already holds the buffers
    // and views (tinygltf fills it in place and checked the indices), so check here.
    if (image->bufferView >= 0 && size_t(image->bufferView) < self.model_.bufferViews.size()) {
      const tinygltf::BufferView& view = self.model_.bufferViews[size_t(image->bufferView)];
      const size_t have = size_t(view.buffer) < self.model_.buffers.size() ? self.model_.buffers[size_t(view.buffer)].data.size() : 0;
      if (view.byteOffset > have || view.byteLength > have - view.byteOffset || view.byteLength > size_t(INT_MAX)) {
        if (self.imageError_.empty())
          self.imageError_ = "/bufferViews/" + std::to_string(image->bufferView) + ": extends past the end of buffer " +
                             std::to_string(view.buffer) + " (" + std::to_string(have) + " bytes), read by /images/" +
                             std::to_string(index);
        if (err) *err += self.imageError_ + "\n";
        return false;
      }
    }
    try {
      DecodedImage d = decodeImageBytes(name, bytes, size_t(std::max(size, 0)), kMaxTexelsPerImage - self.texels_);
      self.texels_ += (long long)d.width * d.height;
      image->width = d.width;
      image->height = d.height;
      image->component = d.channels;
      image->bits = d.bits;
      image->pixel_type = d.bits == 8 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE : TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      image->image = std::move(d.data);
      return true;
    } catch (const SceneError& e) {
      if (self.imageError_.empty()) self.imageError_ = "/images/" + std::to_string(index) + ": " + e.what();
      if (err) *err += std::string(e.what()) + "\n";
      return false;
    }
  }

  void load() {
    if (std::string why = geom::notARegularFile(path_); !why.empty()) fail("", why);
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, this});
    loader.SetImageLoader(&decodeImage, this);
    std::string err, warn;
    const bool binary = binary_ = lowerExtension(path_) == ".glb";
    prepassPending_ = true;
    bool ok = false;
    try {
      ok = binary ? loader.LoadBinaryFromFile(&model_, &err, &warn, path_)
                  : loader.LoadASCIIFromFile(&model_, &err, &warn, path_);
    } catch (const std::bad_alloc&) {
      // Sizes are checked before allocating (above and in the accessors); this is what
      // is left: tinygltf's JSON parser on a document too large for memory.
      fail("", "cannot load glTF: it needs more memory than this machine has");
    } catch (const std::length_error&) {
      fail("", "cannot load glTF: a buffer or image in it claims an impossible size (corrupt sizes?)");
    }
    if (!requiredError_.empty()) fail("/extensionsRequired", requiredError_);
    if (!ok && !imageError_.empty()) fail("", imageError_);
    if (!ioError_.empty()) fail("", "cannot load glTF: " + ioError_);  // even when tinygltf went on without it
    if (!warn.empty()) this->warn(trim(warn));
    if (!ok) fail("", "cannot load glTF: " + (err.empty() ? std::string("unknown error") : trim(err)));
    try {
      detail::decodeDracoPrimitives(model_, prepass_);
    } catch (const SceneError& e) {
      fail("", e.what());
    }
    // External buffers and images are part of the scene's content (render part hashes).
    scene_.inputFiles.push_back(path_);
    const std::filesystem::path dir = std::filesystem::path(path_).parent_path();
    for (const auto& b : model_.buffers)
      if (!b.uri.empty() && b.uri.rfind("data:", 0) != 0) scene_.inputFiles.push_back((dir / b.uri).string());
    for (const auto& i : model_.images)
      if (!i.uri.empty() && i.uri.rfind("data:", 0) != 0) scene_.inputFiles.push_back((dir / i.uri).string());
    // Extensions change what a file means; say which ones are not honoured.
    for (const std::string& ext : model_.extensionsRequired)
      if (!supportedExtensions().count(ext)) fail("/extensionsRequired", "required extension " + ext + " is not supported");
    for (const std::string& ext : std::set<std::string>(model_.extensionsUsed.begin(), model_.extensionsUsed.end()))
      if (!supportedExtensions().count(ext)) this->warn("extension " + ext + " is ignored");
  }

  static const std::set<std::string>& supportedExtensions() {
    static const std::set<std::string> supported = {"KHR_materials_emissive_strength", "KHR_materials_ior",
                                                    "KHR_texture_transform", detail::kDracoExtension};
    return supported;
  }

  static std::string trim(std::string s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
  }

  static M44f localMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
      // glTF stores column-major column-vector matrices; read in order they are
      // exactly Imath's row-major row-vector matrix (the transpose).
      M44f m;
      for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(n.matrix[i]);
      return m;
    }
    M44f s, r, t;
    if (n.scale.size() == 3) s.setScale(V3f(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
    if (n.rotation.size() == 4) {
      Imath::Quatf q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
      r = q.normalized().toMatrix44();
    }
    if (n.translation.size() == 3)
      t.setTranslation(V3f(float(n.translation[0]), float(n.translation[1]), float(n.translation[2])));
    return s * r * t;  // row vectors: scale first, then rotate, then translate (T*R*S)
  }

  void visit(int index, const M44f& parentToWorld, std::set<int>& onPath, const std::string& from) {
    if (index < 0 || index >= int(model_.nodes.size()))
      fail(from, "node " + std::to_string(index) + " does not exist");
    const std::string pointer = "/nodes/" + std::to_string(index);
    if (!onPath.insert(index).second) fail(pointer, "node hierarchy has a cycle");
    const tinygltf::Node& node = model_.nodes[index];
    const M44f toWorld = localMatrix(node) * parentToWorld;
    for (int k = 0; k < 16; ++k)
      if (!std::isfinite(toWorld[k / 4][k % 4])) fail(pointer, "non-finite transform");
    if (node.mesh >= 0) addMeshInstance(node, index, toWorld);
    if (node.camera >= 0 && takeCamera_ && !cameraSet_) setCamera(node.camera, toWorld, pointer);
    for (int c : node.children) visit(c, toWorld, onPath, pointer + "/children");
    onPath.erase(index);
  }

  void setCamera(int index, const M44f& toWorld, const std::string& nodePointer) {
    if (index >= int(model_.cameras.size())) fail(nodePointer + "/camera", "camera " + std::to_string(index) + " does not exist");
    const tinygltf::Camera& c = model_.cameras[index];
    Camera cam;
    M44f m = toWorld;
    Imath::removeScaling(m, false);  // a camera frame must be orthonormal
    cam.cameraToWorld = m;
    if (c.type == "orthographic") {
      cam.type = CameraType::Orthographic;
      cam.orthoHeight = float(2.0 * c.orthographic.ymag);
      if (!(cam.orthoHeight > 0.0f)) fail("/cameras/" + std::to_string(index), "orthographic ymag must be > 0");
    } else {
      cam.type = CameraType::Perspective;
      cam.fovY = float(c.perspective.yfov * 180.0 / M_PI);
      if (!(cam.fovY > 0.0f && cam.fovY < 180.0f))
        fail("/cameras/" + std::to_string(index), "perspective yfov must be in (0, pi)");
    }
    scene_.camera = cam;
    cameraSet_ = true;
  }

  // --- accessors ---------------------------------------------------------------

  static int componentCount(int type) {
    switch (type) {
      case TINYGLTF_TYPE_SCALAR: return 1;
      case TINYGLTF_TYPE_VEC2: return 2;
      case TINYGLTF_TYPE_VEC3: return 3;
      case TINYGLTF_TYPE_VEC4: return 4;
      case TINYGLTF_TYPE_MAT4: return 16;  // skins' inverseBindMatrices
      default: return 0;
    }
  }

  // Reads accessor `index` as floats (`comps` per element), converting normalized
  // integer components; validates every offset against the buffers.
  std::vector<float> readFloats(int index, int comps, const std::string& what) {
    const std::string pointer = "/accessors/" + std::to_string(index);
    const tinygltf::Accessor& a = accessor(index, what);
    if (componentCount(a.type) != comps)
      fail(pointer, what + " must have " + std::to_string(comps) + " components");
    std::vector<float> out(checkedCount(a, pointer) * comps, 0.0f);
    forEachElement(a, pointer, [&](size_t i, const unsigned char* p) {
      for (int c = 0; c < comps; ++c) out[i * comps + c] = component(a, p, c, pointer, what);
    });
    return out;
  }

  std::vector<uint32_t> readIndices(int index) {
    const std::string pointer = "/accessors/" + std::to_string(index);
    const tinygltf::Accessor& a = accessor(index, "indices");
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(pointer, "indices must be SCALAR");
    const int ct = a.componentType;
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(pointer, "indices must be unsigned byte/short/int");
    std::vector<uint32_t> out(checkedCount(a, pointer), 0);
    forEachElement(a, pointer, [&](size_t i, const unsigned char* p) {
      if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) out[i] = p[0];
      else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) { uint16_t v; std::memcpy(&v, p, 2); out[i] = v; }
      else std::memcpy(&out[i], p, 4);
    });
    return out;
  }

  const tinygltf::Accessor& accessor(int index, const std::string& what) const {
    if (index < 0 || index >= int(model_.accessors.size()))
      fail("", what + " accessor " + std::to_string(index) + " does not exist");
    return model_.accessors[index];
  }

  // An accessor's element count, checked before anything is allocated for it: with a
  // bufferView its elements must lie in the view (and so in the file); without one (all
  // zeros plus sparse substitutions) at most kMaxZeroElements, since nothing in the file
  // backs them.
  static constexpr size_t kMaxZeroElements = size_t(1) << 26;
  size_t checkedCount(const tinygltf::Accessor& a, const std::string& pointer) const {
    const size_t elementSize = componentSize(a.componentType) * componentCount(a.type);
    if (elementSize == 0) fail(pointer, "unsupported accessor type/componentType");
    if (a.bufferView >= 0) {
      const size_t stride = a.bufferView < int(model_.bufferViews.size()) ? model_.bufferViews[a.bufferView].byteStride : 0;
      viewData(a.bufferView, a.byteOffset, a.count, elementSize, stride, pointer);
    } else if (a.count > kMaxZeroElements) {
      fail(pointer, "has no bufferView and claims " + std::to_string(a.count) + " elements with nothing in the file behind them; at most " +
                        std::to_string(kMaxZeroElements) + " are accepted");
    }
    return a.count;
  }

  static size_t componentSize(int ct) {
    switch (ct) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
      case TINYGLTF_COMPONENT_TYPE_SHORT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
      case TINYGLTF_COMPONENT_TYPE_INT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
      default: return 0;
    }
  }

  float component(const tinygltf::Accessor& a, const unsigned char* p, int c, const std::string& pointer,
                  const std::string& what) const {
    const unsigned char* q = p + c * componentSize(a.componentType);
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, q, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return a.normalized ? q[0] / 255.0f : float(q[0]);
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const float v = float(int8_t(q[0]));
        return a.normalized ? std::max(v / 127.0f, -1.0f) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v; std::memcpy(&v, q, 2);
        return a.normalized ? v / 65535.0f : float(v);
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v; std::memcpy(&v, q, 2);
        return a.normalized ? std::max(v / 32767.0f, -1.0f) : float(v);
      }
      default: fail(pointer, what + ": unsupported component type " + std::to_string(a.componentType));
    }
  }

  // The bytes of `count` elements of `elementSize` bytes (stride `stride`, 0 = packed)
  // starting `offset` bytes into buffer view `viewIndex`, all bounds-checked.
  const unsigned char* viewData(int viewIndex, size_t offset, size_t count, size_t elementSize, size_t stride,
                                const std::string& pointer) const {
    if (viewIndex < 0 || viewIndex >= int(model_.bufferViews.size()))
      fail(pointer, "bufferView " + std::to_string(viewIndex) + " does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[viewIndex];
    const std::string viewPointer = "/bufferViews/" + std::to_string(viewIndex);
    if (view.buffer < 0 || view.buffer >= int(model_.buffers.size()))
      fail(viewPointer, "buffer " + std::to_string(view.buffer) + " does not exist");
    const tinygltf::Buffer& buffer = model_.buffers[view.buffer];
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
      fail(viewPointer, "extends past the end of buffer " + std::to_string(view.buffer) + " (" +
                            std::to_string(buffer.data.size()) + " bytes)");
    if (stride == 0) stride = elementSize;
    if (stride < elementSize) fail(viewPointer, "byteStride is smaller than the element size");
    if (count > 0 && (offset > view.byteLength || (count - 1) > (view.byteLength - offset) / stride ||
                      offset + stride * (count - 1) + elementSize > view.byteLength))
      fail(pointer, std::to_string(count) + " elements do not fit in bufferView " + std::to_string(viewIndex) +
                        " (" + std::to_string(view.byteLength) + " bytes)");
    return buffer.data.data() + view.byteOffset + offset;
  }

  // Calls f(elementIndex, bytes) for each element: the base values from the buffer view
  // (all zeros without one), then the sparse substitutions if any.
  template <class F>
  void forEachElement(const tinygltf::Accessor& a, const std::string& pointer, F&& f) {
    const size_t csize = componentSize(a.componentType);
    const int comps = componentCount(a.type);
    if (csize == 0 || comps == 0) fail(pointer, "unsupported accessor type/componentType");
    const size_t elementSize = csize * comps;
    if (a.bufferView >= 0) {
      const size_t stride = a.bufferView < int(model_.bufferViews.size()) ? model_.bufferViews[a.bufferView].byteStride : 0;
      const unsigned char* base = viewData(a.bufferView, a.byteOffset, a.count, elementSize, stride, pointer);
      for (size_t i = 0; i < a.count; ++i) f(i, base + i * (stride ? stride : elementSize));
    }
    if (!a.sparse.isSparse) return;
    const std::string sp = pointer + "/sparse";
    const size_t n = size_t(std::max(a.sparse.count, 0));
    if (n == 0 || n > a.count) fail(sp, "sparse count must be in [1, accessor count]");
    const int ict = a.sparse.indices.componentType;
    const size_t isize = ict == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                         : ict == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                         : ict == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                         : 0;
    if (isize == 0) fail(sp + "/indices", "componentType must be unsigned byte/short/int");
    const unsigned char* idx = viewData(a.sparse.indices.bufferView, size_t(std::max(a.sparse.indices.byteOffset, 0)),
                                        n, isize, 0, sp + "/indices");
    const unsigned char* val = viewData(a.sparse.values.bufferView, size_t(std::max(a.sparse.values.byteOffset, 0)),
                                        n, elementSize, 0, sp + "/values");
    for (size_t k = 0; k < n; ++k) {
      uint32_t i = 0;
      if (isize == 1) i = idx[k];
      else if (isize == 2) { uint16_t v; std::memcpy(&v, idx + 2 * k, 2); i = v; }
      else std::memcpy(&i, idx + 4 * k, 4);
      if (i >= a.count)
        fail(sp + "/indices", "index " + std::to_string(i) + " out of range (" + std::to_string(a.count) + " elements)");
      f(i, val + k * elementSize);
    }
  }

  // --- meshes ------------------------------------------------------------------

  // Builds (once) the scene mesh for primitive `p` of glTF mesh `m`; -1 if skipped.
  int sceneMesh(int m, int p) {
    const auto key = std::make_pair(m, p);
    auto it = meshCache_.find(key);
    if (it != meshCache_.end()) return it->second;
    const std::string pointer = "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
    const tinygltf::Primitive& prim = model_.meshes[m].primitives[p];
    int result = -1;
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1) {
      warn(pointer + ": skipped (mode " + std::to_string(prim.mode) + " is not a triangle mode)");
    } else {
      geom::TriangleMesh mesh = buildMesh(prim, model_.meshes[m].name, pointer);
      std::vector<std::string> meshWarnings;
      try {
        geom::validateMesh(mesh, &meshWarnings);
      } catch (const geom::MeshError& e) {
        throw SceneError(path_ + ": " + e.what());
      }
      for (const auto& w : meshWarnings) warn(w);
      // Normal maps need tangents; the spec asks for MikkTSpace's when the file has none.
      // Generating them may split vertices, which morph targets (per original vertex)
      // cannot follow: those keep per-triangle frames from the uv gradient.
      const bool normalMapped = prim.material >= 0 && prim.material < int(model_.materials.size()) &&
                                model_.materials[prim.material].normalTexture.index >= 0;
      if (normalMapped && !mesh.hasTangents() && mesh.hasNormals() && mesh.hasUvs()) {
        if (prim.targets.empty() && !prim.attributes.count("JOINTS_0")) geom::generateTangents(mesh);
        else warn(pointer + ": normal map on a morphing or skinned mesh without TANGENT: tangents follow each triangle's uvs");
      }
      result = int(scene_.meshes.size());
      if (!prim.targets.empty()) readTargets(prim, m, mesh, pointer, result);
      scene_.meshes.push_back(std::move(mesh));
    }
    meshCache_[key] = result;
    return result;
  }

  geom::TriangleMesh buildMesh(const tinygltf::Primitive& prim, const std::string& meshName,
                               const std::string& pointer) {
    geom::TriangleMesh mesh;
    mesh.name = pointer + (meshName.empty() ? "" : " ('" + meshName + "')");
    auto attr = [&](const char* name) {
      auto it = prim.attributes.find(name);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    const int pos = attr("POSITION");
    if (pos < 0) fail(pointer, "primitive has no POSITION attribute");
    const std::vector<float> p = readFloats(pos, 3, pointer + "/attributes/POSITION");
    const size_t n = p.size() / 3;
    for (size_t i = 0; i < n; ++i) mesh.positions.emplace_back(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    auto sameCount = [&](const std::vector<float>& v, int comps, const char* name) {
      if (v.size() / comps != n)
        fail(pointer + "/attributes/" + name, "has " + std::to_string(v.size() / comps) + " elements for " +
                                                  std::to_string(n) + " positions");
    };
    if (const int a = attr("NORMAL"); a >= 0) {
      const std::vector<float> v = readFloats(a, 3, pointer + "/attributes/NORMAL");
      sameCount(v, 3, "NORMAL");
      for (size_t i = 0; i < n; ++i) mesh.normals.emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    }
    if (const int a = attr("TEXCOORD_0"); a >= 0) {
      const std::vector<float> v = readFloats(a, 2, pointer + "/attributes/TEXCOORD_0");
      sameCount(v, 2, "TEXCOORD_0");
      for (size_t i = 0; i < n; ++i) mesh.uvs.emplace_back(v[2 * i], v[2 * i + 1]);  // glTF convention, kept
    }
    if (const int a = attr("COLOR_0"); a >= 0) {
      // VEC3 or VEC4, float or normalized integers (glTF 2.0, 3.7.2.1); linear.
      const int comps = componentCount(accessor(a, pointer + "/attributes/COLOR_0").type) == 4 ? 4 : 3;
      const std::vector<float> v = readFloats(a, comps, pointer + "/attributes/COLOR_0");
      sameCount(v, comps, "COLOR_0");
      for (size_t i = 0; i < n; ++i) {
        const float* c = &v[comps * i];
        mesh.colors.emplace_back(std::clamp(c[0], 0.0f, 1.0f), std::clamp(c[1], 0.0f, 1.0f),
                                 std::clamp(c[2], 0.0f, 1.0f), comps == 4 ? std::clamp(c[3], 0.0f, 1.0f) : 1.0f);
      }
    }
    if (const int a = attr("TANGENT"); a >= 0 && !mesh.normals.empty()) {
      const std::vector<float> v = readFloats(a, 4, pointer + "/attributes/TANGENT");
      sameCount(v, 4, "TANGENT");
      for (size_t i = 0; i < n; ++i) mesh.tangents.emplace_back(v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]);
    }
    std::vector<uint32_t> order;
    if (prim.indices >= 0) {
      order = readIndices(prim.indices);
    } else {
      order.resize(n);
      for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
    }
    const int mode = prim.mode == -1 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (order.size() % 3) fail(pointer, std::to_string(order.size()) + " indices is not a multiple of 3");
      mesh.indices = std::move(order);
    } else {
      for (size_t i = 2; i < order.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) mesh.indices.insert(mesh.indices.end(), {order[0], order[i - 1], order[i]});
        else if (i % 2 == 0) mesh.indices.insert(mesh.indices.end(), {order[i - 2], order[i - 1], order[i]});
        else mesh.indices.insert(mesh.indices.end(), {order[i - 1], order[i - 2], order[i]});  // keep winding
      }
    }
    return mesh;
  }

  // Builds (once) the point cloud of points primitive `p` (mode 0) of glTF mesh `m`:
  // its vertices (those its indices name, if it has indices) as discs, with the file's
  // normals if it has them, else estimated ones, and radii from the point spacing
  // (geometry/point_cloud_estimate.h), since glTF points have no size.
  int scenePoints(int m, int p) {
    const auto key = std::make_pair(m, p);
    if (auto it = pointsCache_.find(key); it != pointsCache_.end()) return it->second;
    const std::string pointer = "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
    const tinygltf::Primitive& prim = model_.meshes[m].primitives[p];
    auto attr = [&](const char* name) {
      auto it = prim.attributes.find(name);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    const int pos = attr("POSITION");
    if (pos < 0) fail(pointer, "primitive has no POSITION attribute");
    const std::vector<float> p3 = readFloats(pos, 3, pointer + "/attributes/POSITION");
    const size_t n = p3.size() / 3;
    std::vector<float> n3, c4;
    int colorComps = 0;
    if (const int a = attr("NORMAL"); a >= 0) n3 = readFloats(a, 3, pointer + "/attributes/NORMAL");
    if (const int a = attr("COLOR_0"); a >= 0) {
      colorComps = componentCount(accessor(a, pointer + "/attributes/COLOR_0").type) == 4 ? 4 : 3;
      c4 = readFloats(a, colorComps, pointer + "/attributes/COLOR_0");
    }
    for (const auto& [v, comps, name] : {std::tuple(&n3, 3, "NORMAL"), std::tuple(&c4, colorComps, "COLOR_0")})
      if (!v->empty() && v->size() / size_t(comps) != n)
        fail(pointer + "/attributes/" + name, "has " + std::to_string(v->size() / comps) + " elements for " + std::to_string(n) + " positions");
    std::vector<uint32_t> order;
    if (prim.indices >= 0) {
      order = readIndices(prim.indices);
      for (uint32_t i : order)
        if (i >= n) fail("/accessors/" + std::to_string(prim.indices), "index " + std::to_string(i) + " out of range (" + std::to_string(n) + " positions)");
    } else {
      order.resize(n);
      for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
    }
    geom::PointCloud cloud;
    cloud.name = pointer + (model_.meshes[m].name.empty() ? "" : " ('" + model_.meshes[m].name + "')");
    for (uint32_t i : order) {
      const V3f q(p3[3 * i], p3[3 * i + 1], p3[3 * i + 2]);
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
        fail(pointer + "/attributes/POSITION", "non-finite position at element " + std::to_string(i));
      cloud.positions.push_back(q);
      if (!n3.empty()) {
        const V3f nn(n3[3 * i], n3[3 * i + 1], n3[3 * i + 2]);
        const float len = nn.length();
        if (!std::isfinite(len) || !(len > 1e-12f))
          fail(pointer + "/attributes/NORMAL", "zero or non-finite normal at element " + std::to_string(i));
        cloud.normals.push_back(nn / len);
      }
      if (!c4.empty()) {
        V3f c(c4[colorComps * i], c4[colorComps * i + 1], c4[colorComps * i + 2]);
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
          fail(pointer + "/attributes/COLOR_0", "non-finite colour at element " + std::to_string(i));
        cloud.colors.emplace_back(std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f), std::clamp(c.z, 0.0f, 1.0f));
      }
    }
    if (cloud.positions.empty()) fail(pointer, "points primitive has no points");
    if (!prim.targets.empty()) warn(pointer + ": morph targets of a points primitive ignored");
    const bool fileNormals = !cloud.normals.empty();
    try {
      geom::completePointCloud(cloud, {}, nullptr);  // Auto: the file's normals, estimated radii
    } catch (const geom::MeshError& e) {
      fail("", std::string("points primitive: ") + e.what());
    }
    if (!pointsWarned_) {
      pointsWarned_ = true;
      warn(pointer + ": points primitive (mode 0) rendered as a point cloud: discs with radii estimated from the point spacing, " +
           (fileNormals ? std::string("oriented by the file's normals") : std::string("normals estimated from the points")) +
           " (further points primitives likewise)");
    }
    const int result = int(scene_.pointClouds.size());
    scene_.pointClouds.push_back(std::move(cloud));
    pointsCache_[key] = result;
    return result;
  }

  // --- materials and textures ----------------------------------------------------

  int sceneMaterial(int index) {
    auto it = materialCache_.find(index);
    if (it != materialCache_.end()) return it->second;
    Material mat;
    mat.type = MaterialType::PbrMetalRough;
    if (index < 0) {
      // The glTF default material: white, metallic 1, roughness 1 (spec defaults).
      mat.name = path_ + "#default";
      mat.baseColor = C3f(1.0f);
      mat.metallic = 1.0f;
      mat.roughness = 1.0f;
      mat.doubleSided = false;
    } else {
      if (index >= int(model_.materials.size())) fail("", "material " + std::to_string(index) + " does not exist");
      const std::string pointer = "/materials/" + std::to_string(index);
      const tinygltf::Material& m = model_.materials[index];
      const auto& pbr = m.pbrMetallicRoughness;
      mat.name = m.name.empty() ? path_ + "#material" + std::to_string(index) : m.name;
      if (pbr.baseColorFactor.size() >= 3)
        mat.baseColor = C3f(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2]));
      mat.metallic = float(pbr.metallicFactor);
      mat.roughness = float(pbr.roughnessFactor);
      float strength = 1.0f;
      auto ext = m.extensions.find("KHR_materials_emissive_strength");
      if (ext != m.extensions.end() && ext->second.Has("emissiveStrength"))
        strength = float(ext->second.Get("emissiveStrength").GetNumberAsDouble());
      if (m.emissiveFactor.size() >= 3)
        mat.emission = C3f(float(m.emissiveFactor[0]), float(m.emissiveFactor[1]), float(m.emissiveFactor[2])) * strength;
      if (auto ior = m.extensions.find("KHR_materials_ior"); ior != m.extensions.end() && ior->second.Has("ior"))
        mat.ior = float(ior->second.Get("ior").GetNumberAsDouble());
      const float values[] = {mat.baseColor.x, mat.baseColor.y, mat.baseColor.z, mat.metallic,
                              mat.roughness,   mat.emission.x,  mat.emission.y,  mat.emission.z};
      for (float v : values)
        if (!std::isfinite(v) || v < 0.0f) fail(pointer, "material factors must be finite and >= 0");
      mat.metallic = std::min(mat.metallic, 1.0f);
      mat.roughness = std::min(mat.roughness, 1.0f);
      if (pbr.baseColorFactor.size() >= 4) mat.alpha = float(pbr.baseColorFactor[3]);
      if (!(mat.alpha >= 0.0f && mat.alpha <= 1.0f)) fail(pointer + "/pbrMetallicRoughness/baseColorFactor", "alpha must be in [0, 1]");
      const std::string textures = pointer + "/pbrMetallicRoughness";
      mat.baseColorMap = textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                    pbr.baseColorTexture.extensions, true, textures + "/baseColorTexture");
      mat.metallicRoughnessMap =
          textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                     pbr.metallicRoughnessTexture.extensions, false, textures + "/metallicRoughnessTexture");
      mat.emissiveMap = textureRef(m.emissiveTexture.index, m.emissiveTexture.texCoord, m.emissiveTexture.extensions,
                                   true, pointer + "/emissiveTexture");
      mat.normalMap = textureRef(m.normalTexture.index, m.normalTexture.texCoord, m.normalTexture.extensions, false,
                                 pointer + "/normalTexture");
      mat.normalScale = float(m.normalTexture.scale);
      if (!std::isfinite(mat.normalScale)) fail(pointer + "/normalTexture/scale", "must be finite");
      if (m.occlusionTexture.index >= 0)
        warnOnce("occlusionTexture", "occlusionTexture is ignored: a path tracer computes the occlusion it "
                                     "approximates (docs/SCENE_FORMAT.md)");
      if (m.alphaMode == "MASK") mat.alphaMode = AlphaMode::Mask;
      else if (m.alphaMode == "BLEND") mat.alphaMode = AlphaMode::Blend;
      else if (!m.alphaMode.empty() && m.alphaMode != "OPAQUE")
        fail(pointer + "/alphaMode", "unknown alphaMode '" + m.alphaMode + "' (expected OPAQUE, MASK or BLEND)");
      mat.alphaCutoff = float(m.alphaCutoff);
      if (!(mat.alphaCutoff >= 0.0f)) fail(pointer + "/alphaCutoff", "must be a number >= 0");
      mat.doubleSided = m.doubleSided;
    }
    const int result = int(scene_.materials.size());
    scene_.materials.push_back(std::move(mat));
    materialCache_[index] = result;
    return result;
  }

  // A material's texture with its sampler and KHR_texture_transform; none when
  // index < 0. Colour textures are sRGB-encoded (glTF 2.0, 3.9.2), data ones linear.
  TextureRef textureRef(int index, int texCoord, const tinygltf::ExtensionMap& extensions, bool srgb,
                        const std::string& from) {
    TextureRef ref;
    if (index < 0) return ref;
    ref.texture = sceneTexture(index, srgb, from);
    if (auto it = extensions.find("KHR_texture_transform"); it != extensions.end()) {
      const tinygltf::Value& t = it->second;
      auto pair = [&](const char* key, V2f& out) {
        if (!t.Has(key)) return;
        const tinygltf::Value& v = t.Get(key);
        if (!v.IsArray() || v.ArrayLen() != 2) fail(from + "/extensions/KHR_texture_transform/" + key, "must be 2 numbers");
        out = V2f(float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble()));
      };
      pair("offset", ref.offset);
      pair("scale", ref.scale);
      if (t.Has("rotation")) ref.rotation = float(t.Get("rotation").GetNumberAsDouble());
      if (t.Has("texCoord")) texCoord = t.Get("texCoord").GetNumberAsInt();
      for (float v : {ref.offset.x, ref.offset.y, ref.scale.x, ref.scale.y, ref.rotation})
        if (!std::isfinite(v)) fail(from + "/extensions/KHR_texture_transform", "values must be finite");
    }
    if (texCoord != 0)
      warnOnce("texCoord", from + ": uses TEXCOORD_" + std::to_string(texCoord) +
                               ", only TEXCOORD_0 is supported; using TEXCOORD_0 (and for any other such texture)");
    const int sampler = model_.textures[index].sampler;
    if (sampler >= int(model_.samplers.size()))
      fail("/textures/" + std::to_string(index) + "/sampler", "sampler " + std::to_string(sampler) + " does not exist");
    if (sampler >= 0) {
      const tinygltf::Sampler& smp = model_.samplers[sampler];
      auto wrap = [&](int mode, const char* axis) {
        switch (mode) {
          case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::ClampToEdge;
          case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::MirroredRepeat;
          case TINYGLTF_TEXTURE_WRAP_REPEAT: return TextureWrap::Repeat;
          default:
            fail("/samplers/" + std::to_string(sampler) + "/" + axis, "unknown wrap mode " + std::to_string(mode));
        }
      };
      ref.wrapS = wrap(smp.wrapS, "wrapS");
      ref.wrapT = wrap(smp.wrapT, "wrapT");
      ref.nearest = smp.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    }
    return ref;
  }

  int sceneTexture(int index, bool srgb, const std::string& from) {
    if (index < 0 || index >= int(model_.textures.size())) fail(from, "texture " + std::to_string(index) + " does not exist");
    const int source = model_.textures[index].source;
    if (source < 0 || source >= int(model_.images.size()))
      fail("/textures/" + std::to_string(index), "image " + std::to_string(source) + " does not exist");
    // One image may serve as colour (sRGB) and as data (linear): one texture per use.
    auto it = textureCache_.find({source, srgb});
    if (it != textureCache_.end()) return it->second;
    const tinygltf::Image& img = model_.images[source];
    const std::string name = path_ + "#" + (img.name.empty() ? (img.uri.empty() ? "image" + std::to_string(source) : img.uri) : img.name);
    if (img.image.empty()) fail("/images/" + std::to_string(source), "image was not decoded");
    Texture tex;
    try {
      tex = textureFromPixels(name, img.width, img.height, img.component, img.bits, img.image.data(), img.image.size(), srgb);
    } catch (const SceneError& e) {
      fail("/images/" + std::to_string(source), e.what());
    }
    const int result = int(scene_.textures.size());
    scene_.textures.push_back(std::move(tex));
    textureCache_[{source, srgb}] = result;
    return result;
  }

  void addMeshInstance(const tinygltf::Node& node, int nodeIndex, const M44f& toWorld) {
    if (node.mesh >= int(model_.meshes.size()))
      fail("/nodes/" + std::to_string(nodeIndex) + "/mesh", "mesh " + std::to_string(node.mesh) + " does not exist");
    const tinygltf::Mesh& m = model_.meshes[node.mesh];
    for (size_t p = 0; p < m.primitives.size(); ++p) {
      Shape shape;
      const std::vector<V3f>* positions = nullptr;
      if (m.primitives[p].mode == TINYGLTF_MODE_POINTS) {
        shape.kind = ShapeKind::Points;
        shape.points = scenePoints(node.mesh, int(p));
        positions = &scene_.pointClouds[shape.points].positions;
      } else {
        shape.mesh = sceneMesh(node.mesh, int(p));
        if (shape.mesh < 0) continue;
        positions = &scene_.meshes[shape.mesh].positions;
      }
      shape.name = (node.name.empty() ? "node" + std::to_string(nodeIndex) : node.name) +
                   (m.primitives.size() > 1 ? "/" + std::to_string(p) : "");
      shape.material = sceneMaterial(m.primitives[p].material);
      shape.objectToWorld = toWorld;
      // A skinned mesh's own node transform is ignored (glTF 2.0, 3.7.3.3): its joints
      // pose it in glTF world space, which the placement alone takes to the scene.
      const bool skinned = node.skin >= 0 && shape.kind == ShapeKind::Mesh &&
                           m.primitives[p].attributes.count("JOINTS_0") && m.primitives[p].attributes.count("WEIGHTS_0");
      if (node.skin >= 0 && shape.kind == ShapeKind::Mesh && !skinned)
        warn("/meshes/" + std::to_string(node.mesh) + "/primitives/" + std::to_string(p) +
             ": node " + std::to_string(nodeIndex) + " has a skin but the primitive has no JOINTS_0/WEIGHTS_0; not skinned");
      if (skinned) {
        shape.objectToWorld = placement_;
        skinned_.push_back({int(scene_.shapes.size()), nodeIndex, node.mesh, int(p)});
      } else {
        for (const V3f& pos : *positions) {
          V3f w;
          toWorld.multVecMatrix(pos, w);
          bounds_.extendBy(w);
        }
      }
      shapeNodes_.push_back({int(scene_.shapes.size()), nodeIndex});
      scene_.shapes.push_back(std::move(shape));
    }
  }

  // --- morph targets and animations -----------------------------------------------

  struct Morph {
    int gltfMesh = -1;
    std::vector<std::vector<V3f>> positions, normals;  // deltas per target
  };

  void readTargets(const tinygltf::Primitive& prim, int gltfMesh, const geom::TriangleMesh& mesh,
                   const std::string& pointer, int sceneMesh) {
    Morph morph;
    morph.gltfMesh = gltfMesh;
    const size_t n = mesh.positions.size();
    for (size_t k = 0; k < prim.targets.size(); ++k) {
      const std::string tp = pointer + "/targets/" + std::to_string(k);
      auto read = [&](const char* name, bool wanted) {
        std::vector<V3f> out;
        auto it = prim.targets[k].find(name);
        if (it == prim.targets[k].end() || !wanted) return out;
        const std::vector<float> v = readFloats(it->second, 3, tp + "/" + name);
        if (v.size() / 3 != n)
          fail(tp + "/" + name, "has " + std::to_string(v.size() / 3) + " elements for " + std::to_string(n) + " positions");
        for (size_t i = 0; i < n; ++i) {
          if (!std::isfinite(v[3 * i]) || !std::isfinite(v[3 * i + 1]) || !std::isfinite(v[3 * i + 2]))
            fail(tp + "/" + name, "non-finite value at element " + std::to_string(i));
          out.emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        }
        return out;
      };
      morph.positions.push_back(read("POSITION", true));
      morph.normals.push_back(read("NORMAL", !mesh.normals.empty()));
      if (prim.targets[k].count("TANGENT")) warn(tp + ": TANGENT morph deltas ignored");
    }
    morphs_[sceneMesh] = std::move(morph);
  }

  // Key times of a sampler: finite, strictly increasing.
  std::vector<float> keyTimes(int accessorIndex, const std::string& pointer) {
    std::vector<float> t = readFloats(accessorIndex, 1, pointer + "/input");
    if (t.empty()) fail(pointer + "/input", "has no keys");
    for (size_t i = 0; i < t.size(); ++i) {
      if (!std::isfinite(t[i])) fail(pointer + "/input", "non-finite key time");
      if (i > 0 && !(t[i] > t[i - 1])) fail(pointer + "/input", "key times must be strictly increasing");
    }
    return t;
  }

  // The sampler's output as `comps`-vectors, one per key; CUBICSPLINE keeps the values
  // (the middle of in-tangent, value, out-tangent) and is then interpolated linearly.
  std::vector<float> keyValues(const tinygltf::AnimationSampler& sampler, size_t keys, int comps, size_t perKey,
                               bool cubic, const std::string& pointer) {
    std::vector<float> v = readFloats(sampler.output, comps, pointer + "/output");
    const size_t per = perKey * size_t(comps), stride = cubic ? 3 : 1;
    if (v.size() != keys * per * stride)
      fail(pointer + "/output", "has " + std::to_string(v.size() / comps) + " elements, expected " +
                                   std::to_string(keys * perKey * stride));
    for (float x : v)
      if (!std::isfinite(x)) fail(pointer + "/output", "non-finite value");
    if (!cubic) return v;
    std::vector<float> values;
    for (size_t k = 0; k < keys; ++k) values.insert(values.end(), v.begin() + (3 * k + 1) * per, v.begin() + (3 * k + 2) * per);
    return values;
  }

  void importAnimations(const M44f& placement) {
    // Morph weights are per node (glTF "weights" channels target nodes); static ones
    // (node "weights", else mesh "weights") are baked in unless animated below.
    std::map<int, WeightTrack> weightTracks;  // by glTF node
    std::vector<GltfNode> nodes(model_.nodes.size());
    for (size_t i = 0; i < model_.nodes.size(); ++i) {
      const tinygltf::Node& n = model_.nodes[i];
      GltfNode& g = nodes[i];
      for (int c : n.children)
        if (c >= 0 && c < int(nodes.size())) nodes[c].parent = int(i);
      g.hasMatrix = n.matrix.size() == 16;
      g.matrix = localMatrix(n);
      if (n.translation.size() == 3) g.translation = V3f(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]));
      if (n.scale.size() == 3) g.scale = V3f(float(n.scale[0]), float(n.scale[1]), float(n.scale[2]));
      if (n.rotation.size() == 4)
        g.rotation = Imath::Quatf(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])).normalized();
    }
    bool transformsAnimated = false;
    float duration = 0.0f;
    clip_ = chooseClip();
    for (size_t a = 0; a < model_.animations.size(); ++a) {
      if (int(a) != clip_) continue;  // one clip plays
      const tinygltf::Animation& anim = model_.animations[a];
      for (size_t c = 0; c < anim.channels.size(); ++c) {
        const tinygltf::AnimationChannel& ch = anim.channels[c];
        const std::string cp = "/animations/" + std::to_string(a) + "/channels/" + std::to_string(c);
        if (ch.sampler < 0 || ch.sampler >= int(anim.samplers.size()))
          fail(cp + "/sampler", "sampler " + std::to_string(ch.sampler) + " does not exist");
        if (ch.target_node < 0) continue;  // no target: ignored, as the spec says
        if (ch.target_node >= int(nodes.size())) fail(cp + "/target/node", "node " + std::to_string(ch.target_node) + " does not exist");
        const std::string sp = "/animations/" + std::to_string(a) + "/samplers/" + std::to_string(ch.sampler);
        const tinygltf::AnimationSampler& sampler = anim.samplers[ch.sampler];
        geom::Interpolation interp = geom::Interpolation::Linear;
        const bool cubic = sampler.interpolation == "CUBICSPLINE";
        if (sampler.interpolation == "STEP") interp = geom::Interpolation::Step;
        else if (sampler.interpolation != "LINEAR" && !cubic)
          fail(sp + "/interpolation", "unknown interpolation '" + sampler.interpolation + "'");
        GltfNode& node = nodes[ch.target_node];
        const std::string& path = ch.target_path;
        if (path != "translation" && path != "rotation" && path != "scale" && path != "weights") {
          warn(cp + ": target path '" + path + "' ignored");
          continue;
        }
        if (path != "weights" && node.hasMatrix) {
          warn(cp + ": node " + std::to_string(ch.target_node) + " has a matrix and cannot be animated; channel ignored");
          continue;
        }
        const std::vector<float> times = keyTimes(sampler.input, sp);
        duration = std::max(duration, times.back());
        auto taken = [&](bool empty) {
          if (!empty) warn(cp + ": node " + std::to_string(ch.target_node) + " " + path + " is already animated; channel ignored");
          return !empty;
        };
        if (path == "translation" || path == "scale") {
          geom::Track<V3f>& track = path == "translation" ? node.translationTrack : node.scaleTrack;
          if (taken(track.empty())) continue;
          const std::vector<float> v = keyValues(sampler, times.size(), 3, 1, cubic, sp);
          track.times = times;
          track.interpolation = interp;
          for (size_t k = 0; k < times.size(); ++k) track.values.emplace_back(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
          transformsAnimated = true;
        } else if (path == "rotation") {
          if (taken(node.rotationTrack.empty())) continue;
          const std::vector<float> v = keyValues(sampler, times.size(), 4, 1, cubic, sp);
          node.rotationTrack.times = times;
          node.rotationTrack.interpolation = interp;
          for (size_t k = 0; k < times.size(); ++k) {
            Imath::Quatf q(v[4 * k + 3], v[4 * k], v[4 * k + 1], v[4 * k + 2]);
            if (!(q.length() > 1e-6f)) fail(sp + "/output", "zero rotation quaternion at key " + std::to_string(k));
            node.rotationTrack.values.push_back(q.normalized());
          }
          transformsAnimated = true;
        } else {
          const int mesh = model_.nodes[ch.target_node].mesh;
          if (mesh < 0 || mesh >= int(model_.meshes.size()) || model_.meshes[mesh].primitives.empty() ||
              model_.meshes[mesh].primitives[0].targets.empty()) {
            warn(cp + ": weights of a node without morph targets; channel ignored");
            continue;
          }
          if (taken(!weightTracks.count(ch.target_node))) continue;
          const size_t count = model_.meshes[mesh].primitives[0].targets.size();
          WeightTrack w;
          w.times = times;
          w.interpolation = interp;
          w.values = keyValues(sampler, times.size(), 1, count, cubic, sp);
          weightTracks[ch.target_node] = std::move(w);
        }
      }
    }

    Animation& anim = scene_.animation;
    const bool morphsAnimated = poseMorphs(weightTracks);
    GltfRig rig;
    rig.nodes = std::move(nodes);
    rig.placement = placement;
    std::set<int> skinnedShapes;
    for (const SkinnedShape& k : skinned_) skinnedShapes.insert(k.shape);
    for (const auto& [shape, node] : shapeNodes_)
      if (!skinnedShapes.count(shape)) rig.shapes.push_back({shape, node, M44f()});
    const bool animated = transformsAnimated || morphsAnimated;
    if (!skinned_.empty()) bindSkins(rig, animated);
    if (animated && (transformsAnimated || !skinned_.empty())) {
      anim.rigs.push_back(std::move(rig));
      anim.present = true;
    }
    if (anim.present) {
      anim.duration = std::max(anim.duration, duration);
      anim.defaultRange();
    }
  }

  // The clip that plays: animationChoice_ by name, else as an index; by default the
  // first (glTF clips are alternatives, e.g. walk and run: merged they fight over the
  // same nodes). -1 when the file has none.
  int chooseClip() {
    const int count = int(model_.animations.size());
    auto list = [&] {
      std::string names;
      for (int a = 0; a < count; ++a)
        names += (a ? ", " : "") + std::to_string(a) + " '" + model_.animations[size_t(a)].name + "'";
      return names;
    };
    if (animationChoice_.empty()) {
      if (count > 1)
        warn("has " + std::to_string(count) + " animations; only the first plays (choose one with --animation NAME|INDEX, or "
             "\"animation\" on a gltf shape): " + list());
      return count > 0 ? 0 : -1;
    }
    if (count == 0) fail("/animations", "animation '" + animationChoice_ + "' was asked for but the file has no animations");
    for (int a = 0; a < count; ++a)
      if (model_.animations[size_t(a)].name == animationChoice_) return a;
    const std::string& c = animationChoice_;
    if (c.size() <= 9 && std::all_of(c.begin(), c.end(), [](unsigned char ch) { return std::isdigit(ch); })) {
      const int index = std::stoi(c);
      if (index < count) return index;
    }
    fail("/animations", "no animation named or numbered '" + c + "'; the file's animations are: " + list());
  }

  // --- skins -----------------------------------------------------------------------

  struct SkinnedShape {
    int shape = -1, node = -1, gltfMesh = -1, prim = -1;
  };

  // Skin `index` of the file as rig data: joints checked, inverse bind matrices read
  // (identity without the accessor).
  GltfSkin readSkin(int index) {
    const std::string pointer = "/skins/" + std::to_string(index);
    const tinygltf::Skin& k = model_.skins[size_t(index)];
    GltfSkin skin;
    if (k.joints.empty()) fail(pointer + "/joints", "a skin needs at least one joint");
    if (k.joints.size() > 65536) fail(pointer + "/joints", "more than 65536 joints");
    for (size_t j = 0; j < k.joints.size(); ++j)
      if (k.joints[j] < 0 || k.joints[j] >= int(model_.nodes.size()))
        fail(pointer + "/joints/" + std::to_string(j), "node " + std::to_string(k.joints[j]) + " does not exist");
    skin.joints = k.joints;
    skin.inverseBind.assign(k.joints.size(), M44f());
    if (k.inverseBindMatrices >= 0) {
      const std::vector<float> v = readFloats(k.inverseBindMatrices, 16, pointer + "/inverseBindMatrices");
      if (v.size() / 16 < k.joints.size())
        fail(pointer + "/inverseBindMatrices", "has " + std::to_string(v.size() / 16) + " matrices for " +
                                                   std::to_string(k.joints.size()) + " joints");
      for (size_t j = 0; j < k.joints.size(); ++j)
        for (int e = 0; e < 16; ++e) {
          const float x = v[16 * j + size_t(e)];
          if (!std::isfinite(x)) fail(pointer + "/inverseBindMatrices", "non-finite value in matrix " + std::to_string(j));
          skin.inverseBind[j][e / 4][e % 4] = x;  // column-major column-vector = Imath row-major row-vector
        }
    }
    return skin;
  }

  // JOINTS_n/WEIGHTS_n of a primitive into `d` (4 influences per set). Weights that do
  // not sum to 1 are renormalised, with one warning per file; a vertex whose weights are
  // all zero follows its first joint.
  void readInfluences(const SkinnedShape& k, size_t vertices, size_t jointCount, MeshDeformation& d) {
    const tinygltf::Primitive& prim = model_.meshes[size_t(k.gltfMesh)].primitives[size_t(k.prim)];
    const std::string pointer = "/meshes/" + std::to_string(k.gltfMesh) + "/primitives/" + std::to_string(k.prim) + "/attributes/";
    int sets = 0;
    while (prim.attributes.count("JOINTS_" + std::to_string(sets)) && prim.attributes.count("WEIGHTS_" + std::to_string(sets))) ++sets;
    d.influences = 4 * sets;
    d.joints.assign(vertices * size_t(d.influences), 0);
    d.jointWeights.assign(vertices * size_t(d.influences), 0.0f);
    for (int set = 0; set < sets; ++set) {
      const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
      const int ja = prim.attributes.at(jn), wa = prim.attributes.at(wn);
      const int jct = accessor(ja, pointer + jn).componentType;
      if (jct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && jct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
        fail(pointer + jn, "joints must be unsigned byte or unsigned short");
      if (accessor(ja, pointer + jn).normalized) fail(pointer + jn, "joints must not be normalized");
      const int wct = accessor(wa, pointer + wn).componentType;
      if (wct != TINYGLTF_COMPONENT_TYPE_FLOAT &&
          !((wct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || wct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) &&
            accessor(wa, pointer + wn).normalized))
        fail(pointer + wn, "weights must be float or normalized unsigned byte/short");
      const std::vector<float> j = readFloats(ja, 4, pointer + jn), w = readFloats(wa, 4, pointer + wn);
      if (j.size() / 4 != vertices || w.size() / 4 != vertices)
        fail(pointer + (j.size() / 4 != vertices ? jn : wn), "has " + std::to_string((j.size() / 4 != vertices ? j : w).size() / 4) +
                                                                " elements for " + std::to_string(vertices) + " positions");
      for (size_t v = 0; v < vertices; ++v)
        for (int c = 0; c < 4; ++c) {
          const float weight = w[4 * v + size_t(c)];
          const size_t at = v * size_t(d.influences) + size_t(4 * set + c);
          if (!std::isfinite(weight) || weight < 0.0f)
            fail(pointer + wn, "weight " + std::to_string(weight) + " of vertex " + std::to_string(v) + " is not a finite number >= 0");
          if (weight == 0.0f) continue;  // its joint index may be anything
          const float joint = j[4 * v + size_t(c)];
          if (joint >= float(jointCount))
            fail(pointer + jn, "vertex " + std::to_string(v) + " names joint " + std::to_string(int(joint)) + " of a skin with " +
                                   std::to_string(jointCount) + " joints");
          d.joints[at] = uint16_t(joint);
          d.jointWeights[at] = weight;
        }
    }
    size_t renormalised = 0, unweighted = 0;
    for (size_t v = 0; v < vertices; ++v) {
      float* w = &d.jointWeights[v * size_t(d.influences)];
      double sum = 0.0;
      for (int c = 0; c < d.influences; ++c) sum += w[c];
      if (sum == 0.0) {
        w[0] = 1.0f;
        ++unweighted;
      } else if (std::abs(sum - 1.0) > 2e-3) {  // more than 8-bit quantisation leaves
        for (int c = 0; c < d.influences; ++c) w[c] = float(w[c] / sum);
        ++renormalised;
      }
    }
    if (renormalised + unweighted > 0)
      warnOnce("skin weights", pointer.substr(0, pointer.size() - 12) + ": " + std::to_string(renormalised) +
                                   " vertices have joint weights that do not sum to 1 (renormalised)" +
                                   (unweighted ? ", " + std::to_string(unweighted) + " have none (they follow their first joint)" : "") +
                                   "; further skinned primitives likewise");
  }

  // Gives each skinned shape its skin: a MeshDeformation on its mesh (copied first when
  // the mesh is also used unskinned or by another skin), posed now at t = 0. Not
  // animated: the pose is baked and the mesh does not deform.
  void bindSkins(GltfRig& rig, bool animated) {
    Animation& anim = scene_.animation;
    for (size_t i = 0; i < model_.skins.size(); ++i) rig.skins.push_back(readSkin(int(i)));
    const int rigIndex = int(anim.rigs.size());
    const std::vector<M44f> world = rig.worldMatrices(0.0f);
    std::map<std::pair<int, int>, int> targets;  // (scene mesh, skin) -> posed mesh
    for (const SkinnedShape& k : skinned_) {
      const int skin = model_.nodes[size_t(k.node)].skin;
      if (skin >= int(model_.skins.size())) fail("/nodes/" + std::to_string(k.node) + "/skin", "skin " + std::to_string(skin) + " does not exist");
      Shape& shape = scene_.shapes[size_t(k.shape)];
      const int base = shape.mesh;
      if (auto t = targets.find({base, skin}); t != targets.end()) {
        shape.mesh = t->second;
        continue;
      }
      // Other users of the mesh: unskinned shapes, or shapes with another skin.
      bool shared = false;
      for (size_t s = 0; s < scene_.shapes.size(); ++s) {
        if (int(s) == k.shape || scene_.shapes[s].kind != ShapeKind::Mesh || scene_.shapes[s].mesh != base) continue;
        bool sameSkin = false;
        for (const SkinnedShape& o : skinned_) sameSkin |= o.shape == int(s) && model_.nodes[size_t(o.node)].skin == skin;
        shared |= !sameSkin;
      }
      int target = base;
      MeshDeformation* d = nullptr;
      for (auto& e : anim.deformations)
        if (e.mesh == base) d = &e;
      if (shared) {
        geom::TriangleMesh copy = scene_.meshes[size_t(base)];
        copy.name += " (skin " + std::to_string(skin) + ")";
        target = int(scene_.meshes.size());
        scene_.meshes.push_back(std::move(copy));
        if (d) {
          MeshDeformation c = *d;
          c.mesh = target;
          anim.deformations.push_back(std::move(c));
          d = &anim.deformations.back();
        } else {
          d = nullptr;
        }
      }
      targets[{base, skin}] = target;
      shape.mesh = target;
      geom::TriangleMesh& mesh = scene_.meshes[size_t(target)];
      MeshDeformation fresh;
      MeshDeformation& def = d ? *d : fresh;
      def.mesh = target;
      def.rig = rigIndex;
      def.skin = skin;
      if (!d) {  // no morph: the mesh as loaded (static morph weights baked) is the rest
        mesh.restPositions = mesh.positions;
        mesh.restNormals = mesh.normals;
      }
      def.restTangents = mesh.tangents;
      readInfluences(k, mesh.positions.size(), rig.skins[size_t(skin)].joints.size(), def);
      // Pose at t = 0 (morph weights at their t = 0 values first), so the mesh's
      // positions and this file's bounds are a real pose before any applyFrame.
      std::vector<V3f> p = mesh.restPositions, n = mesh.restNormals;
      if (d && !def.targetPositions.empty()) {
        std::vector<float> w = def.weights;
        def.weightTrack.at(0.0f, w.size(), w);
        for (size_t t = 0; t < w.size(); ++t)
          for (size_t v = 0; v < def.targetPositions[t].size(); ++v) p[v] += def.targetPositions[t][v] * w[t];
      }
      applySkin(def, rig, world, p, n, mesh);
      if (!animated) {
        mesh.restPositions.clear();  // a still pose: nothing deforms
        mesh.restNormals.clear();
      } else if (!d) {
        anim.deformations.push_back(std::move(fresh));
      }
    }
    for (const SkinnedShape& k : skinned_) {
      const Shape& shape = scene_.shapes[size_t(k.shape)];
      for (const V3f& pos : scene_.meshes[size_t(shape.mesh)].positions) {
        V3f w;
        shape.objectToWorld.multVecMatrix(pos, w);
        bounds_.extendBy(w);
      }
    }
  }

  // Gives every node instance of a morphed mesh its own weights. The first node using a
  // scene mesh keeps it; a later node with a different pose (its own weights channel, or
  // other static weights) gets its own copy of the unposed mesh, as copy on deform does
  // for JSON deformers. Nodes with equal static weights keep sharing one baked mesh.
  // True when some mesh's weights are animated.
  bool poseMorphs(const std::map<int, WeightTrack>& weightTracks) {
    bool animated = false;
    Animation& anim = scene_.animation;
    std::map<int, geom::TriangleMesh> unposed;  // scene mesh -> before any bake
    for (const auto& [sceneMesh, morph] : morphs_) unposed[sceneMesh] = scene_.meshes[sceneMesh];
    struct Posed {
      int base = -1, node = -1, mesh = -1;
      std::vector<float> weights;
      const WeightTrack* track = nullptr;
    };
    std::vector<Posed> posed;
    for (const auto& [shapeIndex, nodeIndex] : shapeNodes_) {
      const int base = scene_.shapes[shapeIndex].mesh;
      auto found = morphs_.find(base);
      if (found == morphs_.end()) continue;
      const Morph& morph = found->second;
      const tinygltf::Node& node = model_.nodes[nodeIndex];
      const std::vector<double>& given = node.weights.empty() ? model_.meshes[morph.gltfMesh].weights : node.weights;
      std::vector<float> weights(morph.positions.size(), 0.0f);
      for (size_t k = 0; k < weights.size() && k < given.size(); ++k) weights[k] = float(given[k]);
      auto t = weightTracks.find(nodeIndex);
      const WeightTrack* track = t == weightTracks.end() ? nullptr : &t->second;
      if (track && track->values.size() != track->times.size() * weights.size())
        fail("/meshes/" + std::to_string(morph.gltfMesh), "primitives have different numbers of morph targets");
      int target = -1;
      bool baseUsed = false;
      for (const Posed& p : posed) {
        if (p.base != base) continue;
        baseUsed = true;
        if (p.node == nodeIndex || (!p.track && !track && p.weights == weights)) target = p.mesh;
      }
      if (target < 0) {
        target = base;
        if (baseUsed) {
          geom::TriangleMesh copy = unposed[base];
          copy.name += " (node " + std::to_string(nodeIndex) + ")";
          target = int(scene_.meshes.size());
          scene_.meshes.push_back(std::move(copy));
        }
        posed.push_back({base, nodeIndex, target, weights, track});
        MeshDeformation d;
        d.targetPositions = morph.positions;
        d.targetNormals = morph.normals;
        d.weights = weights;
        geom::TriangleMesh& mesh = scene_.meshes[target];
        if (!track) {
          bakeWeights(d, mesh);  // not animated: the default weights, applied once
        } else {
          mesh.restPositions = mesh.positions;
          mesh.restNormals = mesh.normals;
          d.mesh = target;
          d.weightTrack = *track;
          anim.deformations.push_back(std::move(d));
          anim.present = true;
          animated = true;
        }
      }
      scene_.shapes[shapeIndex].mesh = target;
    }
    return animated;
  }

  // positions += sum w_k delta_k (normals likewise, renormalised): a still pose.
  static void bakeWeights(const MeshDeformation& d, geom::TriangleMesh& mesh) {
    for (size_t k = 0; k < d.weights.size(); ++k) {
      const float w = d.weights[k];
      if (w == 0.0f) continue;
      for (size_t i = 0; i < d.targetPositions[k].size(); ++i) mesh.positions[i] += d.targetPositions[k][i] * w;
      for (size_t i = 0; i < d.targetNormals[k].size(); ++i) mesh.normals[i] += d.targetNormals[k][i] * w;
    }
    for (V3f& n : mesh.normals) {
      const float len = n.length();
      if (len > 0.0f) n /= len;
    }
  }

  Scene& scene_;
  std::string path_;
  std::vector<std::string>* warnings_;
  tinygltf::Model model_;
  std::string ioError_, imageError_;  // the first refusal of readWholeFile / decodeImage
  std::string requiredError_;         // an unsupported extensionsRequired, found by the prepass
  bool binary_ = false, prepassPending_ = false;
  detail::GltfPrepass prepass_;
  long long texels_ = 0;              // decoded so far, against kMaxTexelsPerImage
  bool takeCamera_ = true, cameraSet_ = false;
  M44f placement_;
  std::string animationChoice_;  // --animation: a clip's name or index; empty = the first
  int clip_ = -1;                // the clip that plays (-1: none)
  std::vector<SkinnedShape> skinned_;
  Imath::Box3f bounds_;
  std::map<std::pair<int, int>, int> meshCache_, pointsCache_;
  bool pointsWarned_ = false;
  std::map<int, int> materialCache_;
  std::set<std::string> warnedOnce_;
  std::map<std::pair<int, bool>, int> textureCache_;  // (image, sRGB) -> Scene::textures
  std::map<int, Morph> morphs_;                    // by scene mesh
  std::vector<std::pair<int, int>> shapeNodes_;    // (scene shape, glTF node)
};

}  // namespace

bool isGltfFileExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".gltf" || ext == ".glb";
}

GltfImport appendGltf(Scene& scene, const std::string& path, const M44f& placement, bool takeCamera,
                      std::vector<std::string>* warnings, const std::string& animation) {
  // Build into a copy so a failure half-way leaves the caller's scene untouched.
  Scene work = scene;
  GltfReader reader(work, path, warnings, animation);
  GltfImport result = reader.run(placement, takeCamera);
  scene = std::move(work);
  return result;
}

}  // namespace gt::scene
