// A small skinned glTF built in code for the skin tests (tests/scene, tests/app): a
// strip bent by a two-joint skeleton.
//  mesh 0: a strip in z = 0, x in [0, 2] at x = 0, 0.5, 1, 1.5, 2 and y = +-0.1 (10
//    vertices, 8 triangles), normals +z, a white double-sided diffuse material. Vertices with x < 1 follow joint 0, x > 1
//    joint 1, x = 1 both with weight 1/2.
//  node 0 "root": joint 0, at the origin, children [1]
//  node 1 "tip": joint 1, translation (1, 0, 0)
//  node 2 "strip": mesh 0, skin 0, translation (5, 0, 0), which the spec says to ignore
//  skin 0: joints [0, 1], inverse bind matrices identity and translate(-1, 0, 0)
//  animation 0 "bend": tip rotates about +y from 0 to -90 degrees over t in [0, 1]
//    (LINEAR): the strip's outer half lifts towards +z.
//  animation 1 "lift": root translates from (0, 0, 0) to (0, -2, 0) over t in [0, 2], and
//    tip holds 90 degrees about +z (a second channel on tip's rotation: merged with
//    clip 0 it would be "already animated").
#pragma once
#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace gt::test {

struct StripOptions {
  bool byteWeights = false;  // WEIGHTS_0 as normalized unsigned bytes summing to 200/255 at x = 1
  int badJoint = -1;         // >= 0: vertex 0 names this joint (with weight 1)
  bool animations = true;
};

inline tinygltf::Model skinnedStrip(const StripOptions& o = {}) {
  tinygltf::Model m;
  std::vector<unsigned char> buf;
  auto put = [&](const void* data, size_t bytes) {
    const size_t at = buf.size();
    buf.resize(at + bytes);
    std::memcpy(buf.data() + at, data, bytes);
    while (buf.size() % 4) buf.push_back(0);
    return at;
  };
  auto accessor = [&](const void* data, size_t bytes, int componentType, int type, size_t count, bool normalized = false,
                      std::vector<double> minv = {}, std::vector<double> maxv = {}) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = put(data, bytes);
    v.byteLength = bytes;
    m.bufferViews.push_back(v);
    tinygltf::Accessor a;
    a.bufferView = int(m.bufferViews.size()) - 1;
    a.componentType = componentType;
    a.type = type;
    a.count = count;
    a.normalized = normalized;
    a.minValues = minv;
    a.maxValues = maxv;
    m.accessors.push_back(a);
    return int(m.accessors.size()) - 1;
  };
  std::vector<float> pos, nrm, wf;
  std::vector<uint8_t> joints, wb;
  for (int i = 0; i < 5; ++i)
    for (float y : {-0.1f, 0.1f}) {
      const float x = 0.5f * float(i);
      pos.insert(pos.end(), {x, y, 0.0f});
      nrm.insert(nrm.end(), {0.0f, 0.0f, 1.0f});
      const float w1 = x < 1.0f ? 0.0f : x > 1.0f ? 1.0f : 0.5f;
      joints.insert(joints.end(), {0, 1, 0, 0});
      wf.insert(wf.end(), {1.0f - w1, w1, 0.0f, 0.0f});
      const uint8_t b0 = x < 1.0f ? 255 : x > 1.0f ? 0 : 100, b1 = x < 1.0f ? 0 : x > 1.0f ? 255 : 100;
      wb.insert(wb.end(), {b0, b1, 0, 0});
    }
  if (o.badJoint >= 0) joints[0] = uint8_t(o.badJoint), wf[0] = 1.0f, wb[0] = 255;
  std::vector<uint16_t> idx;
  for (uint16_t i = 0; i < 4; ++i) {
    const uint16_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    idx.insert(idx.end(), {a, c, b, b, c, d});
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = accessor(pos.data(), pos.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 10,
                                         false, {0, -0.1, 0}, {2, 0.1, 0});
  prim.attributes["NORMAL"] = accessor(nrm.data(), nrm.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 10);
  prim.attributes["JOINTS_0"] = accessor(joints.data(), joints.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 10);
  prim.attributes["WEIGHTS_0"] =
      o.byteWeights ? accessor(wb.data(), wb.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 10, true)
                    : accessor(wf.data(), wf.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 10);
  prim.indices = accessor(idx.data(), idx.size() * 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, idx.size());
  tinygltf::Material mat;  // white diffuse, double-sided: the lifted tip faces away from a front-right camera
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.doubleSided = true;
  m.materials.push_back(mat);
  prim.material = 0;
  tinygltf::Mesh mesh;
  mesh.name = "strip";
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);

  // Column-major 4x4: identity, and a translation by (-1, 0, 0) (element 12).
  std::vector<float> ibm(32, 0.0f);
  for (int k = 0; k < 2; ++k)
    for (int d = 0; d < 4; ++d) ibm[16 * k + 5 * d] = 1.0f;
  ibm[16 + 12] = -1.0f;
  tinygltf::Skin skin;
  skin.joints = {0, 1};
  skin.inverseBindMatrices = accessor(ibm.data(), ibm.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 2);
  m.skins.push_back(skin);

  tinygltf::Node root, tip, strip;
  root.name = "root";
  root.children = {1};
  tip.name = "tip";
  tip.translation = {1, 0, 0};
  strip.name = "strip";
  strip.mesh = 0;
  strip.skin = 0;
  strip.translation = {5, 0, 0};
  m.nodes = {root, tip, strip};
  tinygltf::Scene scene;
  scene.nodes = {0, 2};
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  if (o.animations) {
    auto sampler = [&](tinygltf::Animation& a, const std::vector<float>& times, const std::vector<float>& values, int type) {
      tinygltf::AnimationSampler s;
      s.input = accessor(times.data(), times.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, times.size(),
                         false, {times.front()}, {times.back()});
      s.output = accessor(values.data(), values.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT, type, times.size());
      s.interpolation = "LINEAR";
      a.samplers.push_back(s);
      return int(a.samplers.size()) - 1;
    };
    auto channel = [](tinygltf::Animation& a, int s, int node, const char* path) {
      tinygltf::AnimationChannel c;
      c.sampler = s;
      c.target_node = node;
      c.target_path = path;
      a.channels.push_back(c);
    };
    const float h = float(std::sqrt(0.5));  // sin and cos of 45 degrees
    tinygltf::Animation bend;
    bend.name = "bend";
    channel(bend, sampler(bend, {0.0f, 1.0f}, {0, 0, 0, 1, 0, -h, 0, h}, TINYGLTF_TYPE_VEC4), 1, "rotation");
    tinygltf::Animation lift;
    lift.name = "lift";
    channel(lift, sampler(lift, {0.0f, 2.0f}, {0, 0, 0, 0, -2, 0}, TINYGLTF_TYPE_VEC3), 0, "translation");
    channel(lift, sampler(lift, {0.0f, 2.0f}, {0, 0, h, h, 0, 0, h, h}, TINYGLTF_TYPE_VEC4), 1, "rotation");
    m.animations = {bend, lift};
  }
  tinygltf::Buffer b;
  b.data = buf;
  m.buffers.push_back(b);
  m.asset.version = "2.0";
  return m;
}

}  // namespace gt::test
