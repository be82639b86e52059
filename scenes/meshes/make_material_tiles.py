#!/usr/bin/env python3
"""Writes material_tiles.gltf: six upright unit tiles, one glTF 2.0 material feature each,
so a render shows (and tests/render/gltf_materials_test.cpp measures) every one:

  x = -3.75  emissive     emissiveTexture (nearest) black on the left half, white on the
                          right; emissiveFactor 1, KHR_materials_emissive_strength 3
  x = -2.25  normal map   normalTexture of 4 vertical ridges, no TANGENT (generated)
  x = -0.75  alpha mask   base colour RGBA with round holes (alpha 0), KHR_texture_transform
                          scale 2 (holes repeat twice), alphaMode MASK
  x =  0.75  metal-rough  metallicRoughnessTexture: roughness ramp, metal on the right half
  x =  2.25  COLOR_0      vertex colours red, green, blue, yellow at the corners
  x =  3.75  blend        blue, alpha 0.4, alphaMode BLEND, single-sided

Each tile spans u (left to right) and v (top to bottom) over [0, 1]; bottom edge at y = 0.1.
Buffers and images are embedded as base64 data URIs; no dependencies beyond Python.

Regenerate with:  python3 scenes/meshes/make_material_tiles.py > scenes/meshes/material_tiles.gltf
"""
import base64, json, math, struct, zlib


def png(width, height, pixel, channels):
    """pixel(x, y) -> tuple of `channels` bytes (3 RGB, 4 RGBA)."""
    raw = b"".join(b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(width)) for y in range(height))
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    colour_type = 6 if channels == 4 else 2
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def emissive(x, y):  # 16 x 16: left half black, right half white
    return (255, 255, 255) if x >= 8 else (0, 0, 0)


def ridges(x, y):  # 64 x 4: tangent-space normal (-a cos(2 pi 4 u), 0, 1), normalised
    u = (x + 0.5) / 64
    nx, nz = -0.8 * math.cos(2 * math.pi * 4 * u), 1.0
    l = math.hypot(nx, nz)
    return (round((nx / l * 0.5 + 0.5) * 255), 128, round((nz / l * 0.5 + 0.5) * 255))


def holes(x, y):  # 32 x 32: green, 2 x 2 round holes of radius 0.3 cell (alpha 0)
    cx, cy = (x + 0.5) / 16 % 1 - 0.5, (y + 0.5) / 16 % 1 - 0.5
    return (40, 160, 60, 0 if cx * cx + cy * cy < 0.09 else 255)


def metal_rough(x, y):  # 16 x 1: G = roughness ramp 0.1 ... 0.9, B = metal on the right half
    return (0, round((0.1 + 0.8 * x / 15) * 255), 255 if x >= 8 else 0)


images = [png(16, 16, emissive, 3), png(64, 4, ridges, 3), png(32, 32, holes, 4), png(16, 1, metal_rough, 3)]

blob = bytearray()
views, accessors = [], []
def add(data, fmt, count, type_, component=5126, target=None, minmax=None, normalized=False):
    global blob
    while len(blob) % 4: blob += b"\x00"
    off = len(blob)
    blob += struct.pack("<%d%s" % (len(data), fmt), *data)
    view = {"buffer": 0, "byteOffset": off, "byteLength": len(blob) - off}
    if target: view["target"] = target
    views.append(view)
    acc = {"bufferView": len(views) - 1, "componentType": component, "count": count, "type": type_}
    if minmax: acc["min"], acc["max"] = minmax
    if normalized: acc["normalized"] = True
    accessors.append(acc)
    return len(accessors) - 1

# The tile: corners bottom-left, bottom-right, top-right, top-left; counter-clockwise
# seen from +z (its front).
pos = [-0.5, 0.1, 0, 0.5, 0.1, 0, 0.5, 1.1, 0, -0.5, 1.1, 0]
nrm = [0, 0, 1] * 4
uv = [0, 1, 1, 1, 1, 0, 0, 0]
aPos = add(pos, "f", 4, "VEC3", target=34962, minmax=([-0.5, 0.1, 0], [0.5, 1.1, 0]))
aNrm = add(nrm, "f", 4, "VEC3", target=34962)
aUv = add(uv, "f", 4, "VEC2", target=34962)
aIdx = add([0, 1, 2, 0, 2, 3], "H", 6, "SCALAR", component=5123, target=34963)
aCol = add([255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 0, 255], "B", 4, "VEC4",
           component=5121, target=34962, normalized=True)
image_views = []
for im in images:
    while len(blob) % 4: blob += b"\x00"
    views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(im)})
    blob += im
    image_views.append(len(views) - 1)

attributes = {"POSITION": aPos, "NORMAL": aNrm, "TEXCOORD_0": aUv}
def mesh(name, material, extra=None):
    a = dict(attributes, **(extra or {}))
    return {"name": name, "primitives": [{"attributes": a, "indices": aIdx, "material": material}]}

names = ["emissive", "normal_map", "alpha_mask", "metal_rough", "vertex_colours", "blend"]
gltf = {
    "asset": {"version": "2.0", "generator": "gabortrace scenes/meshes/make_material_tiles.py"},
    "extensionsUsed": ["KHR_materials_emissive_strength", "KHR_texture_transform"],
    "scene": 0,
    "scenes": [{"nodes": list(range(6))}],
    "nodes": [{"name": n, "mesh": i, "translation": [-3.75 + 1.5 * i, 0, 0]} for i, n in enumerate(names)],
    "meshes": [mesh("emissive", 0), mesh("normal_map", 1), mesh("alpha_mask", 2), mesh("metal_rough", 3),
               mesh("vertex_colours", 4, {"COLOR_0": aCol}), mesh("blend", 5)],
    "materials": [
        {"name": "emissive", "pbrMetallicRoughness": {"baseColorFactor": [0.05, 0.05, 0.05, 1], "metallicFactor": 0},
         "emissiveFactor": [1, 1, 1], "emissiveTexture": {"index": 0},
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 3}}},
        {"name": "normal_map", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.7, 1], "metallicFactor": 0,
                                                         "roughnessFactor": 0.6},
         "normalTexture": {"index": 1}},
        {"name": "alpha_mask", "pbrMetallicRoughness": {"baseColorTexture": {"index": 2, "extensions": {
            "KHR_texture_transform": {"scale": [2, 2]}}}, "metallicFactor": 0, "roughnessFactor": 0.8},
         "alphaMode": "MASK", "doubleSided": True},
        {"name": "metal_rough", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.78, 0.34, 1], "metallicFactor": 1,
                                                          "roughnessFactor": 1, "metallicRoughnessTexture": {"index": 3}}},
        {"name": "vertex_colours", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0.7}},
        {"name": "blend", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.3, 0.9, 0.4], "metallicFactor": 0},
         "alphaMode": "BLEND"},
    ],
    "samplers": [{"magFilter": 9728, "minFilter": 9728}],
    "textures": [{"source": 0, "sampler": 0}, {"source": 1}, {"source": 2, "sampler": 0}, {"source": 3, "sampler": 0}],
    "images": [{"name": n, "bufferView": v, "mimeType": "image/png"}
               for n, v in zip(["emissive", "ridges", "holes", "metal_rough"], image_views)],
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(blob),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
}
print(json.dumps(gltf, indent=1))
