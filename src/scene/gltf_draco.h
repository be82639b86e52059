// KHR_draco_mesh_compression for the glTF reader, in two steps around tinygltf.
// Debian's tinygltf is built without its optional Draco support (and that code indexes
// bufferViews and attributes unchecked), and it refuses a Draco primitive's indices
// accessor, which by the extension's spec has no bufferView. So:
//  1. prepassGltf, on the file's bytes before tinygltf parses them, takes "indices" out
//     of every Draco primitive (remembered in GltfPrepass) and lists extensionsRequired,
//     so that an unsupported required extension is refused by name before tinygltf
//     stumbles over what it means.
//  2. decodeDracoPrimitives, on the parsed model, decodes each Draco bufferView with
//     libdraco and appends the decoded attributes and indices as new buffers and views,
//     rebinding the primitive's accessors to them; the rest of the reader then reads
//     them as any other accessor (bounds-checked as usual).
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace tinygltf {
class Model;
}

namespace gt::scene::detail {

inline constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";

struct GltfPrepass {
  std::vector<std::string> extensionsRequired;  // as the document lists them
  std::map<std::pair<int, int>, int> dracoIndices;  // (mesh, primitive) -> its "indices" accessor
};

// Reads the JSON of a .gltf text or .glb container (`binary`) in `bytes`, and rewrites
// `bytes` when a Draco primitive had indices. Leaves `bytes` alone and returns an empty
// prepass when the JSON cannot be read: tinygltf then reports what is wrong.
GltfPrepass prepassGltf(std::vector<unsigned char>& bytes, bool binary);

// Decodes every Draco primitive of `model`. Throws SceneError("<JSON pointer>: ...") for
// a malformed extension object, a Draco stream libdraco refuses, decoded counts that do
// not match the accessors' claims or an attribute id that is not in the stream.
void decodeDracoPrimitives(tinygltf::Model& model, const GltfPrepass& prepass);

}  // namespace gt::scene::detail
