#!/usr/bin/env python3
"""make.py — writes the KHR_draco_mesh_compression test scene: `lit_sphere.gltf`, a UV sphere
with normals and texture coordinates (a striped texture, `stripes.png`) on a floor under a
quad light, seen by a camera, and
`lit_sphere_draco.gltf` + `.bin`, the same meshes compressed by Draco's own transcoder
(`draco_transcoder`, Debian's `draco` package; only this script needs it, the tests read the
files). The transcoder keeps meshes, materials and nodes but drops the camera, which is put
back, so the two files differ only in how their meshes are stored.
tests/host/test_draco.cpp says what they must load as.

    python3 tests/data/gltf/draco/make.py
"""
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "..", "tools"))
from crosscheck_scenes import write_png8  # noqa: E402
from gltf_builder import Gltf  # noqa: E402


def uv_sphere(centre, radius, rings=8, segments=16):
    pos, nor, uv, idx = [], [], [], []
    for i in range(rings + 1):
        theta = math.pi * i / rings
        for j in range(segments + 1):
            phi = 2 * math.pi * j / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi))
            pos.append(tuple(c + radius * d for c, d in zip(centre, n)))
            nor.append(n)
            uv.append((j / segments, i / rings))
    for i in range(rings):
        for j in range(segments):
            a, b = i * (segments + 1) + j, (i + 1) * (segments + 1) + j
            # No triangle of zero area at the poles (Draco drops those).
            if i > 0:
                idx += [a, a + 1, b]
            if i < rings - 1:
                idx += [b, a + 1, b + 1]
    return pos, nor, uv, idx


def main():
    g = Gltf()
    floor = g.material("floor", (0.7, 0.7, 0.7))
    # Four stripes around the ball, nearest: a UV the compression moved would show.
    write_png8(os.path.join(HERE, "stripes.png"),
               [[(230, 80, 40), (240, 240, 240), (40, 90, 220), (240, 240, 240)]])
    ball = g.material("ball", (1.0, 1.0, 1.0), base_texture="stripes.png")
    lamp = g.material("lamp", (0.0, 0.0, 0.0), emission=(1.0, 1.0, 1.0))
    g.node("floor", g.quad("floor", [-2, 0, 2], [4, 0, 0], [0, 0, -4], floor))
    pos, nor, uv, idx = uv_sphere((0.0, 0.6, 0.0), 0.6)
    g.node("ball", g.mesh("ball", pos, idx, ball, normals=nor, uvs=uv))
    g.node("lamp", g.quad("lamp", [-0.5, 2.0, -0.5], [1, 0, 0], [0, 0, 1], lamp))  # faces -Y
    g.camera("camera", [0.0, 1.2, 3.5], [0.0, 0.5, 0.0], yfov=0.8)
    plain = os.path.join(HERE, "lit_sphere.gltf")
    g.write(plain)
    draco = os.path.join(HERE, "lit_sphere_draco.gltf")
    subprocess.run(["draco_transcoder", "-i", plain, "-o", draco, "-qp", "16", "-qt", "14",
                    "-qn", "12"], check=True, stdout=subprocess.DEVNULL)
    with open(plain) as f:
        original = json.load(f)
    with open(draco) as f:
        doc = json.load(f)
    # The camera back on its node (the transcoder keeps the node, empty, in its place).
    doc["cameras"] = original["cameras"]
    for k, n in enumerate(original["nodes"]):
        if "camera" in n:
            doc["nodes"][k] = n
    doc["asset"]["generator"] = "drt tests/data/gltf/draco/make.py (draco_transcoder)"
    with open(draco, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
