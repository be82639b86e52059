#include "scene/gltf_draco.h"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/mesh/mesh.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string_view>

#include "scene/scene_error.h"

namespace gt::scene::detail {
namespace {

[[noreturn]] void fail(const std::string& pointer, const std::string& what) { throw SceneError(pointer + ": " + what); }

uint32_t readU32(const unsigned char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;  // glTF is little-endian, as is every platform we build for
}
void writeU32(unsigned char* p, uint32_t v) { std::memcpy(p, &v, 4); }

// A decoded primitive claims at most this many elements per accessor (as an accessor
// without a bufferView does): the accessors' counts are checked against it before
// decoding, and the decoded counts against the accessors' after.
constexpr size_t kMaxDecodedElements = size_t(1) << 26;

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
  }
}

// A non-negative integer in a tinygltf Value (ints and integral reals), else -1.
int nonNegativeInt(const tinygltf::Value& v) {
  if (!v.IsNumber()) return -1;
  const double d = v.GetNumberAsDouble();
  if (!(d >= 0.0 && d <= double(std::numeric_limits<int>::max())) || d != std::floor(d)) return -1;
  return int(d);
}

// The points of `attribute`, converted by libdraco to T (dequantised, and normalised
// or not as the attribute says), `comps` components each, into `out`.
template <class T>
bool convertAll(const draco::PointAttribute& attribute, size_t points, int comps, unsigned char* out) {
  T values[4] = {};
  for (size_t i = 0; i < points; ++i) {
    const draco::AttributeValueIndex avi = attribute.mapped_index(draco::PointIndex(uint32_t(i)));
    if (avi.value() >= attribute.size()) return false;
    if (!attribute.ConvertValue<T>(avi, int8_t(comps), values)) return false;
    std::memcpy(out + i * comps * sizeof(T), values, comps * sizeof(T));
  }
  return true;
}

bool convertAttribute(const draco::PointAttribute& attribute, int componentType, size_t points, int comps,
                      unsigned char* out) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return convertAll<int8_t>(attribute, points, comps, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return convertAll<uint8_t>(attribute, points, comps, out);
    case TINYGLTF_COMPONENT_TYPE_SHORT: return convertAll<int16_t>(attribute, points, comps, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return convertAll<uint16_t>(attribute, points, comps, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return convertAll<uint32_t>(attribute, points, comps, out);
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return convertAll<float>(attribute, points, comps, out);
    default: return false;
  }
}

size_t componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

class DracoDecoder {
 public:
  explicit DracoDecoder(tinygltf::Model& model) : model_(model) {}

  void primitive(int m, int p, const tinygltf::Value& ext) {
    tinygltf::Primitive& prim = model_.meshes[size_t(m)].primitives[size_t(p)];
    const std::string pointer = "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
    const std::string ep = pointer + "/extensions/" + kDracoExtension;
    if (!ext.IsObject()) fail(ep, "must be an object");
    const int view = nonNegativeInt(ext.Get("bufferView"));
    if (view < 0) fail(ep + "/bufferView", "must be a bufferView index");
    const tinygltf::Value& attributes = ext.Get("attributes");
    if (!attributes.IsObject()) fail(ep + "/attributes", "must be an object of attribute ids");
    // The claims, checked before anything is decoded or allocated.
    struct Wanted {
      std::string name;
      int id, accessor;
    };
    std::vector<Wanted> wanted;
    for (const std::string& name : attributes.Keys()) {
      const int id = nonNegativeInt(attributes.Get(name));
      if (id < 0) fail(ep + "/attributes/" + name, "must be a Draco attribute id (a non-negative integer)");
      auto it = prim.attributes.find(name);
      if (it == prim.attributes.end()) fail(ep + "/attributes/" + name, "is not one of the primitive's attributes");
      claimed(it->second, pointer + "/attributes/" + name);
      wanted.push_back({name, id, it->second});
    }
    if (prim.indices >= 0) claimed(prim.indices, pointer + "/indices");

    const draco::PointCloud& cloud = decoded(view, ep);
    const auto* mesh = dynamic_cast<const draco::Mesh*>(&cloud);
    const size_t points = cloud.num_points();
    if (prim.indices >= 0) {
      if (!mesh || mesh->num_faces() == 0) fail(ep, "the primitive has indices but its Draco data has no triangles");
      bindIndices(prim.indices, view, *mesh);
    } else if (mesh && mesh->num_faces() > 0 && prim.mode != TINYGLTF_MODE_POINTS) {
      fail(pointer, "has no indices, but its Draco data holds " + std::to_string(mesh->num_faces()) + " triangles");
    }
    for (const Wanted& w : wanted) {
      const draco::PointAttribute* attribute = cloud.GetAttributeByUniqueId(uint32_t(w.id));
      if (!attribute)
        fail(ep + "/attributes/" + w.name, "Draco attribute id " + std::to_string(w.id) + " is not in the Draco data");
      bindAttribute(w.accessor, view, w.id, *attribute, points, ep + "/attributes/" + w.name);
    }
  }

 private:
  // An accessor a Draco primitive names: it must exist, not be sparse, and claim a count
  // within kMaxDecodedElements.
  void claimed(int index, const std::string& from) const {
    if (index < 0 || size_t(index) >= model_.accessors.size())
      fail(from, "accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = model_.accessors[size_t(index)];
    const std::string ap = "/accessors/" + std::to_string(index);
    if (a.sparse.isSparse) fail(ap, "is sparse, which a Draco-compressed accessor cannot be");
    if (a.count > kMaxDecodedElements)
      fail(ap, "claims " + std::to_string(a.count) + " elements of Draco-compressed data; at most " +
                   std::to_string(kMaxDecodedElements) + " are accepted");
  }

  // The Draco data of bufferView `view`, decoded once for every primitive that uses it.
  const draco::PointCloud& decoded(int view, const std::string& ep) {
    auto it = decoded_.find(view);
    if (it != decoded_.end()) return *it->second;
    const std::string vp = "/bufferViews/" + std::to_string(view);
    if (size_t(view) >= model_.bufferViews.size()) fail(ep + "/bufferView", "bufferView " + std::to_string(view) + " does not exist");
    const tinygltf::BufferView& v = model_.bufferViews[size_t(view)];
    if (v.buffer < 0 || size_t(v.buffer) >= model_.buffers.size())
      fail(vp, "buffer " + std::to_string(v.buffer) + " does not exist");
    const std::vector<unsigned char>& data = model_.buffers[size_t(v.buffer)].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
      fail(vp, "extends past the end of buffer " + std::to_string(v.buffer) + " (" + std::to_string(data.size()) + " bytes)");
    if (v.byteLength == 0) fail(vp, "holds no Draco data (byteLength 0)");
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data.data() + v.byteOffset), v.byteLength);
    draco::Decoder decoder;
    std::unique_ptr<draco::PointCloud> cloud;
    try {
      auto result = decoder.DecodePointCloudFromBuffer(&buffer);
      if (!result.ok()) fail(ep, "cannot decode the Draco data in bufferView " + std::to_string(view) + ": " + result.status().error_msg_string());
      cloud = std::move(result).value();
    } catch (const std::bad_alloc&) {
      fail(ep, "the Draco data in bufferView " + std::to_string(view) + " needs more memory than this machine has (corrupt?)");
    } catch (const std::length_error&) {
      fail(ep, "the Draco data in bufferView " + std::to_string(view) + " claims an impossible size (corrupt?)");
    }
    if (!cloud) fail(ep, "cannot decode the Draco data in bufferView " + std::to_string(view));
    return *(decoded_[view] = std::move(cloud));
  }

  // Accessor `index` becomes a view of `bytes`; an accessor two Draco streams (or two
  // attributes of one) would fill is refused.
  bool alreadyBound(int index, int view, int id) {
    auto [it, fresh] = bound_.emplace(index, std::make_pair(view, id));
    if (fresh) return false;
    if (it->second != std::make_pair(view, id))
      fail("/accessors/" + std::to_string(index), "is filled from two different Draco attributes or streams");
    return true;
  }
  void rebind(int index, std::vector<unsigned char> bytes) {
    tinygltf::Buffer buffer;
    buffer.data = std::move(bytes);
    tinygltf::BufferView view;
    view.buffer = int(model_.buffers.size());
    view.byteOffset = 0;
    view.byteLength = buffer.data.size();
    view.byteStride = 0;
    model_.buffers.push_back(std::move(buffer));
    model_.bufferViews.push_back(view);
    tinygltf::Accessor& a = model_.accessors[size_t(index)];
    a.bufferView = int(model_.bufferViews.size()) - 1;
    a.byteOffset = 0;
  }

  void bindIndices(int index, int view, const draco::Mesh& mesh) {
    if (alreadyBound(index, view, -1)) return;
    tinygltf::Accessor& a = model_.accessors[size_t(index)];
    const std::string ap = "/accessors/" + std::to_string(index);
    const size_t count = size_t(mesh.num_faces()) * 3;
    if (a.count != count)
      fail(ap, "claims " + std::to_string(a.count) + " indices, the Draco data decodes to " + std::to_string(count) +
                   " (" + std::to_string(mesh.num_faces()) + " triangles)");
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(ap, "indices must be SCALAR");
    // Decoded as 32-bit whatever the file's type: every index is checked here.
    std::vector<unsigned char> bytes(count * 4);
    const uint32_t points = mesh.num_points();
    for (uint32_t f = 0; f < mesh.num_faces(); ++f) {
      const draco::Mesh::Face& face = mesh.face(draco::FaceIndex(f));
      for (int k = 0; k < 3; ++k) {
        const uint32_t i = face[k].value();
        if (i >= points)
          fail(ap, "decoded index " + std::to_string(i) + " of triangle " + std::to_string(f) + " is out of range (" +
                       std::to_string(points) + " points)");
        std::memcpy(bytes.data() + (3 * size_t(f) + k) * 4, &i, 4);
      }
    }
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    rebind(index, std::move(bytes));
  }

  void bindAttribute(int index, int view, int id, const draco::PointAttribute& attribute, size_t points,
                     const std::string& from) {
    if (alreadyBound(index, view, id)) return;
    const tinygltf::Accessor& a = model_.accessors[size_t(index)];
    const std::string ap = "/accessors/" + std::to_string(index);
    if (a.count != points)
      fail(ap, "claims " + std::to_string(a.count) + " elements, the Draco data decodes to " + std::to_string(points) +
                   " points (" + from + ")");
    const int comps = componentCount(a.type);
    const size_t csize = componentSize(a.componentType);
    if (comps == 0 || csize == 0) fail(ap, "unsupported accessor type/componentType for Draco data");
    if (attribute.num_components() != comps)
      fail(from, "Draco attribute " + std::to_string(id) + " has " + std::to_string(int(attribute.num_components())) +
                     " components, its accessor " + std::to_string(comps));
    if (!attribute.is_mapping_identity() && attribute.indices_map_size() < points)
      fail(from, "Draco attribute " + std::to_string(id) + " maps fewer values than there are points");
    std::vector<unsigned char> bytes(points * size_t(comps) * csize);
    if (!convertAttribute(attribute, a.componentType, points, comps, bytes.data()))
      fail(from, "Draco attribute " + std::to_string(id) + " cannot be read as the accessor's component type");
    rebind(index, std::move(bytes));
  }

  tinygltf::Model& model_;
  std::map<int, std::unique_ptr<draco::PointCloud>> decoded_;  // by bufferView
  std::map<int, std::pair<int, int>> bound_;                    // accessor -> (bufferView, attribute id; -1 indices)
};

}  // namespace

GltfPrepass prepassGltf(std::vector<unsigned char>& bytes, bool binary) {
  GltfPrepass out;
  size_t begin = 0, length = bytes.size();
  if (binary) {
    // GLB: a 12-byte header, then the JSON chunk (length, type "JSON", data).
    if (bytes.size() < 20 || std::memcmp(bytes.data(), "glTF", 4) != 0 || readU32(&bytes[16]) != 0x4E4F534Au ||
        readU32(&bytes[12]) > bytes.size() - 20)
      return out;
    begin = 20;
    length = readU32(&bytes[12]);
  }
  const char* text = reinterpret_cast<const char*>(bytes.data()) + begin;
  const std::string_view view(text, length);
  if (view.find(kDracoExtension) == std::string_view::npos && view.find("extensionsRequired") == std::string_view::npos)
    return out;  // nothing to do: spare the second parse
  // Parsing is iterative, but dumping is recursive: a document nested deeper than any
  // real glTF is read for its extensionsRequired but not rewritten.
  bool deep = false;
  const nlohmann::json::parser_callback_t depth = [&deep](int d, nlohmann::json::parse_event_t, nlohmann::json&) {
    deep = deep || d > 256;
    return true;
  };
  nlohmann::json j = nlohmann::json::parse(text, text + length, depth, false);
  if (j.is_discarded() || !j.is_object()) return out;
  if (auto it = j.find("extensionsRequired"); it != j.end() && it->is_array())
    for (const auto& e : *it)
      if (e.is_string()) out.extensionsRequired.push_back(e.get<std::string>());
  bool changed = false;
  auto meshes = j.find("meshes");
  if (meshes != j.end() && meshes->is_array()) {
    for (size_t m = 0; m < meshes->size(); ++m) {
      nlohmann::json& mesh = (*meshes)[m];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      nlohmann::json& prims = mesh["primitives"];
      for (size_t p = 0; p < prims.size(); ++p) {
        nlohmann::json& prim = prims[p];
        if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() ||
            !prim["extensions"].contains(kDracoExtension) || !prim.contains("indices"))
          continue;
        const nlohmann::json& indices = prim["indices"];
        if (!indices.is_number_integer() || indices.get<long long>() < 0 ||
            indices.get<long long>() > std::numeric_limits<int>::max())
          continue;  // left for tinygltf to refuse
        out.dracoIndices[{int(m), int(p)}] = int(indices.get<long long>());
        prim.erase("indices");
        changed = true;
      }
    }
  }
  if (!changed || deep) return out;
  std::string json = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (!binary) {
    bytes.assign(json.begin(), json.end());
    return out;
  }
  while (json.size() % 4) json.push_back(' ');  // chunks are 4-byte aligned, JSON padded with spaces
  const uint64_t total = uint64_t(readU32(&bytes[8])) - length + json.size();
  if (json.size() > std::numeric_limits<uint32_t>::max() || total > std::numeric_limits<uint32_t>::max()) return out;
  std::vector<unsigned char> glb(bytes.begin(), bytes.begin() + 20);
  writeU32(&glb[8], uint32_t(total));
  writeU32(&glb[12], uint32_t(json.size()));
  glb.insert(glb.end(), json.begin(), json.end());
  glb.insert(glb.end(), bytes.begin() + 20 + std::ptrdiff_t(length), bytes.end());  // the BIN chunk, unchanged
  bytes = std::move(glb);
  return out;
}

void decodeDracoPrimitives(tinygltf::Model& model, const GltfPrepass& prepass) {
  DracoDecoder decoder(model);
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    for (size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      tinygltf::Primitive& prim = model.meshes[m].primitives[p];
      auto taken = prepass.dracoIndices.find({int(m), int(p)});
      if (taken != prepass.dracoIndices.end()) prim.indices = taken->second;  // what the prepass took out
      auto ext = prim.extensions.find(kDracoExtension);
      if (ext != prim.extensions.end()) decoder.primitive(int(m), int(p), ext->second);
    }
  }
}

}  // namespace gt::scene::detail
