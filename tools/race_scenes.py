"""race_scenes.py — the scenes tools/race renders with drt and with Mitsuba 3 to compare time x
error at equal samples per pixel.

Each scene is a crosscheck_scenes.Scene: one neutral description converted to glTF (what drt
reads) and to a Mitsuba 3 scene dict, with the conventions of that file's docstring and of
docs/crosscheck.md (which checks them). Eight kinds, the issue's list, in this order (the last
one is the traversal-bound scene, left out of the "first seven" mean):

  cornell     Cornell box, quad light, mirror sphere, a box; 8 bounces
  penumbra    a square light (two triangles) over a sphere occluder; direct light only (B=1)
  dof         five spheres on a floor, thin lens, lit by a uniform sky only; 4 bounces
  checker     glass and mirror spheres on a checker floor, area light and background; 12 bounces
  motion      a sphere translating over the shutter [0, 1] past a still one; 4 bounces
  furnace     white furnace: a diffuse sphere (albedo 0.8) in a uniform background; 8 bounces
  whitted     Whitted-style mirror and glass spheres, a point light, a checker floor; 8 bounces
  displaced   a displaced sphere of 330,624 triangles on a ground plane, quad light, dim sky;
              4 bounces

A checker floor is two triangle meshes (one per colour; drt has no textures). The motion scene's
sphere is a glTF translation track; Mitsuba 3 has no moving shapes, so tools/race renders its
twin as an average over `slices` times (jittered in their strata), see tools/race.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from crosscheck_scenes import Scene  # noqa: E402


def checker_floor(s, corner, size, n, mat0, mat1, y=0.0):
    """An n x n checker of squares on the plane y, facing up, as one mesh per material."""
    cell = size / n
    parts = {0: ([], []), 1: ([], [])}
    for i in range(n):
        for j in range(n):
            pos, idx = parts[(i + j) % 2]
            x, z = corner[0] + i * cell, corner[1] + j * cell
            k = len(pos)
            # Counter-clockwise seen from +Y: (x, z+c), (x+c, z+c), (x+c, z), (x, z).
            pos += [[x, y, z + cell], [x + cell, y, z + cell], [x + cell, y, z], [x, y, z]]
            idx += [k, k + 1, k + 2, k, k + 2, k + 3]
    for which, mat in ((0, mat0), (1, mat1)):
        pos, idx = parts[which]
        s.mesh(pos, idx, None, mat)


def displaced_sphere(centre, radius, rings=288, segments=576):
    """A UV sphere whose radius is modulated by smooth bumps of the direction: positions and
    counter-clockwise (outward) indices, 2 * segments * (rings - 1) triangles (330,624 by
    default), no normals (flat shading)."""
    th = np.pi * np.arange(rings + 1) / rings
    ph = 2 * np.pi * np.arange(segments + 1) / segments
    th, ph = np.meshgrid(th, ph, indexing="ij")
    n = np.stack([np.sin(th) * np.cos(ph), np.cos(th), np.sin(th) * np.sin(ph)], axis=-1)
    x, y, z = n[..., 0], n[..., 1], n[..., 2]
    bump = (0.06 * np.sin(9 * x) * np.sin(9 * y) * np.sin(9 * z) +
            0.025 * np.sin(23 * x + 17 * y) * np.cos(19 * z - 11 * x))
    pos = (np.asarray(centre) + radius * (1 + bump)[..., None] * n).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(rings), np.arange(segments), indexing="ij")
    a = i * (segments + 1) + j
    b, c, d = a + segments + 1, a + segments + 2, a + 1
    top = np.stack([a, b, c], -1)[1:]        # (a, b, c) collapses at the bottom pole ...
    bottom = np.stack([a, c, d], -1)[:-1]    # ... (a, c, d) at the top one
    tri = np.concatenate([top.reshape(-1, 3), bottom.reshape(-1, 3)])
    p0, p1, p2 = pos[tri[:, 0]], pos[tri[:, 1]], pos[tri[:, 2]]
    inward = (np.cross(p1 - p0, p2 - p0) * (p0 - np.asarray(centre))).sum(-1) < 0
    tri[inward] = tri[inward][:, [0, 2, 1]]
    return pos.tolist(), tri.reshape(-1).tolist()


def _light(s, size, height, strength, colour=(1.0, 0.85, 0.7), centre=(0.0, 0.0)):
    """A square emitter (two triangles) facing down: a x b = (x) x (z) = -Y."""
    m = s.material("light", (0.0, 0.0, 0.0), emission=colour, strength=strength)
    h = size / 2
    s.quad([centre[0] - h, height, centre[1] - h], [size, 0, 0], [0, 0, size], m)


def _floor(s, size=6.0, col=(0.75, 0.75, 0.75)):
    h = size / 2
    s.quad([-h, 0, h], [size, 0, 0], [0, 0, -size], s.material("floor", col))


def cornell():
    s = Scene("cornell", "Cornell box, quad light, mirror sphere, a box; 8 bounces",
              bounces=(8,))
    white = s.material("white", (0.73, 0.73, 0.73))
    red = s.material("red", (0.65, 0.05, 0.05))
    green = s.material("green", (0.12, 0.45, 0.15))
    w = 1.0
    s.quad([-w, 0, w], [2 * w, 0, 0], [0, 0, -2 * w], white)          # floor, up
    s.quad([-w, 2 * w, -w], [2 * w, 0, 0], [0, 0, 2 * w], white)      # ceiling, down
    s.quad([-w, 0, -w], [2 * w, 0, 0], [0, 2 * w, 0], white)          # back, +Z
    s.quad([-w, 0, w], [0, 0, -2 * w], [0, 2 * w, 0], red)            # left, +X
    s.quad([w, 0, -w], [0, 0, 2 * w], [0, 2 * w, 0], green)           # right, -X
    light = s.material("light", (0.78, 0.78, 0.78), emission=(1.0, 0.85, 0.6), strength=12.0)
    s.quad([-0.3, 2 * w - 0.005, -0.3], [0.6, 0, 0], [0, 0, 0.6], light)
    s.sphere([-0.4, 0.4, -0.3], 0.4, s.material("mirror", (0.9, 0.9, 0.9), metallic=1.0,
                                                roughness=0.0))
    s.box([0.15, 0, 0.0], [0.7, 0.9, 0.55], white)
    s.set_camera([0, 1.0, 3.9], [0, 1.0, 0], yfov=0.7)
    return s


def penumbra():
    s = Scene("penumbra", "square light (two triangles) over a sphere occluder; direct light "
              "only", bounces=(1,))
    _floor(s)
    _light(s, 1.2, 2.2, 6.0, colour=(1.0, 1.0, 1.0))
    s.sphere([0.0, 0.9, 0.0], 0.35, s.material("occluder", (0.6, 0.5, 0.4)))
    s.set_camera([0, 3.0, 2.2], [0, 0.3, 0], yfov=0.75)
    return s


def dof():
    s = Scene("dof", "five spheres on a floor, thin lens (aperture 0.15, focus on the middle "
              "one), a uniform sky the only light", bounces=(4,))
    _floor(s, size=12.0, col=(0.6, 0.6, 0.6))
    cols = [(0.8, 0.2, 0.2), (0.9, 0.6, 0.1), (0.2, 0.7, 0.3), (0.2, 0.4, 0.9), (0.6, 0.2, 0.8)]
    for i, c in enumerate(cols):
        s.sphere([-1.0 + 0.5 * i, 0.35, 1.5 - 1.5 * i], 0.35, s.material("ball%d" % i, c))
    s.background = (0.8, 0.9, 1.0)
    # Camera at z = 4.5 looking at the middle ball (z = -1.5) along -Z: focus 6.0 on its plane.
    s.set_camera([0, 0.8, 4.5], [0, 0.35, -1.5], yfov=0.9, aperture=0.15, focus=6.0)
    return s


def checker():
    s = Scene("checker", "glass and mirror spheres on a checker floor, area light and "
              "background; 12 bounces", bounces=(12,))
    dark = s.material("dark", (0.1, 0.1, 0.12))
    light = s.material("light", (0.8, 0.8, 0.75))
    checker_floor(s, (-3.0, -3.0), 6.0, 12, dark, light)
    _light(s, 1.0, 2.8, 10.0)
    s.sphere([-0.6, 0.55, 0.0], 0.55, s.material("glass", (1.0, 1.0, 1.0), roughness=0.0,
                                                 transmission=1.0, ior=1.5))
    s.sphere([0.65, 0.5, -0.6], 0.5, s.material("mirror", (0.9, 0.85, 0.7), metallic=1.0,
                                                roughness=0.0))
    s.background = (0.25, 0.3, 0.4)
    s.set_camera([0, 1.4, 3.6], [0, 0.4, 0], yfov=0.75)
    return s


def motion():
    s = Scene("motion", "a sphere translating over the shutter past a still one, quad light; "
              "4 bounces", bounces=(4,))
    _floor(s)
    _light(s, 1.2, 2.5, 8.0)
    s.moving_sphere([-0.9, 0.35, 0.3], [-0.1, 0.35, 0.3], 0.35,
                    s.material("moving", (0.2, 0.4, 0.9)))
    s.sphere([0.6, 0.4, -0.8], 0.4, s.material("still", (0.8, 0.3, 0.1)))
    s.set_camera([0, 1.3, 3.5], [0, 0.4, 0], yfov=0.7, shutter=(0.0, 1.0))
    return s


def furnace():
    s = Scene("furnace", "white furnace: a diffuse sphere (albedo 0.8) in a uniform "
              "background of radiance 1", bounces=(8,))
    s.sphere([0.0, 0.0, 0.0], 1.0, s.material("grey", (0.8, 0.8, 0.8)))
    s.background = (1.0, 1.0, 1.0)
    s.set_camera([0, 0, 3.2], [0, 0, 0], yfov=0.75)
    return s


def whitted():
    s = Scene("whitted", "Whitted-style: a mirror and a glass sphere over a checker floor, "
              "a point light, a blue background; 8 bounces", bounces=(8,))
    red = s.material("red", (0.8, 0.15, 0.1))
    yellow = s.material("yellow", (0.85, 0.8, 0.2))
    checker_floor(s, (-4.0, -6.0), 8.0, 10, red, yellow)
    s.sphere([0.55, 1.0, -0.2], 0.55, s.material("glass", (1.0, 1.0, 1.0), roughness=0.0,
                                                 transmission=1.0, ior=1.5))
    s.sphere([-0.6, 0.75, -1.4], 0.6, s.material("mirror", (0.9, 0.9, 0.9), metallic=1.0,
                                                 roughness=0.0))
    s.point([1.5, 4.0, 2.5], 25.0)
    s.background = (0.3, 0.5, 0.9)
    s.set_camera([0, 1.3, 3.5], [0, 0.8, 0], yfov=0.75)
    return s


def displaced():
    s = Scene("displaced", "a displaced sphere of 330,624 triangles on a ground plane, quad "
              "light, dim sky; 4 bounces (traversal-bound)", bounces=(4,))
    _floor(s, size=10.0)
    _light(s, 1.5, 3.2, 8.0, centre=(0.8, 0.8))
    pos, idx = displaced_sphere([0.0, 1.0, 0.0], 0.9)
    s.mesh(pos, idx, None, s.material("bumpy", (0.7, 0.55, 0.4)))
    s.background = (0.05, 0.06, 0.08)
    s.set_camera([0, 1.6, 3.6], [0, 0.85, 0], yfov=0.75)
    return s


ALL = [cornell, penumbra, dof, checker, motion, furnace, whitted, displaced]
TRAVERSAL = "displaced"   # left out of the "first seven" mean


def scenes():
    return [f() for f in ALL]
