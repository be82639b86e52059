#!/usr/bin/env python3
"""Writes checker_globe.gltf: a small glTF 2.0 asset with everything the loader reads:
a node hierarchy (a parent with translation/rotation, a child with a scale, a matrix
node), one mesh instanced by two nodes, an indexed UV sphere with normals, uvs and
tangents, a non-indexed box primitive, PBR materials (one with an embedded PNG
checker base-colour texture, one emissive-free metal) and a perspective camera.
Buffers and image are embedded as base64 data URIs; no dependencies beyond Python.

Regenerate with:  python3 scenes/meshes/make_gltf.py > scenes/meshes/checker_globe.gltf
"""
import base64, json, math, struct, zlib

def png(width, height, rows):
    """rows: list of bytes objects, RGB8 each."""
    raw = b"".join(b"\x00" + r for r in rows)
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))

# 64x32 checker, 8x4 squares; the top-left square is orange so orientation is visible.
W, H = 64, 32
rows = []
for y in range(H):
    r = bytearray()
    for x in range(W):
        c = ((x // 8) + (y // 8)) % 2
        if x < 8 and y < 8:
            r += bytes((240, 120, 20))
        else:
            r += bytes((230, 230, 220)) if c else bytes((30, 60, 140))
    rows.append(bytes(r))
image = png(W, H, rows)

# UV sphere, poles on Y, v = 0 at the north pole (glTF: v grows down the image).
SEG, RINGS = 32, 16
pos, nrm, uv, tan, idx = [], [], [], [], []
for j in range(RINGS + 1):
    v = j / RINGS
    theta = math.pi * v
    for i in range(SEG + 1):
        u = i / SEG
        phi = 2 * math.pi * u
        n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
        pos += n; nrm += n; uv += (u, v)
        tan += (-math.sin(phi), 0.0, -math.cos(phi), 1.0)
for j in range(RINGS):
    for i in range(SEG):
        a = j * (SEG + 1) + i; b = a + 1; c = a + SEG + 1; d = c + 1
        if j != 0: idx += (a, c, b)
        if j != RINGS - 1: idx += (b, c, d)

# Box corners, 12 triangles without indices (each face two triangles, outward winding).
box = []
faces = [((1, 0, 0), (0, 0, -1)), ((-1, 0, 0), (0, 0, 1)), ((0, 1, 0), (1, 0, 0)),
         ((0, -1, 0), (1, 0, 0)), ((0, 0, 1), (1, 0, 0)), ((0, 0, -1), (-1, 0, 0))]
for n, t in faces:
    b = (n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0])
    corner = lambda s, r: tuple(0.5 * (n[k] + s * t[k] + r * b[k]) for k in range(3))
    quad = [corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)]
    for tri in ((0, 1, 2), (0, 2, 3)):
        for k in tri: box += quad[k]

blob = bytearray()
views, accessors = [], []
def add(data, fmt, count, comps, type_, target=None, minmax=None, component=5126):
    global blob
    while len(blob) % 4: blob += b"\x00"
    off = len(blob)
    blob += struct.pack("<%d%s" % (len(data), fmt), *data)
    view = {"buffer": 0, "byteOffset": off, "byteLength": len(blob) - off}
    if target: view["target"] = target
    views.append(view)
    acc = {"bufferView": len(views) - 1, "componentType": component, "count": count, "type": type_}
    if minmax: acc["min"], acc["max"] = minmax
    accessors.append(acc)
    return len(accessors) - 1

nv = len(pos) // 3
aPos = add(pos, "f", nv, 3, "VEC3", 34962, ([-1, -1, -1], [1, 1, 1]))
aNrm = add(nrm, "f", nv, 3, "VEC3", 34962)
aUv = add(uv, "f", nv, 2, "VEC2", 34962)
aTan = add(tan, "f", nv, 4, "VEC4", 34962)
aIdx = add(idx, "H", len(idx), 1, "SCALAR", 34963, component=5123)
aBox = add(box, "f", len(box) // 3, 3, "VEC3", 34962, ([-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]))
while len(blob) % 4: blob += b"\x00"
img_off = len(blob)
blob += image
views.append({"buffer": 0, "byteOffset": img_off, "byteLength": len(image)})

s = math.sqrt(0.5)
gltf = {
    "asset": {"version": "2.0", "generator": "gabortrace scenes/meshes/make_gltf.py"},
    "scene": 0,
    "scenes": [{"nodes": [0, 3, 4]}],
    "nodes": [
        {"name": "globe-stand", "translation": [0, 1, 0], "rotation": [0, math.sin(0.3), 0, math.cos(0.3)],
         "children": [1, 2]},
        {"name": "globe", "mesh": 0},
        {"name": "small-globe", "mesh": 0, "translation": [1.7, -0.55, 0.4], "scale": [0.45, 0.45, 0.45]},
        {"name": "plinth", "mesh": 1, "matrix": [2.5, 0, 0, 0, 0, 0.2, 0, 0, 0, 0, 2.5, 0, 0, -0.1, 0, 1]},
        {"name": "camera", "camera": 0, "translation": [2.2, 2.6, 4.6],
         "rotation": [-0.19, 0.2, 0.04, 0.96]},
    ],
    "meshes": [
        {"name": "sphere", "primitives": [{"attributes": {"POSITION": aPos, "NORMAL": aNrm, "TEXCOORD_0": aUv,
                                                          "TANGENT": aTan}, "indices": aIdx, "material": 0}]},
        {"name": "box", "primitives": [{"attributes": {"POSITION": aBox}, "material": 1}]},
    ],
    "materials": [
        {"name": "checker", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0,
                                                       "roughnessFactor": 0.45}},
        {"name": "brushed", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.85, 0.75, 1], "metallicFactor": 1.0,
                                                       "roughnessFactor": 0.35}},
    ],
    "textures": [{"source": 0}],
    "images": [{"name": "checker", "bufferView": len(views) - 1, "mimeType": "image/png"}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.75, "znear": 0.05, "aspectRatio": 1.6}}],
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(blob),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
}
print(json.dumps(gltf, indent=1))
