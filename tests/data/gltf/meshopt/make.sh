#!/usr/bin/env bash
# make.sh — writes the EXT_meshopt_compression test files from tests/data/gltf/draco's plain
# scene, its ball made to turn and slide over one second (animate.py):
#   lit_sphere_meshopt.gltf + .bin   gltfpack -cc -ke (npm gltfpack 1.3.0; -ke keeps the
#                                    shutter in the camera node's extras): attributes, triangles,
#                                    the octahedral (normals), quaternion (rotation keys) and
#                                    exponential (translation keys) filters;
#   lit_sphere_twin.gltf + .bin      the same file with every view decoded by meshoptimizer's own
#                                    decoder (npm meshoptimizer 1.3.0, twin.cjs) into a plain
#                                    buffer: what drt's decoder must load it as.
# Only this script needs npm; the tests read the files (tests/host/test_meshopt.cpp).
set -euo pipefail
cd "$(dirname "$0")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && npm install --silent gltfpack@1.3.0 meshoptimizer@1.3.0 >/dev/null)
cp ../draco/lit_sphere.gltf ../draco/stripes.png twin.cjs "$work/"
python3 animate.py "$work/lit_sphere.gltf" "$work/animated.gltf"
"$work/node_modules/.bin/gltfpack" -i "$work/animated.gltf" -o "$work/lit_sphere_meshopt.gltf" -cc -ke
node "$work/twin.cjs" "$work/lit_sphere_meshopt.gltf" "$work/lit_sphere_twin.gltf"
cp "$work"/lit_sphere_meshopt.* "$work"/lit_sphere_twin.* ../draco/stripes.png .
