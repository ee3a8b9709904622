// bindings.glsl — the descriptor set of the render kernels, declared from layout.h's binding
// numbers, the functions that read its records (strides from layout.h's *_TEXELS), and the
// probe of lavapipe's loop limit. render.comp, adaptive.comp and the shader unit tests include
// it, so all of them read the scene exactly the way the host (host/render/bindings.cpp)
// uploads it.
#ifndef DRT_BINDINGS_GLSL
#define DRT_BINDINGS_GLSL

#include "layout.h"

layout(constant_id = SPEC_FEATURES) const uint FEATURES = 0u;
layout(constant_id = SPEC_SAMPLER) const uint SAMPLER = 2u;
layout(constant_id = SPEC_LIGHT_SAMPLES) const uint LIGHT_SAMPLES = 1u;
layout(constant_id = SPEC_LOOP_LIMITED) const bool LOOP_LIMITED = false; // lavapipe
layout(constant_id = SPEC_STRATA_X) const uint STRATA_X = 1u; // sampling.glsl
layout(constant_id = SPEC_STRATA_Y) const uint STRATA_Y = 1u;
layout(constant_id = SPEC_GUIDE_TARGETS) const uint GUIDE_TARGETS = 0u; // guiding.glsl

const bool HAS_SPHERES = (FEATURES & FEATURE_SPHERES) != 0u;
const bool HAS_AREA_LIGHTS = (FEATURES & FEATURE_AREA_LIGHTS) != 0u;
const bool HAS_PUNCTUAL_LIGHTS = (FEATURES & FEATURE_PUNCTUAL_LIGHTS) != 0u;
const bool HAS_METAL = (FEATURES & FEATURE_METAL) != 0u;
const bool HAS_GLASS = (FEATURES & FEATURE_GLASS) != 0u;
const bool HAS_THIN_LENS = (FEATURES & FEATURE_THIN_LENS) != 0u;
const bool HAS_MOTION = (FEATURES & FEATURE_MOTION) != 0u;
const bool HAS_SHADING_NORMALS = (FEATURES & FEATURE_SHADING_NORMALS) != 0u;
const bool HAS_TEXTURES = (FEATURES & FEATURE_TEXTURES) != 0u;
const bool HAS_NORMAL_MAPS = (FEATURES & FEATURE_NORMAL_MAPS) != 0u;
const bool HAS_ALPHA = (FEATURES & FEATURE_ALPHA) != 0u;
// Emissive spheres: their solid-angle sampling and pdf. Apart from HAS_SPHERES because on
// lavapipe both sides of a branch run: a scene of triangle lights and plain spheres would pay
// for the sphere-light code at every next-event estimate. (Written with a mask, not `&&` of
// the two: glslang 11 emits invalid SPIR-V for `&&` between specialization constants.)
const bool HAS_SPHERE_LIGHTS = (FEATURES & (FEATURE_SPHERES | FEATURE_SPHERE_LIGHTS)) ==
                               (FEATURE_SPHERES | FEATURE_SPHERE_LIGHTS);
// Quad lights (layout.h LIGHT_QUAD): the corner selection of their sampling.
const bool HAS_QUAD_LIGHTS = (FEATURES & FEATURE_QUAD_LIGHTS) != 0u;
// Fuzzy metal or glass: the ball perturbation, its density and next-event estimation at metal.
// Without it every metal and glass is a perfect mirror or dielectric.
const bool HAS_ROUGH_SPECULAR = (FEATURES & FEATURE_ROUGH_SPECULAR) != 0u;
// --max-bounces 0: a path is its camera ray and what that ray meets emits; next-event
// estimation and the BSDFs are compiled out (on lavapipe they would run, masked, after the
// bounce limit's early return).
const bool EMISSION_ONLY = (FEATURES & FEATURE_EMISSION_ONLY) != 0u;
// The spheres (at most SPHERE_LIST_MAX) are outside the BVH, tested one by one (bvh.glsl).
const bool SPHERE_LIST = (FEATURES & FEATURE_SPHERE_LIST) != 0u;
// A few triangles too (at most TRIANGLE_LIST_MAX, beside listed spheres or none): no tree.
const bool TRIANGLE_LIST = (FEATURES & FEATURE_TRIANGLE_LIST) != 0u;
// The BVH's leaves hold triangles alone (no spheres, or listed ones), numbered in leaf order
// (host/render/flatten.cpp): a leaf's primitives are [first, first + count), no index read.
const bool TREE_OF_TRIANGLES = (FEATURES & (FEATURE_SPHERES | FEATURE_SPHERE_LIST)) !=
                               FEATURE_SPHERES;
// Spheres and no triangle: the triangle code is compiled out, and a scene of listed spheres
// alone traverses no tree.
const bool HAS_TRIANGLES = (FEATURES & FEATURE_SPHERES_ONLY) == 0u;
const bool HAS_ENV_MAP = (FEATURES & FEATURE_ENV_MAP) != 0u;
const bool HAS_ENV_LIGHT = (FEATURES & FEATURE_ENV_LIGHT) != 0u;
const bool ORTHOGRAPHIC = (FEATURES & FEATURE_ORTHOGRAPHIC) != 0u;

layout(std140, binding = BINDING_GLOBALS) uniform Globals { SceneGlobals globals_ubo; };
// The per-render constants, copied once from the uniform buffer by load_globals(), the first
// statement of every kernel's main(): on lavapipe a uniform read inside any branch or loop is
// a gather of one address for all the lanes, a read before any is one scalar load.
SceneGlobals globals;
void load_globals() { globals = globals_ubo; }
// The read-only scene data are storage texel buffers (16-byte texels, layout.h's bindings; the
// primitive index one uint a texel), read with imageLoad: on lavapipe that is an inline gather
// of all the lanes, where a storage-buffer load at an index that differs across lanes is a
// scalar loop over them and a texelFetch calls a sampling function (spilling every live
// register around the call; README "Speed").
#define DRT_TABLE(b, name) layout(binding = b, rgba32ui) uniform readonly restrict uimageBuffer name
DRT_TABLE(BINDING_NODES, node_texels);
DRT_TABLE(BINDING_TRIANGLES, triangle_texels);
DRT_TABLE(BINDING_NORMALS, normal_texels);
DRT_TABLE(BINDING_SPHERES, sphere_texels);
DRT_TABLE(BINDING_MATERIALS, material_texels);
DRT_TABLE(BINDING_LIGHTS, light_texels);
DRT_TABLE(BINDING_PUNCTUAL, punctual_texels);
DRT_TABLE(BINDING_MOTION_TRACKS, track_texels);
DRT_TABLE(BINDING_MOTION_KEYS, key_texels);
DRT_TABLE(BINDING_ENV_TEXELS, env_texels);
layout(binding = BINDING_ENV_CDF, r32ui) uniform readonly restrict uimageBuffer env_cdf_texels;
DRT_TABLE(BINDING_TEXTURES, texture_texels);
DRT_TABLE(BINDING_MATERIAL_TEXTURES, material_texture_texels);
DRT_TABLE(BINDING_UVS, uv_texels);
DRT_TABLE(BINDING_COLORS, color_texels);
DRT_TABLE(BINDING_TANGENTS, tangent_texels);
#undef DRT_TABLE
layout(binding = BINDING_PRIM_INDEX, r32ui) uniform readonly restrict uimageBuffer prim_texels;
layout(binding = BINDING_TEXELS, r32ui) uniform readonly restrict uimageBuffer image_texels;
layout(binding = BINDING_TEXELS_HIGH, r32ui) uniform readonly restrict uimageBuffer image_texels_high;
// What the kernels write. The film is a storage texel buffer too (film.glsl): its per-pixel
// read-modify-write at a per-lane index is then one gather and one scatter for all the lanes
// on lavapipe, where a storage buffer's is a scalar loop over them.
layout(binding = BINDING_ACCUM, rgba32ui) uniform restrict uimageBuffer accum_texels;
layout(std430, binding = BINDING_STATS) buffer Stats { uint stats[]; };

// Texel k of record i of a table whose records are `stride` texels long.
#define DRT_TEXEL(table, stride, i, k) imageLoad(table, int((stride) * (i) + (k)))

BvhNode node_at(uint i) {
    uvec4 a = DRT_TEXEL(node_texels, NODE_TEXELS, i, 0u);
    uvec4 b = DRT_TEXEL(node_texels, NODE_TEXELS, i, 1u);
    return BvhNode(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.xyz), b.w);
}

// The triangle as stored (static: world space; moving: its node's space, see motion.glsl).
Triangle stored_triangle(uint i) {
    uvec4 a = DRT_TEXEL(triangle_texels, TRIANGLE_TEXELS, i, 0u);
    uvec4 b = DRT_TEXEL(triangle_texels, TRIANGLE_TEXELS, i, 1u);
    uvec4 c = DRT_TEXEL(triangle_texels, TRIANGLE_TEXELS, i, 2u);
    return Triangle(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.xyz), b.w,
                    uintBitsToFloat(c.xyz), c.w);
}

// The sphere as stored (static: world space; moving: its node's space, see motion.glsl).
Sphere stored_sphere(uint i) {
    uvec4 a = DRT_TEXEL(sphere_texels, SPHERE_TEXELS, i, 0u);
    uvec4 b = DRT_TEXEL(sphere_texels, SPHERE_TEXELS, i, 1u);
    vec4 c = uintBitsToFloat(a);
    return Sphere(c.xyz, c.w, b.x, b.y, b.z, b.w);
}

TriangleNormals normals_at(uint i) {
    return TriangleNormals(uintBitsToFloat(DRT_TEXEL(normal_texels, NORMALS_TEXELS, i, 0u)),
                           uintBitsToFloat(DRT_TEXEL(normal_texels, NORMALS_TEXELS, i, 1u)),
                           uintBitsToFloat(DRT_TEXEL(normal_texels, NORMALS_TEXELS, i, 2u)));
}

Material material_at(uint i) {
    vec4 base = uintBitsToFloat(DRT_TEXEL(material_texels, MATERIAL_TEXELS, i, 0u));
    vec4 emission = uintBitsToFloat(DRT_TEXEL(material_texels, MATERIAL_TEXELS, i, 1u));
    vec4 c = uintBitsToFloat(DRT_TEXEL(material_texels, MATERIAL_TEXELS, i, 2u));
    uvec4 d = DRT_TEXEL(material_texels, MATERIAL_TEXELS, i, 3u);
    return Material(base, emission, c.x, c.y, c.z, c.w, d.x, d.y, d.z, d.w);
}

AreaLight light_at(uint i) {
    uvec4 a = DRT_TEXEL(light_texels, AREA_LIGHT_TEXELS, i, 0u);
    uvec4 b = DRT_TEXEL(light_texels, AREA_LIGHT_TEXELS, i, 1u); // read only by LIGHT_QUAD code
    return AreaLight(a.x, a.y, uintBitsToFloat(a.z), uintBitsToFloat(a.w), b.x, b.y, b.z, b.w);
}

PunctualLight punctual_at(uint i) {
    uvec4 a = DRT_TEXEL(punctual_texels, PUNCTUAL_TEXELS, i, 0u); // .w is the kind, a uint
    vec4 b = uintBitsToFloat(DRT_TEXEL(punctual_texels, PUNCTUAL_TEXELS, i, 1u));
    vec4 c = uintBitsToFloat(DRT_TEXEL(punctual_texels, PUNCTUAL_TEXELS, i, 2u));
    uvec4 d = DRT_TEXEL(punctual_texels, PUNCTUAL_TEXELS, i, 3u);
    return PunctualLight(uintBitsToFloat(a.xyz), a.w, b.xyz, b.w, c.xyz, c.w, d.x, d.y, d.z,
                         d.w);
}

// The primitive at position i of the BVH's leaf order.
uint prim_at(uint i) { return imageLoad(prim_texels, int(i)).x; }

MotionTrack track_at(uint i) {
    uvec4 a = DRT_TEXEL(track_texels, TRACK_TEXELS, i, 0u);
    return MotionTrack(a.x, a.y, a.z, a.w);
}

// A key's time alone (the binary search reads only that) and the whole key.
float key_time(uint i) { return uintBitsToFloat(DRT_TEXEL(key_texels, KEY_TEXELS, i, 3u).x); }
MotionKey key_at(uint i) {
    vec4 r0 = uintBitsToFloat(DRT_TEXEL(key_texels, KEY_TEXELS, i, 0u));
    vec4 r1 = uintBitsToFloat(DRT_TEXEL(key_texels, KEY_TEXELS, i, 1u));
    vec4 r2 = uintBitsToFloat(DRT_TEXEL(key_texels, KEY_TEXELS, i, 2u));
    uvec4 t = DRT_TEXEL(key_texels, KEY_TEXELS, i, 3u);
    return MotionKey(r0, r1, r2, uintBitsToFloat(t.x), t.y, t.z, t.w);
}

TextureInfo texture_at(uint i) {
    uvec4 a = DRT_TEXEL(texture_texels, TEXTURE_INFO_TEXELS, i, 0u);
    return TextureInfo(a.x, a.y, a.z, a.w);
}

// Slot k (0 base colour, 1 metallic-roughness, 2 emissive, 3 normal) of material i's textures.
TextureSlot texture_slot(uint i, uint k) {
    uvec4 a = DRT_TEXEL(material_texture_texels, MATERIAL_TEXTURES_TEXELS, i, SLOT_TEXELS * k);
    uvec4 b = DRT_TEXEL(material_texture_texels, MATERIAL_TEXTURES_TEXELS, i, SLOT_TEXELS * k + 1u);
    return TextureSlot(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.xyz), b.w);
}
const uint SLOT_BASE_COLOR = 0u;
const uint SLOT_METALLIC_ROUGHNESS = 1u;
const uint SLOT_EMISSIVE = 2u;
const uint SLOT_NORMAL = 3u;

// Attribute `kind` (a constant at every call: the selects fold) of triangle i at its corner k.
const uint ATTRIBUTE_UV = 0u;
const uint ATTRIBUTE_COLOR = 1u;
const uint ATTRIBUTE_TANGENT = 2u;
vec4 attribute_at(uint kind, uint i, uint k) {
    uvec4 t = kind == ATTRIBUTE_UV      ? DRT_TEXEL(uv_texels, CORNER_TEXELS, i, k)
              : kind == ATTRIBUTE_COLOR ? DRT_TEXEL(color_texels, CORNER_TEXELS, i, k)
                                        : DRT_TEXEL(tangent_texels, CORNER_TEXELS, i, k);
    return uintBitsToFloat(t);
}

// One RGBA8 texel of the images buffer.
// Split across two bindings (FEATURE_SPLIT_TEXELS), both are read and one kept: on lavapipe
// both sides of a branch would run anyway. Scenes whose images fit one binding pay nothing.
const bool SPLIT_TEXELS = (FEATURES & FEATURE_SPLIT_TEXELS) != 0u;
vec4 image_texel(uint i) {
    if (!SPLIT_TEXELS) return unpackUnorm4x8(imageLoad(image_texels, int(i)).x);
    bool high = i >= globals.texel_split;
    uint lo = imageLoad(image_texels, int(high ? 0u : i)).x;
    uint hi = imageLoad(image_texels_high, int(high ? i - globals.texel_split : 0u)).x;
    return unpackUnorm4x8(high ? hi : lo);
}
// Environment map pixel i (rgb radiance, w its pdf over the unit square) and cdf entry i
// (environment.glsl).
vec4 env_texel(uint i) { return uintBitsToFloat(DRT_TEXEL(env_texels, ENV_TEXELS, i, 0u)); }
float env_cdf_at(uint i) { return uintBitsToFloat(imageLoad(env_cdf_texels, int(i)).x); }

// Loops on lavapipe. llvmpipe runs a subgroup's invocations as the lanes of SIMD registers
// and does not branch around code: both sides of every `if` run, masked, and a loop runs until
// no lane is left in it. A loop tested at the top therefore runs its whole body once more when
// the test fails for every lane, nested loops included, and a function called from two places
// is paid for at both. So the kernels' big loops test at the bottom (`if (c) do {} while (c)`),
// and the traversal has one call site per kind of ray where it can. On a GPU this changes
// nothing. What it bought on bench_100k is in the README ("Speed").

// lavapipe's loop limit. Mesa 22's gallivm ends every loop of a shader invocation once all of
// them together have run LP_MAX_TGSI_LOOP_ITERATIONS = 65535 iterations: one counter, shared
// by the invocation's loops and never reset, decremented at each loop's end test; at zero a
// loop leaves at its next end test whatever its condition (gallivm's lp_exec_endloop). Past
// that point every loop runs its body once and stops, so the results are wrong, silently.
// Rather than count iterations (by hand, in every loop, with allowances for the masked runs of
// loops no lane enters), the kernels ask after each sample whether the limit has been reached:
// a probe loop that must run LOOP_PROBE_ITERATIONS times runs once when it has. A sample before
// which the probe still runs fully was computed entirely before the limit, so it is right; a
// sample after which it does not is dropped, and the host dispatches the pixel again with a
// fresh counter. No loop of the kernels needs to know about any of this, so a new loop cannot
// break it. LOOP_LIMITED is false on GPUs and on drivers without the limit: no probe at all.
bool loop_limit_reached() {
    if (!LOOP_LIMITED) return false;
    uint n = 0u;
    do {
        ++n;
    } while (n < globals.loop_probe);
    return n < globals.loop_probe;
}

#endif
