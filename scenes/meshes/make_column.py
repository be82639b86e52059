#!/usr/bin/env python3
"""Writes column.obj: a column 2 units tall (foot at y = 0) with a rounded-square cross
section (superellipse |x|^4 + |z|^4 = 0.3^4), so that a twist about its axis is visible
in its silhouette; closed by flat caps. Quads without uvs or normals: the loader
triangulates and computes smooth normals with OpenMesh. Used by scenes/deform_twist.json.

Regenerate with:  python3 scenes/meshes/make_column.py > scenes/meshes/column.obj
"""
import math

N, M = 64, 48      # segments around the axis, along the height
H, R = 2.0, 0.3

print("# column.obj: written by make_column.py")
for j in range(M + 1):
    y = H * j / M
    for i in range(N):
        a = 2 * math.pi * i / N
        c, s = math.cos(a), math.sin(a)
        # superellipse of exponent 4: r(a) = R / (|cos|^4 + |sin|^4)^(1/4)
        r = R / (abs(c) ** 4 + abs(s) ** 4) ** 0.25
        print("v %.6f %.6f %.6f" % (r * c, y, r * s))
print("v 0 0 0")
print("v 0 %.6f 0" % H)
bottom, top = (M + 1) * N + 1, (M + 1) * N + 2
for j in range(M):
    for i in range(N):
        a = j * N + i + 1
        b = j * N + (i + 1) % N + 1
        print("f %d %d %d %d" % (a, a + N, b + N, b))  # counter-clockwise seen from outside
for i in range(N):
    a, b = i + 1, (i + 1) % N + 1
    print("f %d %d %d" % (bottom, a, b))
    print("f %d %d %d" % (top, M * N + b, M * N + a))
