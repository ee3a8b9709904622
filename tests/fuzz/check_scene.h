// check_scene.h — what every loaded scene must satisfy, checked by the fuzz targets after
// load_gltf_memory and flatten succeed: a file the loader accepts must give a scene the
// renderer can use (finite geometry, indices in range), never a half-valid one. A violation
// aborts, which libFuzzer reports as a crash with the input that caused it.
#pragma once

#include "render/flatten.h"
#include "scene/gltf.h"
#include "scene/scene.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>

namespace drt::fuzz {

// The loader's options for a fuzz input: at most 2^21 triangles after instancing (drt's own
// limit, 2^25, is some 10 GiB of host memory, reachable by a small file through instancing or
// primitives sharing one accessor; libFuzzer's -rss_limit_mb of 4096 would call that a finding).
inline LoadOptions load_options() {
    LoadOptions o;
    o.max_triangles = 1u << 21;
    return o;
}

[[noreturn]] inline void broken(const char* what) {
    std::fprintf(stderr, "drt fuzz: invariant broken: %s\n", what);
    std::abort();
}

inline bool finite3(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline void check_motion(const Scene& s, uint32_t motion) {
    if (motion != STATIC && motion >= s.motions.size()) broken("motion index out of range");
}

inline void check_scene(const Scene& s) {
    if (s.materials.empty()) broken("no default material");
    for (const Triangle& t : s.triangles) {
        for (int k = 0; k < 3; ++k)
            if (!finite3(t.p[k]) || !finite3(t.n[k])) broken("triangle not finite");
        if (t.material >= s.materials.size()) broken("triangle material out of range");
        if (t.attributes != NO_INDEX && t.attributes >= s.attributes.size())
            broken("triangle attributes out of range");
        check_motion(s, t.motion);
    }
    for (const TriangleAttributes& a : s.attributes)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(a.tangent[k].x + a.tangent[k].y + a.tangent[k].z + a.tangent[k].w))
                broken("tangent not finite");
    for (const Image8& im : s.images)
        if (im.rgba.size() != size_t(im.width) * im.height * 4) broken("image size");
    for (const Texture& t : s.textures)
        if (t.image != NO_INDEX && t.image >= s.images.size()) broken("texture image out of range");
    for (const Sphere& sp : s.spheres) {
        if (!finite3(sp.center) || !std::isfinite(sp.radius) || sp.radius < 0.0f)
            broken("sphere not finite");
        if (sp.material >= s.materials.size()) broken("sphere material out of range");
        check_motion(s, sp.motion);
    }
    for (const Material& m : s.materials) {
        if (!finite3(m.base_color) || !finite3(m.emission) || !std::isfinite(m.ior))
            broken("material not finite");
        for (const TextureSlot* t : {&m.base_color_texture, &m.metallic_roughness_texture,
                                     &m.emissive_texture, &m.normal_texture})
            if (t->used() && (t->texture >= s.textures.size() ||
                              !s.images[s.textures[t->texture].image].ok()))
                broken("material texture without an image");
    }
    for (const PunctualLight& l : s.punctual_lights) {
        if (!finite3(l.position) || !finite3(l.direction) || !finite3(l.intensity))
            broken("light not finite");
        check_motion(s, l.motion);
    }
    const Camera& c = s.camera;
    if (!finite3(c.position) || !finite3(c.forward) || !finite3(c.up) || !finite3(c.right) ||
        !std::isfinite(c.yfov) || !std::isfinite(c.aperture_radius) ||
        !std::isfinite(c.focus_distance) || !std::isfinite(c.shutter_open) ||
        !std::isfinite(c.shutter_close) || !(c.aspect >= 0.0f))
        broken("camera not finite");
    check_motion(s, c.motion);
    for (const MotionTrack& m : s.motions) {
        if (m.times.empty() || m.times.size() != m.relative.size()) broken("track sizes");
        for (size_t k = 0; k < m.times.size(); ++k) {
            if (!std::isfinite(m.times[k]) || (k > 0 && m.times[k] < m.times[k - 1]))
                broken("track times");
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j)
                    if (!std::isfinite(m.relative[k][i][j])) broken("track matrix not finite");
        }
    }
}

inline void check_flat(const Scene& s, const FlatScene& f) {
    if (f.triangles.size() != s.triangles.size() || f.spheres.size() != s.spheres.size())
        broken("flattened primitive counts");
    // The tree holds every primitive, or the triangles alone when the spheres are listed.
    const size_t in_tree = (f.triangles_listed ? 0 : s.triangles.size()) +
                           (f.spheres_listed ? 0 : s.spheres.size());
    if (f.prim_index.size() != in_tree) broken("BVH primitives");
    if (f.triangles_listed && ((!f.spheres_listed && !s.spheres.empty()) ||
                               s.triangles.size() > gpu::TRIANGLE_LIST_MAX))
        broken("triangle list");
    if (f.spheres_listed && s.spheres.size() > gpu::SPHERE_LIST_MAX) broken("sphere list too long");
    for (uint32_t p : f.prim_index)
        if (p >= f.prim_index.size()) broken("BVH primitive index out of range");
    // A tree of triangles alone is read without its index (bvh.glsl, TREE_OF_TRIANGLES): the
    // triangles must be numbered in leaf order.
    if (s.spheres.empty() || f.spheres_listed)
        for (size_t k = 0; k < f.prim_index.size(); ++k)
            if (f.prim_index[k] != k) broken("triangles not in leaf order");
    // Each area light and its primitives name each other; a quad's two triangles share the
    // edge opposite their corners, met the other way round (render/lights.h, pack_area_lights).
    for (size_t i = 0; i < f.lights.size(); ++i) {
        const gpu::AreaLight& l = f.lights[i];
        const bool triangle = l.kind != gpu::LIGHT_SPHERE;
        if (l.prim >= (triangle ? f.triangles.size() : f.spheres.size()))
            broken("light's primitive out of range");
        if ((triangle ? f.triangles[l.prim].light : f.spheres[l.prim].light) != i)
            broken("light and primitive disagree");
        if (l.kind != gpu::LIGHT_QUAD) continue;
        if (l.partner >= f.triangles.size() || l.partner == l.prim)
            broken("quad's second triangle out of range");
        if (f.triangles[l.partner].light != i) broken("quad and its second triangle disagree");
        const uint32_t c0 = l.corners & 3u, c1 = (l.corners >> 2) & 3u;
        if (c0 > 2 || c1 > 2 || (l.corners >> 4) != 0) broken("quad's corners");
        auto vertex = [&](uint32_t t, uint32_t k) {
            const gpu::Triangle& tri = f.triangles[t];
            return k == 0 ? tri.p0 : k == 1 ? tri.p1 : tri.p2;
        };
        if (vertex(l.prim, (c0 + 1) % 3) != vertex(l.partner, (c1 + 2) % 3) ||
            vertex(l.prim, (c0 + 2) % 3) != vertex(l.partner, (c1 + 1) % 3))
            broken("quad's triangles do not share the edge off their corners");
    }
    if (f.nodes.empty()) broken("BVH without a root");
    for (const gpu::TextureInfo& t : f.textures)
        if (uint64_t(t.offset) + uint64_t(t.width) * t.height > f.texels.size())
            broken("texture outside the texels");
    if (f.colors.size() != f.uvs.size() || (!f.uvs.empty() && f.uvs.size() != f.triangles.size()))
        broken("attributes not by triangle");
    if (!f.tangents.empty() && f.tangents.size() != f.uvs.size()) broken("tangents not by triangle");
}

// A loader error must be one line (the CLI prints it as one).
inline void check_error(const char* what) {
    if (std::strchr(what, '\n') || std::strchr(what, '\r') || !*what) broken("error not one line");
}

// What both scene targets run on a file: load it (a refusal must be one line), check what
// loads, flatten it (the BVH too) and check that.
inline void load_and_check(std::span<const unsigned char> file, const char* name) {
    Scene scene;
    try {
        scene = load_gltf_memory(file, name, load_options());
    } catch (const Error& e) {
        check_error(e.what());
        return;
    }
    check_scene(scene);
    try {
        FlatScene flat = flatten(scene);
        check_flat(scene, flat);
    } catch (const Error& e) {
        check_error(e.what());
    }
}

} // namespace drt::fuzz
