#!/usr/bin/env bash
# make.sh — writes lit_sphere_gltfpack.gltf + .bin: tests/data/gltf/draco's plain scene as
# gltfpack (meshoptimizer's glTF packer, npm package gltfpack 1.3.0; only this script needs it,
# the tests read the files) quantises it for KHR_mesh_quantization: 16-bit positions and
# texture coordinates dequantised by node scales and KHR_texture_transform, 8-bit normals.
# tests/images/test_images.cpp renders it against the plain file.
set -euo pipefail
cd "$(dirname "$0")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && npm install --silent gltfpack@1.3.0 >/dev/null)
cp ../draco/lit_sphere.gltf ../draco/stripes.png "$work/"
"$work/node_modules/.bin/gltfpack" -i "$work/lit_sphere.gltf" -o "$work/lit_sphere_gltfpack.gltf"
cp "$work/lit_sphere_gltfpack.gltf" "$work/lit_sphere_gltfpack.bin" .
cp ../draco/stripes.png .
