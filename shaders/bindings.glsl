// bindings.glsl — the descriptor set of the render kernels, declared from layout.h's binding
// numbers, the functions that read its records, and the little state every kernel invocation
// keeps (loop_iterations). render.comp, adaptive.comp and the shader unit tests include it, so
// all of them read the scene exactly the way the host (host/render.cpp) uploads it.
#ifndef DRT_BINDINGS_GLSL
#define DRT_BINDINGS_GLSL

#include "layout.h"

layout(constant_id = SPEC_FEATURES) const uint FEATURES = 0u;
layout(constant_id = SPEC_SAMPLER) const uint SAMPLER = 2u;
layout(constant_id = SPEC_LIGHT_SAMPLES) const uint LIGHT_SAMPLES = 1u;
layout(constant_id = SPEC_LOOP_BUDGETED) const bool LOOP_BUDGETED = false; // lavapipe's limit

const bool HAS_SPHERES = (FEATURES & FEATURE_SPHERES) != 0u;
const bool HAS_AREA_LIGHTS = (FEATURES & FEATURE_AREA_LIGHTS) != 0u;
const bool HAS_PUNCTUAL_LIGHTS = (FEATURES & FEATURE_PUNCTUAL_LIGHTS) != 0u;
const bool HAS_METAL = (FEATURES & FEATURE_METAL) != 0u;
const bool HAS_GLASS = (FEATURES & FEATURE_GLASS) != 0u;
const bool HAS_THIN_LENS = (FEATURES & FEATURE_THIN_LENS) != 0u;
const bool HAS_MOTION = (FEATURES & FEATURE_MOTION) != 0u;
const bool HAS_SHADING_NORMALS = (FEATURES & FEATURE_SHADING_NORMALS) != 0u;

layout(std140, binding = BINDING_GLOBALS) uniform Globals { SceneGlobals globals; };
// The read-only scene data are texel buffers (16-byte texels, layout.h's bindings), read
// through the texture path, which on lavapipe gathers all the lanes at once, where a
// storage-buffer load at an index that differs across lanes runs a scalar loop over them.
layout(binding = BINDING_NODES) uniform usamplerBuffer node_texels;
layout(binding = BINDING_TRIANGLES) uniform usamplerBuffer triangle_texels;
layout(binding = BINDING_NORMALS) uniform usamplerBuffer normal_texels;
layout(binding = BINDING_SPHERES) uniform usamplerBuffer sphere_texels;
layout(binding = BINDING_MATERIALS) uniform usamplerBuffer material_texels;
layout(binding = BINDING_LIGHTS) uniform usamplerBuffer light_texels;
layout(binding = BINDING_PUNCTUAL) uniform usamplerBuffer punctual_texels;
layout(binding = BINDING_MOTION_TRACKS) uniform usamplerBuffer track_texels;
layout(binding = BINDING_MOTION_KEYS) uniform usamplerBuffer key_texels;
// One uint a record (no gain as a texel buffer, measured), and what the kernels write.
layout(std430, binding = BINDING_PRIM_INDEX) readonly buffer PrimIndex { uint prim_index[]; };
layout(std430, binding = BINDING_ACCUM) buffer Accum { vec4 accum[]; };
layout(std430, binding = BINDING_STATS) buffer Stats { uint stats[]; };

BvhNode node_at(uint i) {
    uvec4 a = texelFetch(node_texels, int(2u * i));
    uvec4 b = texelFetch(node_texels, int(2u * i + 1u));
    return BvhNode(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.xyz), b.w);
}

// The triangle as stored (static: world space; moving: its node's space, see motion.glsl).
Triangle stored_triangle(uint i) {
    uvec4 a = texelFetch(triangle_texels, int(3u * i));
    uvec4 b = texelFetch(triangle_texels, int(3u * i + 1u));
    uvec4 c = texelFetch(triangle_texels, int(3u * i + 2u));
    return Triangle(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.xyz), b.w,
                    uintBitsToFloat(c.xyz), c.w);
}

// The sphere as stored (static: world space; moving: its node's space, see motion.glsl).
Sphere stored_sphere(uint i) {
    uvec4 a = texelFetch(sphere_texels, int(2u * i));
    uvec4 b = texelFetch(sphere_texels, int(2u * i + 1u));
    vec4 c = uintBitsToFloat(a);
    return Sphere(c.xyz, c.w, b.x, b.y, b.z, b.w);
}

TriangleNormals normals_at(uint i) {
    return TriangleNormals(uintBitsToFloat(texelFetch(normal_texels, int(3u * i))),
                           uintBitsToFloat(texelFetch(normal_texels, int(3u * i + 1u))),
                           uintBitsToFloat(texelFetch(normal_texels, int(3u * i + 2u))));
}

Material material_at(uint i) {
    vec4 base = uintBitsToFloat(texelFetch(material_texels, int(4u * i)));
    vec4 emission = uintBitsToFloat(texelFetch(material_texels, int(4u * i + 1u)));
    vec4 c = uintBitsToFloat(texelFetch(material_texels, int(4u * i + 2u)));
    uvec4 d = texelFetch(material_texels, int(4u * i + 3u));
    return Material(base, emission, c.x, c.y, c.z, c.w, d.x, d.y, d.z, d.w);
}

AreaLight light_at(uint i) {
    uvec4 a = texelFetch(light_texels, int(i));
    return AreaLight(a.x, a.y, uintBitsToFloat(a.z), uintBitsToFloat(a.w));
}

PunctualLight punctual_at(uint i) {
    uvec4 a = texelFetch(punctual_texels, int(4u * i)); // .w is the kind: kept as a uint
    vec4 b = uintBitsToFloat(texelFetch(punctual_texels, int(4u * i + 1u)));
    vec4 c = uintBitsToFloat(texelFetch(punctual_texels, int(4u * i + 2u)));
    uvec4 d = texelFetch(punctual_texels, int(4u * i + 3u));
    return PunctualLight(uintBitsToFloat(a.xyz), a.w, b.xyz, b.w, c.xyz, c.w, d.x, d.y, d.z,
                         d.w);
}

MotionTrack track_at(uint i) {
    uvec4 a = texelFetch(track_texels, int(i));
    return MotionTrack(a.x, a.y, a.z, a.w);
}

// A key's time alone (the binary search reads only that) and the whole key.
float key_time(uint i) { return uintBitsToFloat(texelFetch(key_texels, int(4u * i + 3u)).x); }
MotionKey key_at(uint i) {
    vec4 r0 = uintBitsToFloat(texelFetch(key_texels, int(4u * i)));
    vec4 r1 = uintBitsToFloat(texelFetch(key_texels, int(4u * i + 1u)));
    vec4 r2 = uintBitsToFloat(texelFetch(key_texels, int(4u * i + 2u)));
    uvec4 t = texelFetch(key_texels, int(4u * i + 3u));
    return MotionKey(r0, r1, r2, uintBitsToFloat(t.x), t.y, t.z, t.w);
}

// Loops on lavapipe. llvmpipe runs a subgroup's invocations as the lanes of SIMD registers
// and does not branch around code: both sides of every `if` run, masked, and a loop runs until
// no lane is left in it. A loop tested at the top therefore runs its whole body once more when
// the test fails for every lane, nested loops included, and a function called from two places
// is paid for at both. So the kernels' big loops test at the bottom (`if (c) do {} while (c)`),
// and the traversal has one call site per kind of ray where it can. On a GPU this changes
// nothing. What it bought on bench_100k is in the README ("Speed").

// Loop iterations this invocation has run, counted by every loop of the kernels: lavapipe
// ends all loops of an invocation after 65535 in total, so the render kernel stops in time
// (layout.h, LOOP_BUDGET).
uint loop_iterations = 0u;

// The same masked runs also happen where no lane counts them: a loop in a branch that no lane
// takes (a sphere test when every lane tests a triangle, the punctual side of the light loop
// during an area sample, a shadow ray no lane shoots) still runs once. So the bodies some lane
// is always in add, up front, an allowance for the loops they hold: one each, inlined copies
// included, rounded up. They bound lavapipe's count from above (a subgroup whose only live
// lane is at the image edge must not pass the limit either); overcounting only makes the
// host dispatch again a little sooner.
const uint MOTION_SEARCHES = HAS_MOTION ? 2u : 0u;  // motion_at in a triangle's and a sphere's test
const uint MASKED_LOOPS_TRAVERSE = 3u + MOTION_SEARCHES; // traverse(): its 3 loops, a leaf's tests
const uint MASKED_LOOPS_LIGHT_SAMPLE = 16u; // pick_light, motion, sampler loops, a shadow ray: 12
const uint MASKED_LOOPS_BOUNCE = 40u; // one path vertex: two traversals, lobes, direct light: 31

#endif
