#!/usr/bin/env bash
# Makes checker_globe_draco.glb, the KHR_draco_mesh_compression fixture of
# tests/scene/gltf_extensions_test.cpp: scenes/meshes/checker_globe.gltf with its two
# meshes Draco-compressed by Draco's own transcoder (Debian package `draco`, 1.5.5), so
# the test reads a file made by another implementation than ours. Positions are
# quantised to 11 bits (the transcoder's default), which the test's bounds tolerance
# allows for. Run from anywhere; rewrites the file in place.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
draco_transcoder -i "$here/../../../scenes/meshes/checker_globe.gltf" -o "$here/checker_globe_draco.glb" -qp 11
