#!/usr/bin/env python3
"""make.py — writes tests/data/textured/: a small textured, normal-mapped scene, every image
computed here (python3 with zlib writes the PNGs; nothing is downloaded). Run from anywhere:
python3 tests/data/textured/make.py. The outputs are committed; this says how they were made.

textured.gltf (external PNG files beside it):
  - a tiled floor: albedo, metallic-roughness and a normal map from a height field of raised
    tiles and grooves (generated tangents: no TANGENT in the file);
  - a back wall with the same textures through KHR_texture_transform (scale 3, rotated);
  - a UV sphere mesh of gold stripes with a dimpled normal map;
  - a fence quad whose alpha (MASK) is a grid of round holes, casting a patterned shadow;
  - an emissive-textured light quad (a warm gradient, emissiveStrength 12).
"""
import base64
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write_png(path, w, h, pixel):
    """pixel(x, y) -> (r, g, b, a) bytes; row 0 at the top."""
    raw = bytearray()
    for y in range(h):
        raw.append(0)
        for x in range(w):
            raw.extend(bytes(max(0, min(255, int(round(c)))) for c in pixel(x, y)))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def normal_map(height, w, h, strength):
    """A tangent-space normal map from height(x, y) (wrapping): +X right, +Y up the image."""
    def pixel(x, y):
        dx = (height((x + 1) % w, y) - height((x - 1) % w, y)) * 0.5 * strength
        dy = (height(x, (y + 1) % h) - height(x, (y - 1) % h)) * 0.5 * strength
        # Up the image is -y: the slope along +Y is -dy.
        n = (-dx, dy, 1.0)
        s = math.sqrt(sum(c * c for c in n))
        return tuple((c / s * 0.5 + 0.5) * 255 for c in n) + (255,)
    return pixel


def hash01(i, j):
    v = (i * 73856093) ^ (j * 19349663)
    v = (v ^ (v >> 13)) * 1274126177 & 0xFFFFFFFF
    return (v & 0xFFFF) / 65535.0


# ---- Images -----------------------------------------------------------------------------------

T = 96  # tile texture size: 4 x 4 tiles of 24 texels


def tile_height(x, y):
    cx, cy = x % 24, y % 24
    edge = min(cx, cy, 23 - cx, 23 - cy)
    return min(edge, 3) / 3.0  # grooves 0, tile tops 1, bevelled over 3 texels


def tile_albedo(x, y):
    i, j = x // 24, y // 24
    t = 0.75 + 0.25 * hash01(i, j)
    if tile_height(x, y) < 0.34:
        return (70, 66, 60, 255)  # grout
    warm = (i + j) % 2
    base = (205, 150, 105) if warm else (175, 180, 170)
    n = 0.9 + 0.1 * hash01(x, y)
    return tuple(c * t * n for c in base) + (255,)


def tile_mr(x, y):
    # G roughness (polished tiles, rough grout), B metal 0.
    return (0, 90 if tile_height(x, y) > 0.5 else 240, 0, 255)


SW, SH = 128, 64  # sphere textures


def stripe_albedo(x, y):
    band = (y // 8) % 2
    return (235, 180, 80, 255) if band else (150, 60, 40, 255)


def stripe_mr(x, y):
    band = (y // 8) % 2
    return (0, 70 if band else 180, 255 if band else 0, 255)  # gold bands metal, red diffuse


def dimple_height(x, y):
    cx, cy = (x % 8) - 3.5, (y % 8) - 3.5
    r = math.sqrt(cx * cx + cy * cy)
    return -max(0.0, 1.0 - r / 3.5) ** 2


F = 64  # fence alpha


def fence(x, y):
    cx, cy = (x % 16) - 7.5, (y % 16) - 7.5
    hole = cx * cx + cy * cy < 5.5 * 5.5
    return (60, 90, 140, 0 if hole else 255)


def light_gradient(x, y):
    t = y / 15.0
    return (255, 200 + 55 * (1 - t), 150 + 100 * (1 - t), 255)


def write_images():
    write_png(os.path.join(HERE, "tiles_albedo.png"), T, T, tile_albedo)
    write_png(os.path.join(HERE, "tiles_mr.png"), T, T, tile_mr)
    write_png(os.path.join(HERE, "tiles_normal.png"), T, T, normal_map(tile_height, T, T, 2.0))
    write_png(os.path.join(HERE, "stripes_albedo.png"), SW, SH, stripe_albedo)
    write_png(os.path.join(HERE, "stripes_mr.png"), SW, SH, stripe_mr)
    write_png(os.path.join(HERE, "dimples_normal.png"), SW, SH,
              normal_map(dimple_height, SW, SH, 1.5))
    write_png(os.path.join(HERE, "fence.png"), F, F, fence)
    write_png(os.path.join(HERE, "light.png"), 16, 16, light_gradient)


# ---- Geometry ---------------------------------------------------------------------------------


class Doc:
    def __init__(self):
        self.bin = bytearray()
        self.g = {"asset": {"version": "2.0", "generator": "tests/data/textured/make.py"},
                  "scene": 0, "scenes": [{"nodes": [], "extras": {"drt": {"background": [0.02, 0.025, 0.03]}}}],
                  "nodes": [], "meshes": [], "accessors": [], "bufferViews": [], "materials": [],
                  "images": [], "textures": [], "samplers": [{"wrapS": 10497, "wrapT": 10497}],
                  "extensionsUsed": ["KHR_texture_transform", "KHR_materials_emissive_strength"]}

    def accessor(self, values, comps, ctype="f", target=None):
        fmt = {"f": "<%df", "H": "<%dH"}[ctype] % len(values)
        data = struct.pack(fmt, *values)
        off = len(self.bin)
        self.bin += data
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": off, "byteLength": len(data)}
        self.g["bufferViews"].append(view)
        a = {"bufferView": len(self.g["bufferViews"]) - 1,
             "componentType": 5126 if ctype == "f" else 5123,
             "count": len(values) // comps,
             "type": {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}[comps]}
        if comps == 3:
            a["min"] = [min(values[i::3]) for i in range(3)]
            a["max"] = [max(values[i::3]) for i in range(3)]
        self.g["accessors"].append(a)
        return len(self.g["accessors"]) - 1

    def texture(self, uri, sampler=0):
        self.g["images"].append({"uri": uri})
        self.g["textures"].append({"source": len(self.g["images"]) - 1, "sampler": sampler})
        return len(self.g["textures"]) - 1

    def material(self, m):
        self.g["materials"].append(m)
        return len(self.g["materials"]) - 1

    def mesh(self, name, pos, nor, uv, idx, material, translation=(0, 0, 0)):
        prim = {"attributes": {"POSITION": self.accessor(pos, 3), "NORMAL": self.accessor(nor, 3),
                               "TEXCOORD_0": self.accessor(uv, 2)},
                "indices": self.accessor(idx, 1, "H"), "material": material}
        self.g["meshes"].append({"name": name, "primitives": [prim]})
        self.g["nodes"].append({"name": name, "mesh": len(self.g["meshes"]) - 1,
                                "translation": list(translation)})
        self.g["scenes"][0]["nodes"].append(len(self.g["nodes"]) - 1)

    def quad(self, name, corner, a, b, material, uv_scale=1.0):
        """corner + s a + t b, front along a x b, the image upright for a right and b up."""
        p = [corner, [corner[i] + a[i] for i in range(3)],
             [corner[i] + a[i] + b[i] for i in range(3)], [corner[i] + b[i] for i in range(3)]]
        n = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        ln = math.sqrt(sum(c * c for c in n))
        n = [c / ln for c in n]
        uv = [0, uv_scale, uv_scale, uv_scale, uv_scale, 0, 0, 0]
        self.mesh(name, sum(p, []), n * 4, uv, [0, 1, 2, 0, 2, 3], material)

    def sphere(self, name, centre, r, material, rings=24, segments=48):
        pos, nor, uv, idx = [], [], [], []
        for i in range(rings + 1):
            th = math.pi * i / rings
            for j in range(segments + 1):
                ph = 2 * math.pi * j / segments
                n = [math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph)]
                pos += [r * c for c in n]
                nor += n
                uv += [j / segments, i / rings]
        row = segments + 1
        for i in range(rings):
            for j in range(segments):
                a, b, c, d = i * row + j, i * row + j + 1, (i + 1) * row + j + 1, (i + 1) * row + j
                # Counter-clockwise seen from outside: (a, d, c) and (a, c, b).
                idx += [a, d, c, a, c, b]
        self.mesh(name, pos, nor, uv, idx, material, centre)

    def write(self, path):
        self.g["buffers"] = [{"byteLength": len(self.bin), "uri": "data:application/octet-stream;base64,"
                              + base64.b64encode(bytes(self.bin)).decode()}]
        with open(path, "w") as f:
            json.dump(self.g, f, indent=1)
            f.write("\n")


def main():
    write_images()
    d = Doc()
    albedo, mr, normal = (d.texture("tiles_albedo.png"), d.texture("tiles_mr.png"),
                          d.texture("tiles_normal.png"))
    tiles = {"name": "tiles", "pbrMetallicRoughness": {
        "baseColorTexture": {"index": albedo}, "metallicRoughnessTexture": {"index": mr},
        "metallicFactor": 1.0, "roughnessFactor": 1.0}, "normalTexture": {"index": normal}}
    floor = d.material(tiles)
    wall = dict(tiles, name="wall tiles")
    xf = {"extensions": {"KHR_texture_transform": {"scale": [1.5, 1.5], "rotation": 0.3}}}
    wall["pbrMetallicRoughness"] = dict(tiles["pbrMetallicRoughness"],
                                        baseColorTexture=dict({"index": albedo}, **xf),
                                        metallicRoughnessTexture=dict({"index": mr}, **xf))
    wall["normalTexture"] = dict({"index": normal, "scale": 0.7}, **xf)
    wall = d.material(wall)
    stripes = d.material({"name": "striped ball", "pbrMetallicRoughness": {
        "baseColorTexture": {"index": d.texture("stripes_albedo.png")},
        "metallicRoughnessTexture": {"index": d.texture("stripes_mr.png")},
        "metallicFactor": 1.0, "roughnessFactor": 1.0},
        "normalTexture": {"index": d.texture("dimples_normal.png")}})
    d.g["samplers"].append({"magFilter": 9728, "wrapS": 10497, "wrapT": 10497})
    fence = d.material({"name": "fence", "alphaMode": "MASK", "alphaCutoff": 0.5,
                        "doubleSided": True, "pbrMetallicRoughness": {
                            "baseColorTexture": {"index": d.texture("fence.png", sampler=1)},
                            "metallicFactor": 0.0, "roughnessFactor": 1.0}})
    light = d.material({"name": "light", "emissiveFactor": [1.0, 1.0, 1.0],
                        "emissiveTexture": {"index": d.texture("light.png")},
                        "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 12.0}},
                        "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1],
                                                 "metallicFactor": 0.0}})
    d.quad("floor", [-2, 0, 2], [4, 0, 0], [0, 0, -4], floor, uv_scale=2.0)
    d.quad("wall", [-2, 0, -2], [4, 0, 0], [0, 2.5, 0], wall, uv_scale=2.0)
    d.sphere("ball", [0.55, 0.55, -0.4], 0.55, stripes)
    d.quad("fence", [-1.6, 0.0, 0.6], [1.2, 0, -1.0], [0, 1.1, 0], fence, uv_scale=2.0)
    # The light faces down (a x b = -Y), up and to the right of the scene.
    d.quad("light", [-0.4, 3.0, 0.2], [1.6, 0, 0], [0, 0, 1.6], light)
    cam_pos, target = [0.2, 1.5, 3.6], [0.0, 0.55, -0.3]
    f = [target[i] - cam_pos[i] for i in range(3)]
    lf = math.sqrt(sum(c * c for c in f))
    f = [c / lf for c in f]
    # A camera looks down -Z: the rotation taking -Z to f about the axis (-Z) x f.
    ax = [0 * f[2] - (-1) * f[1], (-1) * f[0] - 0 * f[2], 0.0]
    s = math.sqrt(sum(c * c for c in ax))
    ang = math.acos(max(-1.0, min(1.0, -f[2])))
    q = [ax[0] / s * math.sin(ang / 2), ax[1] / s * math.sin(ang / 2), 0.0, math.cos(ang / 2)]
    d.g["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.75, "aspectRatio": 1.0,
                                                              "znear": 0.01}}]
    d.g["nodes"].append({"name": "camera", "camera": 0, "translation": cam_pos, "rotation": q})
    d.g["scenes"][0]["nodes"].append(len(d.g["nodes"]) - 1)
    d.write(os.path.join(HERE, "textured.gltf"))


if __name__ == "__main__":
    main()
