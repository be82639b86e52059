#!/usr/bin/env python3
"""Writes morph_sheet.gltf: a small animated glTF 2.0 asset for the animation loader.
A 9x9-vertex sheet in the xy plane ([-1,1]^2, normals +z) with one morph target that
lifts each vertex by dz = 0.1 (x + 1) (a ramp), and one animation with three channels
on the sheet's node:
  weights      LINEAR       t = 0, 1, 2 s   -> 0, 1, 0
  translation  STEP         t = 0, 1 s      -> (0,0,0), (0.5,0,0)
  rotation     CUBICSPLINE  t = 0, 2 s      -> identity, 90 degrees about z (zero tangents)
tests/scene/animation_test.cpp checks the loader's evaluation against these numbers.
Buffers are embedded as base64 data URIs; no dependencies beyond Python.

Regenerate with:  python3 scenes/meshes/make_morph_gltf.py > scenes/meshes/morph_sheet.gltf
"""
import base64, json, math, struct

N = 9
pos, nrm, dz, idx = [], [], [], []
for j in range(N):
    for i in range(N):
        x, y = -1 + 2 * i / (N - 1), -1 + 2 * j / (N - 1)
        pos += [x, y, 0.0]
        nrm += [0.0, 0.0, 1.0]
        dz += [0.0, 0.0, 0.1 * (x + 1)]
for j in range(N - 1):
    for i in range(N - 1):
        a = j * N + i
        idx += [a, a + 1, a + N + 1, a, a + N + 1, a + N]

s45 = math.sin(math.pi / 4)
times_w = [0.0, 1.0, 2.0]
weights = [0.0, 1.0, 0.0]
times_t = [0.0, 1.0]
trans = [0, 0, 0, 0.5, 0, 0]
times_r = [0.0, 2.0]
# CUBICSPLINE: per key in-tangent, value, out-tangent (xyzw).
rot = [0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,
       0, 0, 0, 0, 0, 0, s45, s45, 0, 0, 0, 0]

chunks = []
def add(data, fmt):
    raw = struct.pack("<%d%s" % (len(data), fmt), *data)
    while len(raw) % 4:
        raw += b"\0"
    off = sum(len(c) for c in chunks)
    chunks.append(raw)
    return off, len(raw)

views, accessors = [], []
def accessor(data, fmt, ctype, atype, count, target=None, minmax=False):
    off, length = add(data, fmt)
    v = {"buffer": 0, "byteOffset": off, "byteLength": length}
    if target:
        v["target"] = target
    views.append(v)
    a = {"bufferView": len(views) - 1, "componentType": ctype, "type": atype, "count": count}
    if minmax:
        a["min"] = [min(data[k::3]) for k in range(3)]
        a["max"] = [max(data[k::3]) for k in range(3)]
    accessors.append(a)
    return len(accessors) - 1

FLOAT, UINT = 5126, 5125
aPos = accessor(pos, "f", FLOAT, "VEC3", N * N, 34962, True)
aNrm = accessor(nrm, "f", FLOAT, "VEC3", N * N, 34962)
aDz = accessor(dz, "f", FLOAT, "VEC3", N * N, 34962, True)
aIdx = accessor(idx, "I", UINT, "SCALAR", len(idx), 34963)
aTw = accessor(times_w, "f", FLOAT, "SCALAR", 3)
aW = accessor(weights, "f", FLOAT, "SCALAR", 3)
aTt = accessor(times_t, "f", FLOAT, "SCALAR", 2)
aT = accessor(trans, "f", FLOAT, "VEC3", 2)
aTr = accessor(times_r, "f", FLOAT, "SCALAR", 2)
aR = accessor(rot, "f", FLOAT, "VEC4", 6)
for a, t in ((aTw, times_w), (aTt, times_t), (aTr, times_r)):
    accessors[a]["min"], accessors[a]["max"] = [min(t)], [max(t)]

buf = b"".join(chunks)
gltf = {
    "asset": {"version": "2.0", "generator": "gabortrace make_morph_gltf.py"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "sheet", "mesh": 0}],
    "meshes": [{"name": "sheet", "weights": [0.0],
                "primitives": [{"attributes": {"POSITION": aPos, "NORMAL": aNrm}, "indices": aIdx,
                                "targets": [{"POSITION": aDz}]}]}],
    "animations": [{"name": "lift", "samplers": [
        {"input": aTw, "output": aW, "interpolation": "LINEAR"},
        {"input": aTt, "output": aT, "interpolation": "STEP"},
        {"input": aTr, "output": aR, "interpolation": "CUBICSPLINE"}],
        "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}},
                     {"sampler": 1, "target": {"node": 0, "path": "translation"}},
                     {"sampler": 2, "target": {"node": 0, "path": "rotation"}}]}],
    "buffers": [{"byteLength": len(buf),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
    "bufferViews": views,
    "accessors": accessors,
}
print(json.dumps(gltf, indent=1))
