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


def stage(g, light_strength=5.0, light_size=1.6):
    """Floor, back wall and a square area light: the set of the per-effect scenes."""
    white = g.material("white", (0.75, 0.75, 0.75))
    light = g.material("light", (0.0, 0.0, 0.0), emission=(1.0, 0.9, 0.75), strength=light_strength)
    g.node("floor", g.quad("floor", [-4, 0, 4], [8, 0, 0], [0, 0, -8], white))
    g.node("back", g.quad("back", [-4, 0, -2], [8, 0, 0], [0, 4, 0], white))
    h = light_size / 2
    g.node("light", g.quad("light", [-h, 3.0, -h], [2 * h, 0, 0], [0, 0, 2 * h], light))
    return white


def effect_scenes(root):
    """One small scene per distribution effect (README figures)."""
    # Soft shadows: a sphere and a box under a large area light; penumbrae on the floor.
    g = Gltf()
    stage(g, light_strength=6.0, light_size=1.5)
    red = g.material("red", (0.7, 0.15, 0.1))
    g.sphere("ball", [-0.7, 0.6, 0.3], 0.6, red)
    g.node("box", g.box("box", [0.4, 0, -0.6], [1.2, 1.2, 0.2], red))
    g.camera("camera", [0, 2.2, 5.0], [0, 0.5, 0], yfov=0.6, aspect=1.0)
    g.write(os.path.join(root, "soft_shadows.gltf"))

    # Depth of field: a row of spheres receding from the camera, focused on the middle one.
    g = Gltf()
    stage(g)
    colours = [(0.8, 0.2, 0.2), (0.9, 0.6, 0.1), (0.2, 0.7, 0.3), (0.2, 0.4, 0.9), (0.6, 0.2, 0.8)]
    for i, c in enumerate(colours):
        m = g.material("ball %d" % i, c)
        g.sphere("ball %d" % i, [-0.7 + 0.35 * i, 0.3, 1.6 - 0.9 * i], 0.3, m)
    # Focused on the middle ball, 4.5 from the camera along the view axis.
    g.camera("camera", [0, 0.9, 4.75], [0, 0.3, 0.0], yfov=0.55, aspect=1.0, aperture=0.12,
             focus=4.5)
    g.write(os.path.join(root, "depth_of_field.gltf"))

    # Orthographic: the same row of spheres seen along parallel rays, every ball the same size
    # at every depth; and through a telecentric lens (the orthographic camera's thin lens),
    # focused on the middle ball (5.42 along the view axis), the nearer and farther ones blurred
    # but not shrunk.
    for name, lens in (("orthographic", {}), ("telecentric", {"aperture": 0.12, "focus": 5.42})):
        g = Gltf()
        stage(g)
        for i, c in enumerate(colours):
            m = g.material("ball %d" % i, c)
            g.sphere("ball %d" % i, [-0.7 + 0.35 * i, 0.3, 1.6 - 0.9 * i], 0.3, m)
        g.camera("camera", [0, 2.5, 4.75], [0, 0.0, -1.0], aspect=1.0, ymag=1.2, **lens)
        g.write(os.path.join(root, name + ".gltf"))

    # Fuzzy reflection: three metal spheres of roughness 0, 0.15 and 0.4.
    g = Gltf()
    stage(g)
    blue = g.material("blue", (0.2, 0.3, 0.8))
    red = g.material("red", (0.8, 0.15, 0.1))
    g.sphere("blue ball", [-0.65, 0.3, -0.9], 0.3, blue)
    g.sphere("red ball", [0.65, 0.3, -0.9], 0.3, red)
    for i, r in enumerate([0.0, 0.15, 0.4]):
        m = g.material("metal %g" % r, (0.9, 0.9, 0.9), metallic=1.0, roughness=r)
        g.sphere("metal %g" % r, [-1.3 + 1.3 * i, 0.55, 0], 0.55, m)
    g.camera("camera", [0, 1.4, 4.5], [0, 0.5, 0], yfov=0.6, aspect=1.0)
    g.write(os.path.join(root, "fuzzy_metal.gltf"))

    # Glass: a smooth and a rough glass sphere in front of a coloured box.
    g = Gltf()
    stage(g)
    orange = g.material("orange", (0.9, 0.45, 0.1))
    g.node("box", g.box("box", [-0.4, 0, -1.2], [0.4, 1.6, -0.6], orange))
    clear = g.material("glass", (1, 1, 1), roughness=0.0, transmission=1.0, ior=1.5)
    frosted = g.material("frosted glass", (0.9, 1.0, 0.95), roughness=0.2, transmission=1.0,
                         ior=1.5)
    g.sphere("clear", [-0.8, 0.6, 0.4], 0.6, clear)
    g.sphere("frosted", [0.8, 0.6, 0.4], 0.6, frosted)
    g.camera("camera", [0, 1.2, 4.5], [0, 0.6, 0], yfov=0.6, aspect=1.0)
    g.write(os.path.join(root, "glass.gltf"))

    # Motion blur: a sphere sliding and a box turning while the shutter is open.
    g = Gltf()
    white = stage(g)
    blue = g.material("blue", (0.2, 0.35, 0.85))
    ball = g.sphere("ball", [-1.2, 0.4, 0.5], 0.4, blue)
    g.animate_translation(ball, [0.0, 1.0], [[-1.4, 0.4, 0.5], [-0.6, 0.4, 0.5]])
    box = g.node("box", g.box("box", [-0.35, -0.35, -0.35], [0.35, 0.35, 0.35], white),
                 translation=[1.2, 0.35, -0.3])
    g.animate_rotation(box, [0.0, 0.5, 1.0], [[0, 0, 0, 1], [0, 0.3826834, 0, 0.9238795],
                                               [0, 0.7071068, 0, 0.7071068]])
    g.node("still", g.box("still", [-0.3, 0, -1.2], [0.3, 0.6, -0.6], white))
    g.camera("camera", [0, 1.4, 4.5], [0, 0.4, 0], yfov=0.6, aspect=1.0, shutter=(0.0, 1.0))
    g.write(os.path.join(root, "motion_blur.gltf"))


def icosphere(levels):
    """Unit icosphere: vertices and counter-clockwise outward triangles, 20 * 4^levels."""
    t = (1.0 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [tuple(c / (1 + t * t) ** 0.5 for c in p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid = {}

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = [(v[a][i] + v[b][i]) / 2 for i in range(3)]
                n = sum(c * c for c in p) ** 0.5
                v.append(tuple(c / n for c in p))
                mid[key] = len(v) - 1
            return mid[key]
        nf = []
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return v, f


def bench_scene(path, grid, levels):
    """A grid x grid array of bumpy icospheres on a floor under an area light: the BVH and
    traversal benchmark (grid^2 * 20 * 4^levels triangles)."""
    import math
    g = Gltf()
    white = g.material("white", (0.7, 0.7, 0.7))
    light = g.material("light", emission=(1, 1, 1), strength=8.0)
    v, f = icosphere(levels)
    # Deterministic bumps so the surface is not a perfect sphere (uneven triangle sizes).
    bumpy = [tuple(c * (1 + 0.08 * math.sin(7 * p[0]) * math.cos(9 * p[1] + 3 * p[2]))
                   for c in p) for p in v]
    mesh = g.mesh("blob", bumpy, [i for tri in f for i in tri], white)
    for i in range(grid):
        for j in range(grid):
            g.node("blob %d %d" % (i, j), mesh,
                   translation=[(i - (grid - 1) / 2) * 2.2, 1.0, -(j * 2.2)],
                   scale=[0.9 + 0.1 * ((i * 7 + j * 3) % 3)] * 3)
    s = 2.2 * grid
    g.node("floor", g.quad("floor", [-s, 0, s], [2 * s, 0, 0], [0, 0, -3 * s], white))
    g.node("light", g.quad("light", [-2, 8, -4], [4, 0, 0], [0, 0, 4], light))
    g.camera("camera", [0, 4.0, 3.0 + grid * 0.8], [0, 0.8, -grid * 1.1], yfov=0.9, aspect=1.0)
    g.write(path)


if __name__ == "__main__":
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if len(sys.argv) > 2 and sys.argv[1] == "--bench":
        # Benchmark scenes are generated, not committed: 128k, 1.0M and 9.9M triangles.
        os.makedirs(sys.argv[2], exist_ok=True)
        bench_scene(os.path.join(sys.argv[2], "bench_100k.gltf"), 5, 4)  # 25 x 5120 = 128k
        bench_scene(os.path.join(sys.argv[2], "bench_1m.gltf"), 7, 5)    # 49 x 20480 = 1.0M
        bench_scene(os.path.join(sys.argv[2], "bench_10m.gltf"), 22, 5)  # 484 x 20480 = 9.9M
    else:
        default_scene(os.path.join(root, "scenes", "default.gltf"))
        effect_scenes(os.path.join(root, "scenes"))
