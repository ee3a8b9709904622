#!/usr/bin/env python3
"""make_scenes.py — writes the scenes drt ships (scenes/*.gltf). Run from the repository root:
python3 tools/make_scenes.py. The outputs are committed; this script says how they were made.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gltf_builder import Gltf  # noqa: E402


def default_scene(path):
    """A Cornell-style room showing every effect: soft shadows from an area light, depth of
    field, fuzzy metal, glass, colour bleeding and a moving sphere (motion blur)."""
    g = Gltf()
    white = g.material("white", (0.73, 0.73, 0.73))
    red = g.material("red", (0.65, 0.05, 0.05))
    green = g.material("green", (0.12, 0.45, 0.15))
    light = g.material("light", (0.78, 0.78, 0.78), emission=(1.0, 0.85, 0.6), strength=6.0)
    metal = g.material("fuzzy gold", (0.95, 0.7, 0.35), metallic=1.0, roughness=0.25)
    glass = g.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5)
    blue = g.material("blue", (0.2, 0.3, 0.75))
    s = 2.0  # half the room's width
    g.node("floor", g.quad("floor", [-s, 0, 3 * s], [2 * s, 0, 0], [0, 0, -4 * s], white))
    g.node("ceiling", g.quad("ceiling", [-s, 2 * s, -s], [2 * s, 0, 0], [0, 0, 2 * s], white))
    g.node("back", g.quad("back", [-s, 0, -s], [2 * s, 0, 0], [0, 2 * s, 0], white))
    g.node("left", g.quad("left", [-s, 0, s], [0, 0, -2 * s], [0, 2 * s, 0], red))
    g.node("right", g.quad("right", [s, 0, -s], [0, 0, 2 * s], [0, 2 * s, 0], green))
    # The light faces down: its counter-clockwise front is along a x b = -Y.
    g.node("light", g.quad("light", [-0.8, 2 * s - 0.01, -0.8], [1.6, 0, 0], [0, 0, 1.6], light))
    g.sphere("glass ball", [-0.9, 0.6, 0.4], 0.6, glass)
    g.sphere("gold ball", [0.85, 0.7, -0.6], 0.7, metal)
    g.node("block", g.box("block", [-1.6, 0, -1.6], [-0.6, 1.4, -0.8], white))
    mover = g.sphere("moving ball", [0.9, 0.35, 1.0], 0.35, blue)
    g.animate_translation(mover, [0.0, 1.0], [[0.6, 0.35, 1.0], [1.2, 0.35, 1.0]])
    g.camera("camera", [0.0, 2.0, 7.5], [0.0, 1.3, 0.0], yfov=0.62, aspect=1.0,
             aperture=0.06, focus=7.0, shutter=(0.0, 1.0))
    g.write(path)


if __name__ == "__main__":
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    default_scene(os.path.join(root, "scenes", "default.gltf"))
