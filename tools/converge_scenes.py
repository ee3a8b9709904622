"""converge_scenes.py — small glTF scenes that each isolate one distribution effect, for
tools/converge: the error of each sampler on one kind of integrand (docs/conventions.md, "Measuring").

    edges   emissive polygons and a disc on black, pinhole, --max-bounces 0: only the pixel
            integral (2D, discontinuous at the edges: antialiasing)
    shadow  a floor under a square area light with a slab occluder, --max-bounces 1: pixel +
            light-position dimensions (soft shadows)
    dof     emissive shapes at three depths through a thin lens, --max-bounces 0: pixel + lens
    motion  emissive spheres moving over the shutter, --max-bounces 0: pixel + time (1D)
    glossy  emissive bars reflected in fuzzy metal, --max-bounces 1: pixel + the metal's
            perturbation (3 dimensions)

Each entry gives the scene's writer and the --max-bounces it is measured with.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gltf_builder import Gltf  # noqa: E402


def _polygon(g, name, centre, radius, sides, angle, material, z):
    """A filled regular polygon (a triangle fan) facing +Z at depth z."""
    cx, cy = centre
    pts = [[cx, cy, z]]
    for k in range(sides):
        a = angle + 2 * math.pi * k / sides
        pts.append([cx + radius * math.cos(a), cy + radius * math.sin(a), z])
    idx = []
    for k in range(sides):
        idx += [0, 1 + k, 1 + (k + 1) % sides]
    return g.node(name, g.mesh(name, pts, idx, material))


def edges(path):
    g = Gltf()
    white = g.material("white light", (0, 0, 0), emission=(1, 1, 1))
    orange = g.material("orange light", (0, 0, 0), emission=(1.0, 0.5, 0.1), strength=2.0)
    _polygon(g, "triangle", (-0.9, 0.5), 0.55, 3, 0.3, white, -3)
    _polygon(g, "pentagon", (0.8, 0.6), 0.5, 5, 0.1, orange, -3)
    _polygon(g, "thin wedge", (0.0, -0.6), 0.9, 3, 1.62, white, -3)
    g.sphere("disc", [-0.8, -0.7, -3.5], 0.35, orange)
    g.camera("camera", [0, 0, 0], [0, 0, -1], yfov=0.75, aspect=1.0)
    g.write(path)


def shadow(path):
    g = Gltf()
    floor = g.material("floor", (0.6, 0.6, 0.6))
    light = g.material("light", (0, 0, 0), emission=(1, 1, 1), strength=8.0)
    slab = g.material("slab", (0.3, 0.3, 0.3))
    g.node("floor", g.quad("floor", [-4, 0, 4], [8, 0, 0], [0, 0, -8], floor))
    g.node("light", g.quad("light", [-1.6, 2.5, -1.6], [1, 0, 0], [0, 0, 1], light))
    g.node("slab", g.box("slab", [-0.35, 0.6, -0.35], [0.35, 0.7, 0.35], slab))
    g.camera("camera", [0.5, 4.0, 2.8], [0.4, 0, 0.2], yfov=0.7, aspect=1.0)
    g.write(path)


def dof(path):
    g = Gltf()
    a = g.material("near", (0, 0, 0), emission=(1, 0.6, 0.2), strength=1.5)
    b = g.material("focus", (0, 0, 0), emission=(1, 1, 1))
    c = g.material("far", (0, 0, 0), emission=(0.3, 0.6, 1), strength=1.5)
    _polygon(g, "near square", (-0.35, 0.15), 0.25, 4, 0.4, a, -1.5)
    _polygon(g, "focus triangle", (0.3, 0.2), 0.45, 3, 0.2, b, -3.0)
    _polygon(g, "far hexagon", (0.0, -0.9), 1.2, 6, 0.0, c, -6.0)
    g.camera("camera", [0, 0, 0], [0, 0, -1], yfov=0.6, aspect=1.0, aperture=0.08, focus=3.0)
    g.write(path)


def motion(path):
    g = Gltf()
    a = g.material("fast", (0, 0, 0), emission=(1, 1, 1))
    b = g.material("slow", (0, 0, 0), emission=(1, 0.4, 0.1), strength=1.5)
    fast = g.sphere("fast ball", [-0.8, 0.35, -3], 0.3, a)
    g.animate_translation(fast, [0.0, 1.0], [[-0.8, 0.35, -3], [0.8, 0.35, -3]])
    slow = g.sphere("slow ball", [0.0, -0.45, -3], 0.35, b)
    g.animate_translation(slow, [0.0, 1.0], [[-0.15, -0.45, -3], [0.2, -0.55, -3]])
    g.camera("camera", [0, 0, 0], [0, 0, -1], yfov=0.7, aspect=1.0, shutter=(0.0, 1.0))
    g.write(path)


def glossy(path):
    g = Gltf()
    metal = g.material("fuzzy metal", (0.9, 0.9, 0.9), metallic=1.0, roughness=0.2)
    light = g.material("bar", (0, 0, 0), emission=(1, 1, 1), strength=3.0, double_sided=True)
    g.node("mirror floor", g.quad("mirror floor", [-4, 0, 4], [8, 0, 0], [0, 0, -8], metal))
    for k, x in enumerate((-1.0, -0.2, 0.6)):
        g.node("bar %d" % k, g.quad("bar %d" % k, [x, 0.3, -2.5], [0.25, 0, 0],
                                    [0, 1.2, 0], light))
    g.camera("camera", [0, 1.0, 2.0], [0, 0.2, -2.0], yfov=0.7, aspect=1.0)
    g.write(path)


SCENES = {"edges": (edges, 0), "shadow": (shadow, 1), "dof": (dof, 0), "motion": (motion, 0),
          "glossy": (glossy, 1)}


def write(name, directory):
    """Writes effect scene `name` into directory; returns (path, max_bounces)."""
    writer, bounces = SCENES[name]
    os.makedirs(directory, exist_ok=True)
    path = os.path.join(directory, name + ".gltf")
    writer(path)
    return path, bounces
