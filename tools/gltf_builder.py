"""gltf_builder.py — a small writer of glTF 2.0 files with embedded (data: URI) buffers, for the
scenes drt ships and the scenes its tests generate. Follows docs/conventions.md: spheres
and thin-lens/shutter parameters in `extras.drt`, lights via KHR_lights_punctual, emission via
KHR_materials_emissive_strength, glass via KHR_materials_transmission / KHR_materials_ior.
"""
import base64
import json
import math
import struct


class Gltf:
    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "drt gltf_builder.py"},
                    "scenes": [{"nodes": []}], "scene": 0, "nodes": [], "meshes": [],
                    "materials": [], "accessors": [], "bufferViews": [], "buffers": []}
        self.blob = bytearray()
        self.extensions = set()

    # ---- materials -------------------------------------------------------------------------
    def material(self, name, base=(0.8, 0.8, 0.8), metallic=0.0, roughness=1.0, emission=None,
                 strength=1.0, transmission=0.0, ior=None, double_sided=False,
                 base_texture=None):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0],
                                                    "metallicFactor": metallic,
                                                    "roughnessFactor": roughness}}
        if base_texture is not None:
            # An image file next to the glTF (its uri), sampled nearest, clamped at the edges.
            d = self.doc
            d.setdefault("images", []).append({"uri": base_texture})
            d.setdefault("samplers", []).append({"magFilter": 9728, "minFilter": 9728,
                                                 "wrapS": 33071, "wrapT": 33071})
            d.setdefault("textures", []).append({"source": len(d["images"]) - 1,
                                                 "sampler": len(d["samplers"]) - 1})
            m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": len(d["textures"]) - 1}
        ext = {}
        if emission is not None:
            m["emissiveFactor"] = list(emission)
            if strength != 1.0:
                ext["KHR_materials_emissive_strength"] = {"emissiveStrength": strength}
        if transmission > 0.0:
            ext["KHR_materials_transmission"] = {"transmissionFactor": transmission}
        if ior is not None:
            ext["KHR_materials_ior"] = {"ior": ior}
        if ext:
            m["extensions"] = ext
            self.extensions.update(ext.keys())
        if double_sided:
            m["doubleSided"] = True
        self.doc["materials"].append(m)
        return len(self.doc["materials"]) - 1

    # ---- buffers ---------------------------------------------------------------------------
    def _view(self, data, target=None):
        while len(self.blob) % 4:
            self.blob.append(0)
        offset = len(self.blob)
        self.blob.extend(data)
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(data)}
        if target:
            view["target"] = target
        self.doc["bufferViews"].append(view)
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, values, kind, component=5126, target=None):
        comps = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[kind]
        flat = [x for v in values for x in (v if comps > 1 else [v])]
        fmt = {5126: "f", 5125: "I"}[component]
        view = self._view(struct.pack("<%d%s" % (len(flat), fmt), *flat), target)
        acc = {"bufferView": view, "componentType": component, "count": len(values),
               "type": kind}
        if kind == "VEC3" and component == 5126:
            acc["min"] = [min(v[i] for v in values) for i in range(3)]
            acc["max"] = [max(v[i] for v in values) for i in range(3)]
        if kind == "SCALAR" and component == 5126:
            acc["min"] = [min(values)]
            acc["max"] = [max(values)]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    # ---- geometry --------------------------------------------------------------------------
    def mesh(self, name, positions, indices, material, normals=None, uvs=None):
        attrs = {"POSITION": self._accessor(positions, "VEC3", target=34962)}
        if normals:
            attrs["NORMAL"] = self._accessor(normals, "VEC3", target=34962)
        if uvs:
            attrs["TEXCOORD_0"] = self._accessor(uvs, "VEC2", target=34962)
        prim = {"attributes": attrs, "indices": self._accessor(indices, "SCALAR", 5125, 34963),
                "material": material, "mode": 4}
        self.doc["meshes"].append({"name": name, "primitives": [prim]})
        return len(self.doc["meshes"]) - 1

    def quad(self, name, corner, edge_a, edge_b, material, uvs=False):
        """A parallelogram corner + s*a + t*b; its front faces along a x b (counter-clockwise).
        uvs: TEXCOORD_0 = (s, 1 - t), so an image stands upright along b (glTF's v runs down)."""
        c = corner
        p = [c, [c[i] + edge_a[i] for i in range(3)],
             [c[i] + edge_a[i] + edge_b[i] for i in range(3)], [c[i] + edge_b[i] for i in range(3)]]
        uv = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]] if uvs else None
        return self.mesh(name, p, [0, 1, 2, 0, 2, 3], material, uvs=uv)

    def box(self, name, lo, hi, material):
        """An axis-aligned box with outward-facing (counter-clockwise) triangles."""
        x0, y0, z0 = lo
        x1, y1, z1 = hi
        p = [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
             [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]]
        faces = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (3, 7, 6, 2), (0, 4, 7, 3),
                 (1, 2, 6, 5)]
        idx = []
        for a, b, c, d in faces:
            idx += [a, b, c, a, c, d]
        return self.mesh(name, p, idx, material)

    # ---- nodes -----------------------------------------------------------------------------
    def node(self, name, mesh=None, translation=None, rotation=None, scale=None, extras=None,
             camera=None, light=None, root=True):
        n = {"name": name}
        if mesh is not None:
            n["mesh"] = mesh
        if translation:
            n["translation"] = list(translation)
        if rotation:
            n["rotation"] = list(rotation)
        if scale:
            n["scale"] = list(scale)
        if extras:
            n["extras"] = extras
        if camera is not None:
            n["camera"] = camera
        if light is not None:
            n["extensions"] = {"KHR_lights_punctual": {"light": light}}
        self.doc["nodes"].append(n)
        i = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(i)
        return i

    def sphere(self, name, centre, radius, material):
        return self.node(name, translation=centre,
                         extras={"drt": {"sphere": {"radius": radius, "material": material}}})

    def camera(self, name, eye, target, yfov=0.7, aspect=None, aperture=0.0, focus=None,
               shutter=None, ymag=None):
        """A perspective camera of vertical field yfov, or with ymag an orthographic one whose
        view is 2 ymag high and 2 ymag aspect wide."""
        if ymag:
            cam = {"type": "orthographic", "name": name,
                   "orthographic": {"xmag": ymag * (aspect or 1.0), "ymag": ymag,
                                    "znear": 0.01, "zfar": 1000.0}}
        else:
            cam = {"type": "perspective", "name": name,
                   "perspective": {"yfov": yfov, "znear": 0.01}}
            if aspect:
                cam["perspective"]["aspectRatio"] = aspect
        drt = {}
        if aperture > 0.0:
            drt["apertureRadius"] = aperture
            drt["focusDistance"] = focus
        if shutter:
            drt["shutterOpen"], drt["shutterClose"] = shutter
        if drt:
            cam["extras"] = {"drt": drt}
        self.doc.setdefault("cameras", []).append(cam)
        return self.node(name, translation=eye, rotation=look_at(eye, target),
                         camera=len(self.doc["cameras"]) - 1)

    def punctual(self, name, kind, position=(0, 0, 0), rotation=None, color=(1, 1, 1),
                 intensity=1.0, inner=None, outer=None):
        ext = self.doc.setdefault("extensions", {}).setdefault("KHR_lights_punctual",
                                                                {"lights": []})
        light = {"type": kind, "color": list(color), "intensity": intensity, "name": name}
        if kind == "spot":
            light["spot"] = {}
            if inner is not None:
                light["spot"]["innerConeAngle"] = inner
            if outer is not None:
                light["spot"]["outerConeAngle"] = outer
        ext["lights"].append(light)
        self.extensions.add("KHR_lights_punctual")
        return self.node(name, translation=position, rotation=rotation,
                         light=len(ext["lights"]) - 1)

    def animate_translation(self, node, times, values, interpolation="LINEAR"):
        anims = self.doc.setdefault("animations", [])
        t = self._accessor(times, "SCALAR")
        v = self._accessor(values, "VEC3")
        anims.append({"samplers": [{"input": t, "output": v, "interpolation": interpolation}],
                      "channels": [{"sampler": 0, "target": {"node": node,
                                                            "path": "translation"}}]})

    def animate_rotation(self, node, times, quaternions, interpolation="LINEAR"):
        anims = self.doc.setdefault("animations", [])
        t = self._accessor(times, "SCALAR")
        v = self._accessor(quaternions, "VEC4")
        anims.append({"samplers": [{"input": t, "output": v, "interpolation": interpolation}],
                      "channels": [{"sampler": 0, "target": {"node": node, "path": "rotation"}}]})

    def background(self, rgb):
        self.doc["scenes"][0]["extras"] = {"drt": {"background": list(rgb)}}

    def write(self, path):
        doc = dict(self.doc)
        for key in ("meshes", "materials", "accessors", "bufferViews"):
            if not doc[key]:
                del doc[key]
        if self.blob:
            doc["buffers"] = [{"byteLength": len(self.blob),
                               "uri": "data:application/octet-stream;base64," +
                                      base64.b64encode(bytes(self.blob)).decode()}]
        else:
            del doc["buffers"]
        if self.extensions:
            doc["extensionsUsed"] = sorted(self.extensions)
        with open(path, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")


def look_at(eye, target, up=(0.0, 1.0, 0.0)):
    """Quaternion (x, y, z, w) turning a camera (looking down -Z, +Y up) to look at target."""
    f = [target[i] - eye[i] for i in range(3)]
    fl = math.sqrt(sum(x * x for x in f))
    f = [x / fl for x in f]
    z = [-x for x in f]  # camera +Z points backwards
    x = [up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2], up[0] * z[1] - up[1] * z[0]]
    xl = math.sqrt(sum(v * v for v in x))
    x = [v / xl for v in x]
    y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
    # Rotation matrix columns x, y, z -> quaternion (Shoemake).
    m00, m01, m02 = x[0], y[0], z[0]
    m10, m11, m12 = x[1], y[1], z[1]
    m20, m21, m22 = x[2], y[2], z[2]
    tr = m00 + m11 + m22
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        return [(m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s]
    if m00 > m11 and m00 > m22:
        s = math.sqrt(1.0 + m00 - m11 - m22) * 2
        return [0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s]
    if m11 > m22:
        s = math.sqrt(1.0 + m11 - m00 - m22) * 2
        return [(m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s]
    s = math.sqrt(1.0 + m22 - m00 - m11) * 2
    return [(m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s]
