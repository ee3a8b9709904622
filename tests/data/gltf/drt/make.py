#!/usr/bin/env python3
"""make.py — writes drt's hand-written glTF test scenes (tests/data/gltf/drt/*.gltf, *.glb).

Each scene is small and self-contained (buffers as data: URIs) and exercises one convention of
docs/conventions.md ("Scene conventions") or one way a file can be wrong. tests/host/test_gltf.cpp states
what each must load as. Run it from anywhere: python3 tests/data/gltf/drt/make.py
"""
import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
FLOAT, USHORT = 5126, 5123


class Builder:
    """One glTF document with one buffer, filled view by view."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "drt tests/data/gltf/drt/make.py"}}
        self.data = bytearray()

    def _view(self, payload, target=None):
        while len(self.data) % 4:
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload)}
        if target:
            view["target"] = target
        self.data += payload
        self.doc.setdefault("bufferViews", []).append(view)
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, acc):
        self.doc.setdefault("accessors", []).append(acc)
        return len(self.doc["accessors"]) - 1

    def floats(self, rows, type_):
        n = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[type_]
        flat = [v for r in rows for v in (r if n > 1 else [r])]
        view = self._view(struct.pack("<%df" % len(flat), *flat), 34962 if n == 3 else None)
        acc = {"bufferView": view, "componentType": FLOAT, "count": len(rows), "type": type_}
        if type_ == "VEC3" and all(math.isfinite(v) for v in flat):
            acc["min"] = [min(r[i] for r in rows) for i in range(3)]
            acc["max"] = [max(r[i] for r in rows) for i in range(3)]
        return self._accessor(acc)

    def indices(self, values):
        view = self._view(struct.pack("<%dH" % len(values), *values), 34963)
        return self._accessor({"bufferView": view, "componentType": USHORT,
                               "count": len(values), "type": "SCALAR"})

    def unbacked(self, count, type_, component):
        """An accessor without a bufferView (all zeros): large counts without large files."""
        return self._accessor({"componentType": component, "count": count, "type": type_})

    def mesh(self, primitives, name=None):
        m = {"primitives": primitives}
        if name:
            m["name"] = name
        self.doc.setdefault("meshes", []).append(m)
        return len(self.doc["meshes"]) - 1

    def node(self, **fields):
        self.doc.setdefault("nodes", []).append(fields)
        return len(self.doc["nodes"]) - 1

    def scene(self, roots, **fields):
        self.doc["scenes"] = [dict(nodes=roots, **fields)]
        self.doc["scene"] = 0

    def finish(self):
        if self.data:
            uri = "data:application/octet-stream;base64," + base64.b64encode(self.data).decode()
            self.doc["buffers"] = [{"byteLength": len(self.data), "uri": uri}]
        return self.doc


def write(name, doc):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def glb(doc, binary):
    """A GLB container: JSON chunk (space-padded) then BIN chunk (zero-padded)."""
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if binary:
        chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


TRI = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]


def triangle_mesh(b, positions=TRI, material=None, name=None):
    prim = {"attributes": {"POSITION": b.floats(positions, "VEC3")}}
    if material is not None:
        prim["material"] = material
    return b.mesh([prim], name)


def spheres():
    b = Builder()
    b.doc["materials"] = [
        {"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1],
                                                 "metallicFactor": 0}},
        {"name": "blue", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 1, 1],
                                                  "metallicFactor": 0}}]
    tri = triangle_mesh(b)
    child = b.node(name="ball", translation=[1, 0, 0],
                   extras={"drt": {"sphere": {"radius": 0.5, "material": 1}}})
    parent = b.node(name="parent", translation=[1, 2, 3], scale=[2, 2, 2], children=[child])
    plain = b.node(name="plain", translation=[0, -5, 0], extras={"drt": {"sphere": {"radius": 1}}})
    both = b.node(name="both", mesh=tri, translation=[0, 0, -4],
                  extras={"drt": {"sphere": {"radius": 0.25, "material": 0}}})
    b.scene([parent, plain, both])
    write("spheres.gltf", b.finish())

    b = Builder()
    squashed = b.node(name="squashed", scale=[1, 2, 1],
                      extras={"drt": {"sphere": {"radius": 1}}})
    b.scene([squashed])
    write("sphere_nonuniform_scale.gltf", b.finish())

    b = Builder()
    bad = b.node(name="ball", extras={"drt": {"sphere": {"radius": 1, "material": 3}}})
    b.scene([bad])
    write("sphere_bad_material.gltf", b.finish())

    b = Builder()
    bad = b.node(name="ball", extras={"drt": {"sphere": {"radius": -1}}})
    b.scene([bad])
    write("sphere_negative_radius.gltf", b.finish())

    # alphaMode on spheres: MASK below the cutoff (cut out whole), MASK above it, BLEND.
    b = Builder()
    b.doc["materials"] = [
        {"name": "cut", "alphaMode": "MASK", "alphaCutoff": 0.5,
         "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.3]}},
        {"name": "kept", "alphaMode": "MASK", "alphaCutoff": 0.5,
         "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.7]}},
        {"name": "veil", "alphaMode": "BLEND",
         "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.3]}}]
    nodes = [b.node(name=n, translation=[2.0 * k, 0, 0],
                    extras={"drt": {"sphere": {"radius": 0.5, "material": k}}})
             for k, n in enumerate(["cut", "kept", "veil"])]
    b.scene(nodes)
    write("sphere_alpha.gltf", b.finish())

    b = Builder()
    b.doc["materials"] = [{"name": "glowing veil", "alphaMode": "BLEND", "doubleSided": True,
                           "emissiveFactor": [1, 1, 1],
                           "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.5]}}]
    b.scene([b.node(name="lantern", extras={"drt": {"sphere": {"radius": 1, "material": 0}}})])
    write("sphere_blend_emitter_double_sided.gltf", b.finish())


def perspective(name, extras=None, aspect=1.5, yfov=0.8):
    lens = {"yfov": yfov, "aspectRatio": aspect, "znear": 0.1}
    if aspect is None:  # absent: the schema has no "unset" value (0 is invalid)
        del lens["aspectRatio"]
    cam = {"type": "perspective", "name": name, "perspective": lens}
    if extras is not None:
        cam["extras"] = extras
    return cam


def cameras():
    # Node name wins over camera name: node "Beta" (camera "Gamma") is --camera Beta, not the
    # camera named "Beta" on node "Alpha".
    b = Builder()
    tri = triangle_mesh(b)
    q = math.sqrt(0.5)  # 90 degrees about +Y: local -Z looks down world -X
    b.doc["cameras"] = [
        perspective("Beta", {"drt": {"apertureRadius": 0.1, "focusDistance": 4.0,
                                     "shutterOpen": 0.0, "shutterClose": 1.0}}),
        perspective("Gamma"),
        perspective("Delta", {"other": 1}, aspect=None),
        {"type": "orthographic", "name": "Ortho",
         "orthographic": {"xmag": 3, "ymag": 1.5, "znear": 0.1, "zfar": 10}}]
    alpha = b.node(name="Alpha", camera=0, translation=[1, 2, 3], rotation=[0, q, 0, q],
                   scale=[3, 3, 3],
                   extras={"drt": {"apertureRadius": 9.0, "focusDistance": 9.0}})
    beta = b.node(name="Beta", camera=1, translation=[0, 0, 5],
                  extras={"drt": {"apertureRadius": 0.2, "focusDistance": 2.0,
                                  "shutterOpen": 0.25, "shutterClose": 0.5}})
    delta = b.node(name="DeltaNode", camera=2)
    ortho = b.node(name="OrthoNode", camera=3)
    mesh = b.node(name="mesh", mesh=tri)
    b.scene([mesh, alpha, beta, delta, ortho])
    write("cameras.gltf", b.finish())

    def bad(name, drt):
        b = Builder()
        b.doc["cameras"] = [perspective("cam", {"drt": drt})]
        b.scene([b.node(name="camnode", camera=0)])
        write(name, b.finish())

    bad("camera_negative_aperture.gltf", {"apertureRadius": -0.1, "focusDistance": 1.0})
    bad("camera_aperture_without_focus.gltf", {"apertureRadius": 0.1})
    bad("camera_zero_focus.gltf", {"focusDistance": 0.0})
    bad("camera_shutter_reversed.gltf", {"shutterOpen": 1.0, "shutterClose": 0.5})
    bad("camera_shutter_not_number.gltf", {"shutterOpen": "soon"})


def lights():
    b = Builder()
    b.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    b.doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"name": "bulb", "type": "point", "color": [1.0, 0.5, 0.25], "intensity": 4.0},
        {"name": "cone", "type": "spot", "intensity": 2.0,
         "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.5}},
        {"name": "sun", "type": "directional"},
        {"name": "ranged", "type": "point", "range": 10.0}]}}
    h = math.sqrt(0.5)  # -90 degrees about +X: local -Z shines down world -Y
    ext = lambda i: {"KHR_lights_punctual": {"light": i}}
    nodes = [b.node(name="bulb", translation=[0, 3, 0], extensions=ext(0)),
             b.node(name="cone", translation=[1, 4, 0], rotation=[-h, 0, 0, h],
                    scale=[5, 5, 5], extensions=ext(1)),
             b.node(name="sun", extensions=ext(2)),
             b.node(name="ranged", extensions=ext(3))]
    b.scene(nodes)
    write("lights.gltf", b.finish())

    b = Builder()
    b.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    b.doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "spot", "spot": {"innerConeAngle": 0.1, "outerConeAngle": 2.0}}]}}
    b.scene([b.node(extensions={"KHR_lights_punctual": {"light": 0}})])
    write("light_spot_too_wide.gltf", b.finish())

    b = Builder()
    b.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    b.doc["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point"}]}}
    b.scene([b.node(name="dangling", extensions={"KHR_lights_punctual": {"light": 4}})])
    write("light_unresolved.gltf", b.finish())


def materials():
    b = Builder()
    b.doc["extensionsUsed"] = ["KHR_materials_emissive_strength", "KHR_materials_transmission",
                               "KHR_materials_ior", "EXT_drt_test_unknown"]
    b.doc["materials"] = [
        {"name": "empty"},
        {"name": "lamp", "emissiveFactor": [1.0, 0.5, 0.0],
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 10.0}}},
        {"name": "glass",
         "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1.0}}},
        {"name": "water",
         "extensions": {"KHR_materials_transmission": {"transmissionFactor": 0.5},
                        "KHR_materials_ior": {"ior": 1.33}}},
        {"name": "matte", "doubleSided": True, "alphaMode": "BLEND",
         "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.3, 0.4, 1.0],
                                  "metallicFactor": 0.0, "roughnessFactor": 0.5}}]
    pos = b.floats(TRI, "VEC3")
    mesh = b.mesh([{"attributes": {"POSITION": pos}},
                   {"attributes": {"POSITION": pos}, "material": 1}])
    b.scene([b.node(mesh=mesh)], extras={"drt": {"background": [0.1, 0.2, 0.3]}})
    write("materials.gltf", b.finish())

    b = Builder()
    b.doc["materials"] = [{"name": "hot", "emissiveFactor": [-2.0, 0.0, 0.0]}]
    b.scene([])
    write("material_out_of_range.gltf", b.finish())

    b = Builder()
    b.doc["materials"] = [{"name": "bright", "emissiveFactor": [2.0, 0.5, 0.0]}]
    b.scene([])
    write("material_bright.gltf", b.finish())

    b = Builder()
    b.scene([], extras={"drt": {"background": [0.1, -0.2, 0.3]}})
    write("background_negative.gltf", b.finish())


def broken_geometry():
    b = Builder()
    triangle_mesh(b, [(0.0, 0.0, 0.0), (float("nan"), 0.0, 0.0), (0.0, 1.0, 0.0)])
    b.scene([b.node(mesh=0)])
    write("nan_position.gltf", b.finish())

    b = Builder()
    pos = b.floats(TRI, "VEC3")
    b.mesh([{"attributes": {"POSITION": pos}, "indices": b.indices([0, 1, 5])}])
    b.scene([b.node(mesh=0)])
    write("index_out_of_range.gltf", b.finish())

    # JSON cannot hold an infinity (nlohmann refuses 1e400), but two finite translations can
    # overflow a float world matrix.
    b = Builder()
    triangle_mesh(b)
    far = b.node(name="far", mesh=0, translation=[3e38, 0, 0])
    b.scene([b.node(name="far_parent", translation=[3e38, 0, 0], children=[far])])
    write("overflowing_transform.gltf", b.finish())

    b = Builder()
    triangle_mesh(b)
    b.scene([b.node(mesh=0, translation=[1e400, 0, 0])])
    # Python writes 1e400 as Infinity, which is not JSON; put the overflowing literal back.
    text = json.dumps(b.finish(), indent=1).replace("Infinity", "1e400")
    with open(os.path.join(HERE, "number_overflow.gltf"), "w") as f:
        f.write(text + "\n")

    b = Builder()
    b.doc["extensionsUsed"] = ["KHR_texture_basisu"]
    b.doc["extensionsRequired"] = ["KHR_texture_basisu"]
    b.scene([])
    write("unknown_required_extension.gltf", b.finish())

    # 35 million triangles in one mesh (ten non-indexed primitives sharing one all-zero
    # unbacked POSITION of 3.5 million triangles, 126 MB, under the unbacked limit): over drt's
    # 2^25-triangle limit, refused before anything is decoded. (tinygltf refuses unbacked
    # indices.)
    b = Builder()
    pos = b.unbacked(3 * 3500000, "VEC3", FLOAT)
    b.mesh([{"attributes": {"POSITION": pos}}] * 10)
    b.scene([b.node(mesh=0)])
    write("too_many_triangles.gltf", b.finish())

    # 2 million triangles fit; seventeen instances of them (34 million) do not.
    b = Builder()
    pos = b.unbacked(3 * 2000000, "VEC3", FLOAT)
    b.mesh([{"attributes": {"POSITION": pos}}])
    b.scene([b.node(mesh=0) for _ in range(17)])
    write("too_many_instances.gltf", b.finish())

    b = Builder()
    triangle_mesh(b)
    b.doc["nodes"] = [{"name": "animated_matrix", "mesh": 0,
                       "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}]
    t = b.floats([0.0, 1.0], "SCALAR")
    v = b.floats([(0, 0, 0), (1, 0, 0)], "VEC3")
    b.doc["animations"] = [{"samplers": [{"input": t, "output": v}],
                            "channels": [{"sampler": 0, "target": {"node": 0,
                                                                   "path": "translation"}}]}]
    b.scene([0])
    write("animated_matrix_node.gltf", b.finish())


def modes():
    b = Builder()
    strip = b.floats([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], "VEC3")
    fan = b.floats([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (-1, 1, 0)], "VEC3")
    lines = b.floats([(0, 0, 0), (1, 0, 0)], "VEC3")
    b.mesh([{"attributes": {"POSITION": strip}, "mode": 5},
            {"attributes": {"POSITION": fan}, "mode": 6},
            {"attributes": {"POSITION": lines}, "mode": 1},
            {"attributes": {"POSITION": lines}, "mode": 0}])
    b.scene([b.node(name="modes", mesh=0)])
    write("modes.gltf", b.finish())

    b = Builder()
    pos = b.floats(TRI, "VEC3")
    h = math.sqrt(0.5)
    nor = b.floats([(h, 0, h)] * 3, "VEC3")  # tilted, so a wrong normal transform shows
    b.mesh([{"attributes": {"POSITION": pos, "NORMAL": nor}}])
    b.scene([b.node(name="mirror", mesh=0, scale=[-1, 1, 1]),
             b.node(name="squash", mesh=0, translation=[0, 0, 2], scale=[2, 1, 1])])
    write("mirror.gltf", b.finish())


def animation():
    b = Builder()
    tri = triangle_mesh(b)
    b.doc["cameras"] = [perspective("start"), perspective("late", {"drt": {"shutterOpen": 1.0,
                                                                           "shutterClose": 2.0}}),
                        perspective("quarter", {"drt": {"shutterOpen": 0.25,
                                                        "shutterClose": 0.25}})]
    mover = b.node(name="mover", extras={"drt": {"sphere": {"radius": 1}}})
    stepper = b.node(name="stepper", translation=[0, 10, 0],
                     extras={"drt": {"sphere": {"radius": 1}}})
    spinner = b.node(name="spinner", mesh=tri, translation=[0, 0, -10])
    cubic = b.node(name="cubic", translation=[0, -10, 0],
                   extras={"drt": {"sphere": {"radius": 1}}})
    cam0 = b.node(name="cam_start", camera=0, translation=[0, 0, 20])
    cam1 = b.node(name="cam_late", camera=1, translation=[0, 0, 20])
    cam2 = b.node(name="cam_quarter", camera=2, translation=[0, 0, 20])
    lin_t = b.floats([0.0, 2.0], "SCALAR")
    lin_v = b.floats([(0, 0, 0), (2, 4, 0)], "VEC3")
    step_t = b.floats([0.0, 1.0], "SCALAR")
    step_v = b.floats([(1, 1, 1), (3, 3, 3)], "VEC3")
    rot_t = b.floats([0.0, 1.0], "SCALAR")
    s = math.sqrt(0.5)
    rot_v = b.floats([(0, 0, 0, 1), (0, 0, s, s)], "VEC4")  # identity -> 90 degrees about +Z
    cub_v = b.floats([(0, 0, 0), (0, -10, 0), (5, 0, 0), (5, 0, 0), (4, -10, 0), (0, 0, 0)],
                     "VEC3")  # (in-tangent, value, out-tangent) per key
    b.doc["animations"] = [
        {"name": "move", "samplers": [{"input": lin_t, "output": lin_v},
                                      {"input": rot_t, "output": rot_v}],
         "channels": [{"sampler": 0, "target": {"node": mover, "path": "translation"}},
                      {"sampler": 1, "target": {"node": spinner, "path": "rotation"}}]},
        {"name": "step", "samplers": [{"input": step_t, "output": step_v,
                                       "interpolation": "STEP"}],
         "channels": [{"sampler": 0, "target": {"node": stepper, "path": "scale"}}]},
        {"name": "cubic", "samplers": [{"input": step_t, "output": cub_v,
                                        "interpolation": "CUBICSPLINE"}],
         "channels": [{"sampler": 0, "target": {"node": cubic, "path": "translation"}}]}]
    b.scene([mover, stepper, spinner, cubic, cam0, cam1, cam2])
    write("animated.gltf", b.finish())

    # A sphere whose scale turns non-uniform while the shutter is open: as much an error as a
    # non-uniform scale at its opening (DESIGN.md: the scale must be uniform).
    for name, shutter in (("sphere_scale_animated_nonuniform.gltf", 1.0),
                          ("sphere_scale_animated_after_shutter.gltf", 0.0)):
        b = Builder()
        b.doc["cameras"] = [perspective("blur", {"drt": {"shutterOpen": 0.0,
                                                         "shutterClose": shutter}})]
        ball = b.node(name="stretched", extras={"drt": {"sphere": {"radius": 1}}})
        cam = b.node(name="cam", camera=0, translation=[0, 0, 20])
        t = b.floats([0.0, 1.0], "SCALAR")
        v = b.floats([(1, 1, 1), (1, 2, 1)], "VEC3")
        b.doc["animations"] = [{"samplers": [{"input": t, "output": v}],
                                "channels": [{"sampler": 0,
                                              "target": {"node": ball, "path": "scale"}}]}]
        b.scene([ball, cam])
        write(name, b.finish())


def default_camera():
    b = Builder()
    b.scene([b.node(name="ball", translation=[1, 2, 3],
                    extras={"drt": {"sphere": {"radius": 1}}})])
    write("no_camera.gltf", b.finish())

    b = Builder()
    b.scene([])
    write("empty_scene.gltf", b.finish())


def containers():
    """The same triangle as .glb, as a GLB named .gltf (the magic decides), and a .glb that is
    really JSON."""
    b = Builder()
    pos = b.floats(TRI, "VEC3")
    b.mesh([{"attributes": {"POSITION": pos}, "indices": b.indices([0, 1, 2])}])
    b.scene([b.node(name="tri", mesh=0, translation=[0, 0, -1])])
    doc = b.finish()
    payload = bytes(b.data)
    doc["buffers"] = [{"byteLength": len(payload)}]
    for name in ("triangle.glb", "glb_named.gltf"):
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(glb(doc, payload))
    text_doc = Builder()
    pos = text_doc.floats(TRI, "VEC3")
    text_doc.mesh([{"attributes": {"POSITION": pos}}])
    text_doc.scene([text_doc.node(mesh=0)])
    write("json_named.glb", text_doc.finish())
    # A GLB whose JSON is cut short, and a GLB claiming more bytes than the file has.
    whole = glb(doc, payload)
    with open(os.path.join(HERE, "glb_truncated.glb"), "wb") as f:
        f.write(whole[:40])
    with open(os.path.join(HERE, "malformed.gltf"), "w") as f:
        f.write('{"asset": {"version": "2.0"}, "nodes": [\n')


if __name__ == "__main__":
    spheres()
    cameras()
    lights()
    materials()
    broken_geometry()
    modes()
    animation()
    default_camera()
    containers()
