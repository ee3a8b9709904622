"""crosscheck_scenes.py — the small scenes tools/crosscheck renders with drt and with Mitsuba 3.

Each scene is written ONCE as a neutral description (class Scene below: materials, quads, boxes,
spheres, punctual lights, a camera, a background) and converted twice: to glTF with
gltf_builder.py (what drt reads) and to a Mitsuba 3 scene dict (to_mitsuba). Nothing here parses
arbitrary glTF; the two renderers see the same numbers.

Conventions of the conversion (docs/conventions.md on drt's side, Mitsuba 3's plugin docs on the other):
- diffuse (metallic 0) -> `twosided` `diffuse` (drt surfaces scatter on both sides);
- perfect mirror (metallic 1, roughness 0) -> `twosided` `conductor` material "none",
  specular_reflectance = albedo; metallic m in (0,1) -> `twosided` `blendbsdf` weight m;
- glass (transmission 1, roughness 0) -> `dielectric` int_ior = ior, ext_ior 1, transmittance =
  albedo (one-sided: the front / outward normal is outside); transmission t in (0,1) ->
  `blendbsdf` weight t over the rest (diagnostic scenes only: Mitsuba's blend of a smooth and
  a delta BSDF under-weights the delta reflection, see docs/crosscheck.md);
- emission x strength -> an `area` emitter on the shape (radiance); triangle meshes are written
  as OBJ files without normals and loaded with face_normals, so Mitsuba's face normal is
  cross(p1 - p0, p2 - p0), the counter-clockwise front drt emits from;
- point light intensity (W/sr) -> `point` intensity; directional irradiance -> `directional`
  irradiance; spot -> `spot` intensity, cutoff_angle = outer, beam_width = inner (Mitsuba's
  falloff between them is linear in angle, KHR_lights_punctual's is a squared linear ramp in
  cos; they agree inside the inner cone only);
- camera: yfov -> `perspective` / `thinlens` fov (degrees) with fov_axis "y", to_world =
  look_at(eye, target, +Y); apertureRadius/focusDistance -> aperture_radius/focus_distance;
  orthographic ymag -> `orthographic`, whose view is x in [-1, 1] and y in [-1 / aspect,
  1 / aspect] of camera space, with to_world = look_at(...) x scale(s, s, 1), s = ymag x
  aspect (so 2 ymag high, as drt's); Mitsuba starts its rays at near_clip 0.01 beyond drt's
  view plane. Mitsuba 3 has no telecentric lens (Mitsuba 0.6 had): drt's orthographic thin
  lens is tested against its analytic blur alone (tests/images/test_effects.cpp);
- background rgb -> `constant` emitter;
- environment map (env: a function of the unit direction, sampled into a W x H
  latitude-longitude EXR per renderer, at the directions where each puts its pixel centres:
  Mitsuba's rows run pole to pole, drt's are centred in their bands, see env_pixels) -> drt
  `--env FILE --env-rotate DEG`, Mitsuba `envmap` with to_world = rotate(+Y, DEG) (drt's
  centre column looks down -Z, Mitsuba's first: docs/conventions.md, "Background"; drt's lookups are nearest,
  Mitsuba's bilinear, so the sky is smooth);
- a moving sphere (moving_sphere: centre linear from c0 at t = 0 to c1 at t = 1, glTF
  translation keys, camera shutter in extras) has no Mitsuba 3 equivalent (no animated
  shapes): to_mitsuba(time=t) places it at time t, and a caller averages renders over t;
- film `hdrfilm` rgb, `box` reconstruction filter; integrator `path`, max_depth = B + 1,
  hide_emitters false.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gltf_builder import Gltf, look_at  # noqa: E402


class Scene:
    def __init__(self, name, what, width=64, height=64, bounces=(8,)):
        self.name = name
        self.what = what
        self.width = width
        self.height = height
        self.bounces = list(bounces)
        self.materials = []   # dicts
        self.shapes = []      # ("quad", corner, a, b, mat) | ("box", lo, hi, mat) | ("sphere", c, r, mat)
        self.lights = []      # dicts
        self.camera = None
        self.background = None
        self.env = None       # dict(fn=radiance of a local unit direction, width, height, rotate)
        self.motion = {}      # shape index -> the centre at t = 1 (moving_sphere)
        self.expect_mismatch = None  # a reason: the scene is informational (a known difference)
        self.expect_mismatch_at = {}  # bounces -> a reason, for one row of the scene alone

    def known_difference(self, bounces):
        return self.expect_mismatch_at.get(bounces, self.expect_mismatch)

    # ---- description -------------------------------------------------------------------
    def material(self, name, base=(0.8, 0.8, 0.8), metallic=0.0, roughness=1.0, emission=None,
                 strength=1.0, transmission=0.0, ior=None, texture=None):
        """texture: rows (row 0 at the top) of 8-bit sRGB (r, g, b) texels, the base colour
        (times `base`), sampled nearest and clamped; only on quads, whose UVs put it upright."""
        self.materials.append(dict(name=name, base=tuple(base), metallic=metallic,
                                   roughness=roughness, emission=emission, strength=strength,
                                   transmission=transmission, ior=ior, texture=texture))
        return len(self.materials) - 1

    def texture_file(self, mat, directory):
        return os.path.join(directory, "%s_tex%d.png" % (self.name, mat))

    def quad(self, corner, a, b, mat):
        self.shapes.append(("quad", corner, a, b, mat))

    def box(self, lo, hi, mat):
        self.shapes.append(("box", lo, hi, mat))

    def sphere(self, centre, radius, mat):
        self.shapes.append(("sphere", centre, radius, mat))

    def moving_sphere(self, centre0, centre1, radius, mat):
        """A sphere whose centre goes linearly from centre0 (t = 0) to centre1 (t = 1)."""
        self.motion[len(self.shapes)] = list(centre1)
        self.sphere(centre0, radius, mat)

    def mesh(self, positions, indices, normals, mat):
        """Triangles (counter-clockwise front) with per-vertex shading normals."""
        self.shapes.append(("mesh", positions, indices, normals, mat))

    def point(self, position, intensity, color=(1, 1, 1)):
        self.lights.append(dict(kind="point", position=position, intensity=intensity,
                                color=color))

    def directional(self, position, target, intensity, color=(1, 1, 1)):
        self.lights.append(dict(kind="directional", position=position, target=target,
                                intensity=intensity, color=color))

    def spot(self, position, target, intensity, inner, outer, color=(1, 1, 1)):
        self.lights.append(dict(kind="spot", position=position, target=target,
                                intensity=intensity, inner=inner, outer=outer, color=color))

    def set_camera(self, eye, target, yfov=0.7, aperture=0.0, focus=None, shutter=None,
                   ymag=None):
        """ymag: an orthographic camera, the view 2 ymag high (yfov unused)."""
        self.camera = dict(eye=eye, target=target, yfov=yfov, aperture=aperture, focus=focus,
                           shutter=shutter, ymag=ymag)

    # ---- glTF (drt) ----------------------------------------------------------------------
    def write_gltf(self, path):
        g = Gltf()
        mats = []
        for k, m in enumerate(self.materials):
            tex = None
            if m.get("texture"):
                png = self.texture_file(k, os.path.dirname(path))
                write_png8(png, m["texture"])
                tex = os.path.basename(png)
            mats.append(g.material(m["name"], m["base"], metallic=m["metallic"],
                                   roughness=m["roughness"], emission=m["emission"],
                                   strength=m["strength"], transmission=m["transmission"],
                                   ior=m["ior"], base_texture=tex))
        for i, s in enumerate(self.shapes):
            nm = "%s%d" % (s[0], i)
            if s[0] == "quad":
                g.node(nm, g.quad(nm, list(s[1]), list(s[2]), list(s[3]), mats[s[4]],
                                  uvs=bool(self.materials[s[4]].get("texture"))))
            elif s[0] == "box":
                g.node(nm, g.box(nm, list(s[1]), list(s[2]), mats[s[3]]))
            elif s[0] == "mesh":
                g.node(nm, g.mesh(nm, s[1], s[2], mats[s[4]], normals=s[3]))
            else:
                node = g.sphere(nm, list(s[1]), s[2], mats[s[3]])
                if i in self.motion:
                    g.animate_translation(node, [0.0, 1.0], [list(s[1]), self.motion[i]])
        for i, l in enumerate(self.lights):
            nm = "%s%d" % (l["kind"], i)
            rot = None
            if "target" in l:
                rot = look_at(l["position"], l["target"], _up_for(l["position"], l["target"]))
            g.punctual(nm, l["kind"], position=l["position"], rotation=rot, color=l["color"],
                       intensity=l["intensity"], inner=l.get("inner"), outer=l.get("outer"))
        c = self.camera
        g.camera("camera", list(c["eye"]), list(c["target"]), yfov=c["yfov"],
                 aspect=self.width / self.height, aperture=c["aperture"], focus=c["focus"],
                 shutter=c.get("shutter"), ymag=c.get("ymag"))
        if self.background is not None:
            g.background(self.background)
        g.write(path)

    # ---- the environment map (each renderer its own file of the same sky) ----------------
    def env_pixels(self, renderer="drt"):
        """The map as rows of (r, g, b), row 0 at the top, each pixel the radiance at the
        direction where `renderer` puts the pixel's centre. phi = 2 pi (i + 0.5) / W: drt's
        d = (-sin theta sin phi, cos theta, sin theta cos phi) (DESIGN.md: the centre column
        looks down -Z, u = 3/4 towards +X), Mitsuba's envmap d = (sin theta sin phi, cos theta,
        -sin theta cos phi) (u = 0 down -Z, half a turn from drt's). theta = pi (j + 0.5) / H
        from +Y for drt (and pbrt), but pi j / (H - 1) for Mitsuba's, whose rows run from pole
        to pole (measured: its eval at v returns row v (H - 1)). So each renderer sees the same
        sky function."""
        e = self.env
        rows = []
        for j in range(e["height"]):
            theta = (math.pi * (j + 0.5) / e["height"] if renderer == "drt"
                     else math.pi * j / (e["height"] - 1))
            row = []
            for i in range(e["width"]):
                phi = 2.0 * math.pi * (i + 0.5) / e["width"]
                flip = -1.0 if renderer == "drt" else 1.0
                d = (flip * math.sin(theta) * math.sin(phi), math.cos(theta),
                     -flip * math.sin(theta) * math.cos(phi))
                row.append(tuple(e["fn"](d)))
            rows.append(row)
        return rows

    def env_path(self, directory, renderer="drt"):
        return os.path.join(directory, "%s_env_%s.exr" % (self.name, renderer))

    def drt_args(self, directory):
        """drt's command-line options for what the glTF cannot say (the environment map)."""
        if self.env is None:
            return []
        return ["--env", self.env_path(directory), "--env-rotate", str(self.env["rotate"])]

    # ---- Mitsuba 3 -----------------------------------------------------------------------
    def to_mitsuba(self, mi, spp, max_bounces, mesh_dir, seed=0, time=0.0):
        """The Mitsuba scene dict; moving spheres are placed where they are at `time`."""
        T = mi.ScalarTransform4f
        os.makedirs(mesh_dir, exist_ok=True)

        def rgb(v):
            return {"type": "rgb", "value": [float(x) for x in v]}

        def bsdf(m):
            glass = None
            if m["transmission"] > 0.0:  # the front (outward normal) side is outside
                if m["roughness"] != 0.0:
                    raise ValueError("only smooth glass converts")
                glass = {"type": "dielectric", "int_ior": float(m["ior"] or 1.5),
                         "ext_ior": 1.0, "specular_transmittance": rgb(m["base"])}
            diffuse = {"type": "diffuse", "reflectance": rgb(m["base"])}
            if m.get("texture"):
                if tuple(m["base"]) != (1.0, 1.0, 1.0) or m["metallic"] or m["transmission"]:
                    raise ValueError("a texture converts on a white diffuse material only")
                k = self.materials.index(m)
                png = self.texture_file(k, mesh_dir)
                write_png8(png, m["texture"])
                # 8-bit PNG: Mitsuba decodes sRGB to linear as glTF says (raw false).
                diffuse["reflectance"] = {"type": "bitmap", "filename": png,
                                          "filter_type": "nearest", "wrap_mode": "clamp"}
            mirror = {"type": "conductor", "material": "none",
                      "specular_reflectance": rgb(m["base"])}
            if m["metallic"] > 0.0 and m["roughness"] != 0.0:
                raise ValueError("fuzzy metal has no Mitsuba equivalent here")
            if m["metallic"] == 0.0:
                inner = diffuse
            elif m["metallic"] == 1.0:
                inner = mirror
            else:
                inner = {"type": "blendbsdf", "weight": float(m["metallic"]),
                         "bsdf_0": diffuse, "bsdf_1": mirror}
            rest = {"type": "twosided", "bsdf": inner}
            if glass is None:
                return rest
            if m["transmission"] >= 1.0:
                return glass
            # drt: the glass lobe with probability t, else the metallic/diffuse one.
            return {"type": "blendbsdf", "weight": float(m["transmission"]), "bsdf_0": rest,
                    "bsdf_1": glass}

        def attach(shape, mi_index):
            m = self.materials[mi_index]
            shape["bsdf"] = bsdf(m)
            if m["emission"] is not None:
                shape["emitter"] = {"type": "area",
                                    "radiance": rgb([e * m["strength"] for e in m["emission"]])}
            return shape

        def obj(nm, positions, faces, normals=None, uvs=None):
            path = os.path.join(mesh_dir, "%s_%s.obj" % (self.name, nm))
            with open(path, "w") as f:
                for p in positions:
                    f.write("v %.9g %.9g %.9g\n" % tuple(p))
                for n in normals or []:
                    f.write("vn %.9g %.9g %.9g\n" % tuple(n))
                for t in uvs or []:
                    f.write("vt %.9g %.9g\n" % tuple(t))
                for a, b, c in faces:
                    if uvs:
                        f.write("f %d/%d %d/%d %d/%d\n" % (a + 1, a + 1, b + 1, b + 1,
                                                         c + 1, c + 1))
                    elif normals:
                        f.write("f %d//%d %d//%d %d//%d\n" % (a + 1, a + 1, b + 1, b + 1,
                                                               c + 1, c + 1))
                    else:
                        f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))
            return {"type": "obj", "filename": path, "face_normals": not normals}

        d = {"type": "scene"}
        for i, s in enumerate(self.shapes):
            nm = "%s%d" % (s[0], i)
            if s[0] == "quad":
                c, a, b = s[1], s[2], s[3]
                p = [c, _add(c, a), _add(_add(c, a), b), _add(c, b)]
                # OBJ's vt has v up (Mitsuba flips it to its image rows): (s, t), the same
                # texels as glTF's (s, 1 - t).
                uv = ([[0, 0], [1, 0], [1, 1], [0, 1]]
                      if self.materials[s[4]].get("texture") else None)
                d[nm] = attach(obj(nm, p, [(0, 1, 2), (0, 2, 3)], uvs=uv), s[4])
            elif s[0] == "box":
                (x0, y0, z0), (x1, y1, z1) = s[1], s[2]
                p = [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                     [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]]
                faces = []
                for a, b, c, e in [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (3, 7, 6, 2),
                                   (0, 4, 7, 3), (1, 2, 6, 5)]:   # = gltf_builder.box
                    faces += [(a, b, c), (a, c, e)]
                d[nm] = attach(obj(nm, p, faces), s[3])
            elif s[0] == "mesh":
                idx = s[2]
                faces = [(idx[k], idx[k + 1], idx[k + 2]) for k in range(0, len(idx), 3)]
                d[nm] = attach(obj(nm, s[1], faces, s[3]), s[4])
            else:
                centre = s[1]
                if i in self.motion:
                    centre = [s[1][k] + time * (self.motion[i][k] - s[1][k]) for k in range(3)]
                d[nm] = attach({"type": "sphere", "center": [float(x) for x in centre],
                                "radius": float(s[2])}, s[3])
        for i, l in enumerate(self.lights):
            nm = "%s%d" % (l["kind"], i)
            col = [l["intensity"] * c for c in l["color"]]
            if l["kind"] == "point":
                d[nm] = {"type": "point", "position": [float(x) for x in l["position"]],
                         "intensity": rgb(col)}
            elif l["kind"] == "directional":
                dirn = _sub(l["target"], l["position"])
                d[nm] = {"type": "directional", "direction": dirn, "irradiance": rgb(col)}
            else:
                d[nm] = {"type": "spot", "intensity": rgb(col),
                         "cutoff_angle": math.degrees(l["outer"]),
                         "beam_width": math.degrees(l["inner"]),
                         "to_world": T().look_at(origin=l["position"], target=l["target"],
                                                 up=_up_for(l["position"], l["target"]))}
        if self.background is not None:
            d["background"] = {"type": "constant", "radiance": rgb(self.background)}
        if self.env is not None:
            d["environment"] = {"type": "envmap", "filename": self.env_path(mesh_dir, "mitsuba"),
                                "to_world": mi.ScalarTransform4f().rotate([0, 1, 0],
                                                                          self.env["rotate"])}
        c = self.camera
        look = T().look_at(origin=c["eye"], target=c["target"], up=[0, 1, 0])
        lens = c["aperture"] > 0.0
        if c.get("ymag"):
            assert not lens, "Mitsuba 3 has no telecentric lens"
            s = c["ymag"] * self.width / self.height
            sensor = {"type": "orthographic", "to_world": look @ T().scale([s, s, 1.0])}
        else:
            sensor = {"type": "thinlens" if lens else "perspective",
                      "fov": math.degrees(c["yfov"]), "fov_axis": "y", "to_world": look}
        sensor["sampler"] = {"type": "multijitter", "sample_count": spp, "seed": seed}
        sensor["film"] = {"type": "hdrfilm", "width": self.width, "height": self.height,
                          "pixel_format": "rgb", "rfilter": {"type": "box"}}
        if lens:
            sensor["aperture_radius"] = float(c["aperture"])
            sensor["focus_distance"] = float(c["focus"])
        d["sensor"] = sensor
        d["integrator"] = {"type": "path", "max_depth": max_bounces + 1, "hide_emitters": False}
        return d


def write_png8(path, rows):
    """An 8-bit RGB PNG (zlib, no filter) of rows of (r, g, b), row 0 at the top."""
    import struct
    import zlib
    h, w = len(rows), len(rows[0])
    raw = b"".join(b"\x00" + bytes(c for px in row for c in px) for row in rows)

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def _add(a, b):
    return [a[i] + b[i] for i in range(3)]


def _sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def _up_for(p, t):
    """An up vector not parallel to the direction p -> t (for lights looking straight down)."""
    d = _sub(t, p)
    n = math.sqrt(sum(x * x for x in d))
    return [0.0, 0.0, -1.0] if abs(d[1]) > 0.99 * n else [0.0, 1.0, 0.0]


# ---- the scenes ------------------------------------------------------------------------------

def _floor_and_light(s, light_strength=8.0, size=1.0, height=2.5, floor_col=(0.75, 0.75, 0.75)):
    white = s.material("white", floor_col)
    # The light's emitting side faces down: a x b = (x) x (z) = -Y.
    light = s.material("light", (0.0, 0.0, 0.0), emission=(1.0, 0.85, 0.7),
                       strength=light_strength)
    s.quad([-3, 0, 3], [6, 0, 0], [0, 0, -6], white)
    h = size / 2
    s.quad([-h, height, -h], [2 * h, 0, 0], [0, 0, 2 * h], light)
    return white


def orientation():
    s = Scene("orientation", "row 0 is the top, column 0 the left: an emitter top-left, a "
              "red block bottom-right", bounces=(1,))
    _floor_and_light(s)
    red = s.material("red", (0.8, 0.1, 0.1))
    s.box([0.5, 0, 0.3], [1.1, 0.4, 0.9], red)
    glow = s.material("glow", (0, 0, 0), emission=(0.2, 0.6, 1.0), strength=2.0)
    # Facing the camera (+Z): a x b = x x y = +Z.
    s.quad([-1.6, 1.4, -0.5], [0.6, 0, 0], [0, 0.6, 0], glow)
    s.set_camera([0, 1.2, 4.0], [0, 0.7, 0], yfov=0.75)
    return s


def area_light():
    s = Scene("area_light", "diffuse floor and wall, a block, a square emissive quad: soft "
              "shadows (B=1) and interreflection (B=8)", bounces=(1, 8))
    white = _floor_and_light(s, light_strength=10.0, size=1.2)
    s.quad([-3, 0, -1.5], [6, 0, 0], [0, 3, 0], white)   # back wall facing +Z
    grey = s.material("grey", (0.6, 0.6, 0.5))
    s.box([-0.4, 0, -0.4], [0.4, 0.8, 0.4], grey)
    s.set_camera([0.5, 2.0, 4.0], [0, 0.4, 0], yfov=0.8)
    return s


def cornell():
    s = Scene("cornell", "Cornell-style box, red left / green right walls, ceiling light, two "
              "blocks: colour bleeding", bounces=(8,))
    white = s.material("white", (0.73, 0.73, 0.73))
    red = s.material("red", (0.65, 0.05, 0.05))
    green = s.material("green", (0.12, 0.45, 0.15))
    light = s.material("light", (0.78, 0.78, 0.78), emission=(1.0, 0.85, 0.6), strength=12.0)
    w = 1.0
    s.quad([-w, 0, w], [2 * w, 0, 0], [0, 0, -2 * w], white)          # floor, up
    s.quad([-w, 2 * w, -w], [2 * w, 0, 0], [0, 0, 2 * w], white)      # ceiling, down
    s.quad([-w, 0, -w], [2 * w, 0, 0], [0, 2 * w, 0], white)          # back, +Z
    s.quad([-w, 0, w], [0, 0, -2 * w], [0, 2 * w, 0], red)            # left, +X
    s.quad([w, 0, -w], [0, 0, 2 * w], [0, 2 * w, 0], green)           # right, -X
    s.quad([-0.3, 2 * w - 0.005, -0.3], [0.6, 0, 0], [0, 0, 0.6], light)
    s.box([-0.65, 0, -0.6], [-0.05, 1.2, 0.0], white)
    s.box([0.1, 0, 0.05], [0.7, 0.6, 0.65], white)
    s.set_camera([0, 1.0, 3.9], [0, 1.0, 0], yfov=0.7)
    return s


def mirror():
    s = Scene("mirror", "tinted perfect mirrors (metallic 1, roughness 0): a sphere and a "
              "tilted quad reflecting a coloured scene", bounces=(8,))
    _floor_and_light(s)
    gold = s.material("gold mirror", (0.95, 0.7, 0.35), metallic=1.0, roughness=0.0)
    cyan = s.material("cyan mirror", (0.4, 0.8, 0.9), metallic=1.0, roughness=0.0)
    red = s.material("red", (0.8, 0.15, 0.1))
    blue = s.material("blue", (0.15, 0.25, 0.8))
    s.sphere([-0.5, 0.5, 0.2], 0.5, gold)
    s.quad([0.3, 0.0, -1.2], [1.4, 0, 0.5], [0, 1.6, 0], cyan)   # a x b has +z: faces the camera
    s.box([0.5, 0, 0.4], [0.9, 0.4, 0.8], red)
    s.box([-1.6, 0, -1.0], [-1.1, 0.9, -0.5], blue)
    s.set_camera([0, 1.3, 4.0], [0, 0.5, 0], yfov=0.8)
    return s


def glass():
    s = Scene("glass", "smooth glass sphere (transmission 1, ior 1.5) over a two-colour floor "
              "and a back wall: refraction, Fresnel reflection, caustic", bounces=(8,))
    red = s.material("red", (0.8, 0.2, 0.1))
    blue = s.material("blue", (0.1, 0.3, 0.8))
    light = s.material("light", (0, 0, 0), emission=(1.0, 0.9, 0.8), strength=10.0)
    s.quad([-3, 0, 3], [3, 0, 0], [0, 0, -6], red)
    s.quad([0, 0, 3], [3, 0, 0], [0, 0, -6], blue)
    s.quad([-3, 0, -1.5], [6, 0, 0], [0, 3, 0], s.material("wall", (0.7, 0.7, 0.7)))
    s.quad([-0.6, 2.5, -0.6], [1.2, 0, 0], [0, 0, 1.2], light)
    g = s.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5)
    s.sphere([0.0, 0.7, 0.3], 0.7, g)
    s.set_camera([0, 1.2, 4.0], [0, 0.6, 0], yfov=0.7)
    return s


def thin_lens():
    s = Scene("thin_lens", "thin lens, aperture 0.2, focus 4.0 along the view axis; a wide "
              "field (yfov 1.2) so that a plane and a sphere of focus differ off-axis",
              bounces=(1,))
    _floor_and_light(s, light_strength=12.0, size=1.5, height=3.0)
    cols = [(0.8, 0.2, 0.2), (0.9, 0.6, 0.1), (0.2, 0.7, 0.3), (0.2, 0.4, 0.9), (0.6, 0.2, 0.8)]
    # Camera at z = 4.5 looking down -Z: the plane of focus is z = 0.5. Spheres on it at the
    # centre and at the edges of the view (35 degrees off-axis, where a sphere of focus would
    # be 0.7 nearer), and others in front and behind.
    for i, c in enumerate(cols):
        m = s.material("ball%d" % i, c)
        x = -2.4 + 1.2 * i
        z = 0.5 if i % 2 == 0 else (2.0 if i == 1 else -1.5)
        s.sphere([x, 0.25, z], 0.25, m)
    s.set_camera([0, 0.25, 4.5], [0, 0.25, 0], yfov=1.2, aperture=0.2, focus=4.0)
    return s


def orthographic():
    s = Scene("orthographic", "an orthographic camera (ymag 1.1, a 3:2 image) looking down "
              "and across a lit floor at a box, spheres and a mirror sphere at several depths",
              width=96, height=64, bounces=(4,))
    _floor_and_light(s)
    s.box([-1.6, 0, -1.2], [-0.9, 0.8, -0.5], s.material("red", (0.8, 0.15, 0.1)))
    s.sphere([0.3, 0.35, 0.4], 0.35, s.material("blue", (0.2, 0.3, 0.8)))
    s.sphere([1.2, 0.45, -0.9], 0.45, s.material("mirror", (0.9, 0.9, 0.9), metallic=1.0,
                                                  roughness=0.0))
    s.set_camera([1.5, 2.5, 4.0], [0, 0.4, -0.3], ymag=1.1)
    return s


def point_light():
    s = Scene("point_light", "point light, intensity 6 W/sr, over a floor, a wall and a sphere; "
              "hard shadow; B=1 (units) and B=4 (bounce)", bounces=(1, 4))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-3, 0, 3], [6, 0, 0], [0, 0, -6], white)
    s.quad([-3, 0, -1.5], [6, 0, 0], [0, 3, 0], white)
    s.sphere([0.2, 0.5, 0.2], 0.5, s.material("orange", (0.8, 0.4, 0.1)))
    s.point([-0.8, 1.8, 0.8], 6.0, color=(1.0, 0.9, 0.8))
    s.set_camera([0, 1.3, 4.0], [0, 0.5, 0], yfov=0.8)
    # Mitsuba's shadow rays leave from p + 8.94e-5 (1 + max |p|) n (its RayEpsilon, about
    # 2.7e-4 units here); drt's leave from the error bound's offset (pbrt-v4 6.8.6), about 1e-7.
    # The hard shadow's outline moves with it, which at 2048 spp is resolvable. With Mitsuba's
    # offset patched into drt's shadow rays this row passes (docs/crosscheck.md).
    s.expect_mismatch_at[1] = ("Mitsuba's fixed shadow-ray epsilon moves the hard shadow's "
                               "outline; with it, drt matches")
    return s


def directional_light():
    s = Scene("directional", "directional light, irradiance 3 W/m^2 on a facing surface, "
              "slanted; hard shadow", bounces=(1, 4))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-3, 0, 3], [6, 0, 0], [0, 0, -6], white)
    s.quad([-3, 0, -1.5], [6, 0, 0], [0, 3, 0], white)
    s.sphere([0.2, 0.5, 0.2], 0.5, s.material("orange", (0.8, 0.4, 0.1)))
    s.directional([-1.0, 2.0, 1.5], [0.0, 0.0, 0.0], 3.0, color=(0.9, 0.95, 1.0))
    s.set_camera([0, 1.3, 4.0], [0, 0.5, 0], yfov=0.8)
    return s


def spot_inner():
    s = Scene("spot_inner", "spot light (inner 0.6, outer 0.75 rad) aimed at the floor; the "
              "camera sees only floor inside the inner cone (B=1)", bounces=(1,))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-6, 0, 6], [12, 0, 0], [0, 0, -12], white)
    s.sphere([0.0, 0.3, 0.0], 0.3, s.material("orange", (0.8, 0.4, 0.1)))
    s.spot([0.3, 3.0, 0.3], [0.0, 0.0, 0.0], 10.0, 0.6, 0.75)
    # Floor within ~1.3 of the origin is inside the inner cone (3 * tan 0.6 = 2.05).
    s.set_camera([0, 2.5, 2.0], [0, 0, 0], yfov=0.45)
    return s


def spot_penumbra():
    s = Scene("spot_penumbra", "spot light seen across its whole cone, penumbra included: "
              "KHR (squared ramp in cos) vs Mitsuba (linear in angle)", bounces=(1,))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-6, 0, 6], [12, 0, 0], [0, 0, -12], white)
    s.spot([0.0, 2.0, 0.0], [0.0, 0.0, 0.0], 10.0, 0.3, 0.7)
    s.set_camera([0, 4.0, 3.0], [0, 0, 0], yfov=0.75)
    s.expect_mismatch = "spot falloff conventions differ between inner and outer cone"
    return s


def background():
    s = Scene("background", "constant background radiance as the only light (drt scene extras "
              "background vs Mitsuba constant emitter)", bounces=(8,))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-3, 0, 3], [6, 0, 0], [0, 0, -6], white)
    s.sphere([0.0, 0.5, 0.0], 0.5, s.material("green", (0.2, 0.7, 0.3)))
    s.box([-1.3, 0, -0.8], [-0.7, 1.0, -0.2], s.material("red", (0.8, 0.2, 0.1)))
    s.background = (0.6, 0.7, 0.9)
    s.set_camera([0, 1.5, 4.0], [0, 0.4, 0], yfov=0.8)
    return s


def environment_map():
    s = Scene("environment_map", "an equirectangular sky (--env, turned 40 degrees) as the only "
              "light: a smooth sky, a dark ground and a soft bright sun, over a floor, a diffuse "
              "and a mirror sphere (drt --env vs Mitsuba envmap)", bounces=(8,))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-3, 0, 3], [6, 0, 0], [0, 0, -6], white)
    s.sphere([-0.6, 0.5, 0.0], 0.5, s.material("green", (0.2, 0.7, 0.3)))
    s.sphere([0.6, 0.5, -0.3], 0.5, s.material("mirror", (0.9, 0.8, 0.6), metallic=1.0,
                                                roughness=0.0))
    # The sun in the map's own frame: up 40 degrees, a quarter turn from -Z towards +X.
    sun = (math.cos(math.radians(40)) * math.sin(math.radians(70)), math.sin(math.radians(40)),
           -math.cos(math.radians(40)) * math.cos(math.radians(70)))

    def sky(d):
        # Smooth everywhere (Mitsuba's bilinear lookups and drt's nearest ones then agree to
        # second order): the ground fades into the sky over +-10 degrees of the horizon.
        c = sum(a * b for a, b in zip(d, sun))
        glow = 40.0 * math.exp((c - 1.0) / 0.01)  # a soft sun, ~8 degrees wide
        t = min(1.0, max(0.0, (d[1] + 0.17) / 0.34))
        t = t * t * (3.0 - 2.0 * t)
        up = max(d[1], 0.0)
        sky_rgb = (0.3, 0.45, 0.8 - 0.4 * up)
        ground = (0.25, 0.18, 0.12)
        return tuple(g + t * (k - g) + glow * w
                     for g, k, w in zip(ground, sky_rgb, (1.0, 0.9, 0.8)))

    s.env = dict(fn=sky, width=512, height=256, rotate=40.0)
    s.set_camera([0, 1.5, 4.0], [0, 0.6, 0], yfov=0.8)
    return s


def bitmap_texture():
    s = Scene("bitmap_texture", "a base-colour texture (an 8 x 8 sRGB PNG of coloured cells, "
              "nearest, one corner marked) on a floor and an upright quad, lit by a quad light "
              "and a dim sky (drt glTF baseColorTexture vs Mitsuba bitmap)", bounces=(4,))
    palette = [(230, 40, 40), (40, 200, 60), (50, 80, 230), (240, 220, 60), (250, 250, 250),
               (30, 30, 30)]
    cells = [[palette[(3 * i + 5 * j + (i * j) % 3) % 5] for i in range(8)] for j in range(8)]
    cells[0][0] = palette[5]  # the top-left texel: which way up the image is
    tex = s.material("textured", (1.0, 1.0, 1.0), texture=cells)
    s.quad([-1.5, 0, 1.5], [3, 0, 0], [0, 0, -3], tex)
    s.quad([-0.8, 0.2, -1.0], [1.6, 0, 0], [0, 1.4, 0], tex)
    light = s.material("light", (0, 0, 0), emission=(1, 1, 1), strength=6.0)
    s.quad([-0.5, 2.5, 0.5], [0, 0, -1], [1, 0, 0], light)
    s.background = (0.1, 0.12, 0.15)
    s.set_camera([0, 1.6, 3.2], [0, 0.5, -0.4], yfov=0.8)
    return s


def emissive_sphere():
    s = Scene("emissive_sphere", "an emissive sphere (extras sphere + emissive material) lights a "
              "floor, a wall and a diffuse sphere", bounces=(8,))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-3, 0, 3], [6, 0, 0], [0, 0, -6], white)
    s.quad([-3, 0, -1.5], [6, 0, 0], [0, 3, 0], white)
    lamp = s.material("lamp", (0.5, 0.5, 0.5), emission=(1.0, 0.8, 0.5), strength=8.0)
    s.sphere([-0.6, 1.3, 0.0], 0.3, lamp)
    s.sphere([0.6, 0.45, 0.3], 0.45, s.material("blue", (0.2, 0.3, 0.8)))
    s.set_camera([0, 1.3, 4.0], [0, 0.7, 0], yfov=0.8)
    return s


def aspect():
    s = Scene("aspect", "a 2:1 image (96x48), yfov vertical, an asymmetric scene", width=96,
              height=48, bounces=(2,))
    _floor_and_light(s)
    s.box([-1.8, 0, -0.5], [-1.3, 0.7, 0.0], s.material("red", (0.8, 0.1, 0.1)))
    s.box([1.0, 0, -0.2], [1.3, 0.3, 0.1], s.material("green", (0.1, 0.7, 0.2)))
    s.sphere([0.2, 0.4, 0.0], 0.4, s.material("blue", (0.2, 0.3, 0.8)))
    s.set_camera([0, 1.0, 4.0], [0, 0.5, 0], yfov=0.5)
    return s


def emitter_sides():
    s = Scene("emitter_sides", "emissive quads seen from the front and from the back (single-"
              "sided emission: the counter-clockwise front emits), B=0 and B=8",
              bounces=(0, 8))
    white = s.material("white", (0.75, 0.75, 0.75))
    s.quad([-3, 0, 3], [6, 0, 0], [0, 0, -6], white)
    s.quad([-3, 0, -1.5], [6, 0, 0], [0, 3, 0], white)
    lamp = s.material("lamp", (0.6, 0.6, 0.6), emission=(1.0, 0.7, 0.4), strength=4.0)
    s.quad([-1.4, 0.4, 0.0], [0.8, 0, 0], [0, 0.8, 0], lamp)    # front (+Z) to the camera
    s.quad([0.6, 0.4, 0.0], [0, 0.8, 0], [0.8, 0, 0], lamp)     # front (-Z) to the wall
    s.set_camera([0, 1.0, 4.0], [0, 0.7, 0], yfov=0.8)
    return s


def glass_tinted():
    s = Scene("glass_tinted", "tinted glass (transmission 1, albedo (0.6, 0.9, 0.7): the "
              "albedo tints each transmission, not the Fresnel reflection), ior 1.5 and 1.33",
              bounces=(8,))
    _floor_and_light(s, light_strength=10.0)
    s.quad([-3, 0, -1.5], [6, 0, 0], [0, 3, 0], s.material("wall", (0.6, 0.7, 0.6)))
    s.sphere([-0.6, 0.5, 0.2], 0.5, s.material("tinted", (0.6, 0.9, 0.7), roughness=0.0,
                                                transmission=1.0, ior=1.5))
    s.sphere([0.6, 0.5, 0.0], 0.5, s.material("water", (0.8, 0.6, 0.5), roughness=0.0,
                                               transmission=1.0, ior=1.33))
    s.set_camera([0, 1.2, 4.0], [0, 0.5, 0], yfov=0.7)
    return s


def glass_sheet():
    s = Scene("glass_sheet", "two open glass sheets (one quad each, ior 1.5) under a uniform "
              "background: the left seen from its front (outside), the right from its back "
              "(inside the glass), so refraction's (eta_i / eta_t)^2 radiance scaling shows "
              "(0.47 and 2.2 of the background at normal incidence)", bounces=(8,))
    s.background = (1.0, 1.0, 1.0)
    glass = s.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5)
    s.quad([-1.6, 0.1, 0.0], [1.4, 0, 0], [0, 1.4, 0], glass)  # front (+Z) to the camera
    s.quad([0.2, 0.1, 0.0], [0, 1.4, 0], [1.4, 0, 0], glass)   # back (-Z front) to it
    s.quad([-3, -0.5, -1.0], [6, 0, 0], [0, 3, 0], s.material("wall", (0.5, 0.3, 0.2)))
    s.set_camera([0, 0.8, 4.0], [0, 0.8, 0], yfov=0.7)
    return s


def uv_sphere(centre, radius, rings=8, segments=16):
    """A coarse UV sphere: positions, counter-clockwise (outward) indices, smooth normals."""
    pos, nrm, idx = [], [], []
    for i in range(rings + 1):
        th = math.pi * i / rings
        for j in range(segments + 1):
            ph = 2 * math.pi * j / segments
            n = [math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)]
            nrm.append(n)
            pos.append([centre[k] + radius * n[k] for k in range(3)])
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b, c, d = a + segments + 1, a + segments + 2, a + 1
            for t in ((a, b, c), (a, c, d)):
                p0, p1, p2 = (pos[t[0]], pos[t[1]], pos[t[2]])
                e1, e2 = _sub(p1, p0), _sub(p2, p0)
                cr = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]]
                if sum(x * x for x in cr) < 1e-16:
                    continue  # degenerate at a pole
                out = _sub(p0, centre)
                if sum(cr[k] * out[k] for k in range(3)) < 0:
                    t = (t[0], t[2], t[1])
                idx += list(t)
    return pos, idx, nrm


def smooth_normals():
    s = Scene("smooth_normals", "two coarse triangle-mesh spheres (8 x 16) with per-vertex "
              "NORMALs (shading normals), diffuse, under an area light", bounces=(8,))
    _floor_and_light(s, light_strength=10.0)
    p, i, n = uv_sphere([-0.6, 0.55, 0.0], 0.55)
    s.mesh(p, i, n, s.material("orange", (0.8, 0.4, 0.1)))
    p, i, n = uv_sphere([0.6, 0.55, 0.0], 0.55)
    s.mesh(p, i, n, s.material("teal", (0.2, 0.6, 0.6)))
    s.box([-0.3, 0, -1.3], [0.3, 1.0, -0.9], s.material("blue", (0.15, 0.25, 0.8)))
    s.set_camera([0, 1.2, 4.0], [0, 0.5, 0], yfov=0.7)
    return s


def smooth_mirror():
    s = Scene("smooth_mirror", "a coarse mesh sphere with shading normals as a perfect mirror: "
              "reflections about the shading normal that go below the geometric surface",
              bounces=(8,))
    _floor_and_light(s, light_strength=10.0)
    p, i, n = uv_sphere([0.0, 0.55, 0.0], 0.55)
    s.mesh(p, i, n, s.material("mirror", (0.9, 0.9, 0.9), metallic=1.0, roughness=0.0))
    s.box([-0.3, 0, -1.3], [0.3, 1.0, -0.9], s.material("blue", (0.15, 0.25, 0.8)))
    s.box([0.7, 0, 0.5], [1.1, 0.4, 0.9], s.material("red", (0.8, 0.15, 0.1)))
    s.set_camera([0, 1.2, 4.0], [0, 0.5, 0], yfov=0.7)
    s.expect_mismatch = ("drt absorbs a mirror direction (about the shading normal) that "
                         "falls below the geometric surface; Mitsuba follows it")
    return s


def metal_mix():
    s = Scene("metal_mix", "metallic 0.5, roughness 0 (a stochastic mix of mirror and "
              "diffuse) vs Mitsuba blendbsdf", bounces=(4,))
    _floor_and_light(s)
    s.sphere([0.0, 0.5, 0.0], 0.5, s.material("half", (0.9, 0.6, 0.3), metallic=0.5,
                                              roughness=0.0))
    s.box([0.7, 0, -1.0], [1.2, 0.8, -0.5], s.material("blue", (0.15, 0.25, 0.8)))
    s.set_camera([0, 1.3, 4.0], [0, 0.5, 0], yfov=0.7)
    return s


def combined():
    s = Scene("combined", "everything at once: Cornell box, area light, mirror and glass "
              "spheres, emissive sphere, point light, thin lens, 4:3 image", width=80,
              height=60, bounces=(8,))
    white = s.material("white", (0.73, 0.73, 0.73))
    red = s.material("red", (0.65, 0.05, 0.05))
    green = s.material("green", (0.12, 0.45, 0.15))
    light = s.material("light", (0.78, 0.78, 0.78), emission=(1.0, 0.85, 0.6), strength=10.0)
    w = 1.0
    s.quad([-w, 0, w], [2 * w, 0, 0], [0, 0, -2 * w], white)
    s.quad([-w, 2 * w, -w], [2 * w, 0, 0], [0, 0, 2 * w], white)
    s.quad([-w, 0, -w], [2 * w, 0, 0], [0, 2 * w, 0], white)
    s.quad([-w, 0, w], [0, 0, -2 * w], [0, 2 * w, 0], red)
    s.quad([w, 0, -w], [0, 0, 2 * w], [0, 2 * w, 0], green)
    s.quad([-0.3, 2 * w - 0.005, -0.3], [0.6, 0, 0], [0, 0, 0.6], light)
    s.sphere([-0.45, 0.35, -0.3], 0.35, s.material("mirror", (0.9, 0.9, 0.8), metallic=1.0,
                                                   roughness=0.0))
    s.sphere([0.45, 0.3, 0.35], 0.3, s.material("glass", (1, 1, 1), roughness=0.0,
                                                transmission=1.0, ior=1.5))
    s.sphere([0.5, 1.5, -0.5], 0.12, s.material("lamp", (0.5, 0.5, 0.5),
                                                emission=(0.5, 0.7, 1.0), strength=10.0))
    s.box([-0.2, 0, -0.9], [0.3, 0.8, -0.5], white)
    s.point([-0.6, 1.6, 0.6], 0.8, color=(1.0, 0.8, 0.6))
    s.set_camera([0, 1.0, 3.9], [0, 0.9, 0], yfov=0.6, aperture=0.05, focus=3.6)
    return s


ALL = [orientation, area_light, cornell, mirror, glass, thin_lens, orthographic,
       point_light, directional_light, spot_inner, spot_penumbra, background, environment_map, bitmap_texture,
       emissive_sphere,
       emitter_sides, aspect,
       metal_mix, glass_tinted, glass_sheet, smooth_normals, combined]


def _mix_probe(name, what, base, transmission, bounces=(1,)):
    s = Scene(name, what, bounces=bounces)
    _floor_and_light(s, light_strength=10.0)
    s.sphere([0.0, 0.5, 0.0], 0.5, s.material("probe", base, roughness=0.0,
                                               transmission=transmission, ior=1.33))
    s.set_camera([0, 1.2, 2.5], [0, 0.5, 0], yfov=0.6)
    return s


MIX_NOTE = ("Mitsuba's blendbsdf(twosided diffuse, dielectric) is no reference here: it renders "
            "the dielectric's delta reflection at about 1/8 of weight x (dielectric alone); "
            "drt's glass lobe gives exactly t x (plain glass)")


def mix_reflect_only():
    s = _mix_probe("mix_reflect_only", "transmission 0.5, albedo 0: only the glass lobe's "
                   "Fresnel reflection is left (B=1)", (0.0, 0.0, 0.0), 0.5)
    s.expect_mismatch = MIX_NOTE
    return s


def glass_reflect_only():
    return _mix_probe("glass_reflect_only", "transmission 1, albedo 0: Fresnel reflection of "
                      "plain glass, twice mix_reflect_only's (B=1)", (0.0, 0.0, 0.0), 1.0)


def mix_diffuse_only():
    return _mix_probe("mix_diffuse_only", "transmission 0: the same sphere, diffuse only (B=1)",
                      (0.8, 0.5, 0.3), 0.0)


def mix_half():
    s = _mix_probe("mix_half", "transmission 0.5 over diffuse albedo (0.8, 0.5, 0.3) (B=1)",
                   (0.8, 0.5, 0.3), 0.5)
    s.expect_mismatch = MIX_NOTE
    return s


# Diagnostics: run by name (--scenes), not by default.
EXTRA = [mix_reflect_only, glass_reflect_only, mix_diffuse_only, mix_half, smooth_mirror]


def scenes(extra=False):
    return [f() for f in ALL + (EXTRA if extra else [])]
