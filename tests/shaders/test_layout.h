// test_layout.h — the case and result structs of the shader unit tests, shared by the test
// kernels (tests/shaders/*.comp) and their C++ drivers, like shaders/layout.h for the renderer.
#ifndef DRT_TEST_LAYOUT_H
#define DRT_TEST_LAYOUT_H

#include "layout.h"

#ifdef __cplusplus
namespace drt::gpu {
using uvec4 = glm::uvec4;
using vec2 = glm::vec2;
#endif

// film.comp: the film's fixed point (shaders/film.glsl) of a and b, and of their sum.
struct FilmCase {
    float a;
    float b;
    uint pad0;
    uint pad1;
};
struct FilmResult {
    uvec4 fixed_a;
    uvec4 fixed_sum; // add_fixed(to_fixed(a), to_fixed(b))
};

// intersect.comp: one ray against one primitive.
DRT_CONST uint CASE_TRIANGLE = 0;
DRT_CONST uint CASE_SPHERE = 1;
DRT_CONST uint CASE_BOX = 2;
struct IntersectCase {
    vec4 origin;
    vec4 dir;
    vec4 p0; // triangle vertex 0, sphere centre (xyz) and radius (w), or a box's lo
    vec4 p1; // triangle vertex 1, or a box's hi
    vec4 p2;
    uint kind;
    float t_min;
    float t_max;
    uint pad;
};
struct IntersectResult {
    uint hit;
    float t;
    float b1;
    float b2;
};

// traverse.comp: one ray through the BVH, and through every primitive by brute force.
struct TraverseCase {
    vec4 origin; // w: t_max
    vec4 dir;
    uvec4 leaving; // x: 1 + the primitive the ray leaves (bvh.glsl's `from`), 0 for none
};
struct TraverseResult {
    uint bvh_prim; // NONE on a miss
    float bvh_t;
    uint brute_prim;
    float brute_t;
    uint occluded; // any-hit traversal's answer
    uint pad0;
    uint pad1;
    uint pad2;
};

// sampling.comp: the 2D sample of (pixel, index, dim) from the sampler of the SAMPLER constant.
struct SampleCase {
    uint pixel;
    uint index;
    uint dim;
    uint kind; // 0: next_pixel_2d, 1: next_2d, 2: next_1d, 3: raw random_2d, 4: sobol_dim1_digits, reversed
};
struct SampleResult {
    vec4 value; // xy: the sample; zw unused
};

// materials.comp: the dielectric Fresnel term.
struct FresnelCase {
    float cos_i;
    float n_i;
    float n_t;
    float pad;
};
struct FresnelResult {
    float reflectance;
    float cos_t;
    float pad0;
    float pad1;
};

// textures.comp: kind 0 samples texture `texture` at uv (srgb: decoded), kind 1 wraps texel
// index i of a row of n texels under wrap mode `mode`.
struct TextureCase {
    vec4 uv; // xy
    uint kind;
    uint texture;
    uint srgb;
    int i;
    int n;
    uint mode;
    uint pad0;
    uint pad1;
};
struct TextureResult {
    vec4 value; // kind 0: the sample; kind 1: x the wrapped index
};

// environment.comp: one environment sample from a vertex with normal n (sample_environment),
// and what environment_pdf / env_radiance say of the direction it returns.
struct EnvCase {
    vec3 n;
    uint pixel; // the Sampler's pixel and sample index (random sampler)
    uint index;
    uint pad0;
    uint pad1;
    uint pad2;
};
struct EnvResult {
    vec3 dir;
    float pdf;        // LightSample.pdf
    vec3 radiance;    // LightSample.radiance
    float pdf_eval;   // environment_pdf(n, dir)
    vec3 radiance_eval; // env_radiance(dir)
    float pad0;
};

// lights.comp: where u of the unit square lands on quad light `light` (lights.glsl,
// quad_barycentrics) of the scene.
struct QuadCase {
    vec2 u;
    uint light;
    uint pad0;
};
struct QuadResult {
    vec3 point; // on the triangle it picked, from the barycentrics it gave
    uint prim;
};

#ifdef __cplusplus
static_assert(sizeof(QuadCase) == 16);
static_assert(sizeof(QuadResult) == 16);
static_assert(sizeof(EnvCase) == 32);
static_assert(sizeof(EnvResult) == 48);
static_assert(sizeof(TextureCase) == 48);
static_assert(sizeof(IntersectCase) == 96);
static_assert(sizeof(TraverseResult) == 32);
} // namespace drt::gpu
#endif

#endif
