// layout.h — every struct, binding number and feature bit shared by the C++ host and the
// GLSL kernels, written once (after nvpro-samples' host_device.h). C++ includes it inside
// namespace drt::gpu with GLM types; GLSL includes it as is. It is longer than a file of one
// concept should be on purpose: one definition of the interface, so that no record, binding
// or constant can differ between the host and the device.
//
// Rules that keep the two sides identical under std430:
//  - vec3 is always followed by a 4-byte scalar, so each (vec3, scalar) pair fills 16 bytes;
//  - every struct's size is a multiple of 16 (static_assert'ed on the host);
//  - vec4 members sit at 16-byte offsets.
#ifndef DRT_LAYOUT_H
#define DRT_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
namespace drt::gpu {
using uint = uint32_t;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
#define DRT_CONST inline constexpr
#define DRT_FUNCTION inline constexpr
#else
#define DRT_CONST const
#define DRT_FUNCTION
#endif

// ---- Descriptor bindings (set 0) -------------------------------------------------------------
// The uniform globals; storage texel buffers, read with imageLoad, for all the read-only scene
// data, which traversal and shading fetch at indices that differ across lanes (BvhNode[],
// Triangle[], Sphere[], ...): 16-byte RGBA32UI texels read by bindings.glsl's node_at,
// stored_triangle, ... (the same bytes as the structs), and R32UI for the primitive index;
// storage buffers for what the kernels write. lavapipe loads a storage buffer at a per-lane
// index with a scalar loop over the lanes, where an image load gathers them at once (README
// "Speed").
DRT_CONST uint BINDING_GLOBALS = 0;    // uniform SceneGlobals
DRT_CONST uint BINDING_NODES = 1;      // BvhNode[], texel buffer
DRT_CONST uint BINDING_PRIM_INDEX = 2; // uint[] (R32UI texels): BVH leaf order -> primitive id
DRT_CONST uint BINDING_TRIANGLES = 3;  // Triangle[], texel buffer
DRT_CONST uint BINDING_NORMALS = 4;    // TriangleNormals[], texel buffer
DRT_CONST uint BINDING_SPHERES = 5;    // Sphere[], texel buffer
DRT_CONST uint BINDING_MATERIALS = 6;  // Material[], texel buffer
DRT_CONST uint BINDING_LIGHTS = 7;     // AreaLight[], texel buffer (emitters sampled by NEE)
DRT_CONST uint BINDING_PUNCTUAL = 8;   // PunctualLight[], texel buffer
DRT_CONST uint BINDING_ACCUM = 9;      // rgba32ui texels, ACCUM_UVEC4S_PER_PIXEL a pixel: sums, count
DRT_CONST uint BINDING_STATS = 10;     // uint[]: ray counters (see STAT_*)
DRT_CONST uint BINDING_MOTION_TRACKS = 11; // MotionTrack[] (texels): each moving node's keys
DRT_CONST uint BINDING_MOTION_KEYS = 12;   // MotionKey[] (texels): the keys of all tracks
// The environment map (shaders/environment.glsl, host/render/environment.cpp): one texel a
// map pixel (rgb radiance, w the pixel's pdf over [0,1]^2), and its cdfs as R32UI float bits.
DRT_CONST uint BINDING_ENV_TEXELS = 13; // vec4[width * height], texel buffer, row 0 at +Y
DRT_CONST uint BINDING_ENV_CDF = 14;    // float[(height + 1) + height * (width + 1)] (R32UI)
DRT_CONST uint BINDING_TEXTURES = 15;  // TextureInfo[] (texels): each glTF texture's image, sampler
DRT_CONST uint BINDING_TEXELS = 16;    // uint[] (R32UI texels): all images' RGBA8 texels, packed
DRT_CONST uint BINDING_MATERIAL_TEXTURES = 17; // MaterialTextures[] (texels), by material
// A triangle's vertex attributes, one table per kind so that none needs more texels a triangle
// than the triangle table itself (maxTexelBufferElements bounds each binding alone).
DRT_CONST uint BINDING_UVS = 18;      // TriangleCorners[] (texels), by triangle
DRT_CONST uint BINDING_COLORS = 19;   // TriangleCorners[] (texels), by triangle
DRT_CONST uint BINDING_TANGENTS = 20; // TriangleCorners[] (texels), by triangle; with normal maps
// The images' texels from SceneGlobals::texel_split on, when one binding cannot take them all
// (FEATURE_SPLIT_TEXELS); otherwise empty.
DRT_CONST uint BINDING_TEXELS_HIGH = 21; // uint[] (R32UI texels)
DRT_CONST uint BINDING_COUNT = 22;

// ---- Features: bits of the FEATURES specialization constant -----------------------------------
// A scene pays only for what it uses: the host sets a bit only when the scene needs it, and the
// shader code behind a clear bit is removed when the pipeline is created.
DRT_CONST uint FEATURE_SPHERES = 1u << 0;
DRT_CONST uint FEATURE_AREA_LIGHTS = 1u << 1;
DRT_CONST uint FEATURE_PUNCTUAL_LIGHTS = 1u << 2;
DRT_CONST uint FEATURE_METAL = 1u << 3;
DRT_CONST uint FEATURE_GLASS = 1u << 4;
DRT_CONST uint FEATURE_THIN_LENS = 1u << 5;
DRT_CONST uint FEATURE_MOTION = 1u << 6;
DRT_CONST uint FEATURE_SHADING_NORMALS = 1u << 7;
DRT_CONST uint FEATURE_ENV_MAP = 1u << 8;   // the environment is an equirectangular map (--env)
DRT_CONST uint FEATURE_ENV_LIGHT = 1u << 9; // the environment (map or uniform) emits: NEE + MIS
DRT_CONST uint FEATURE_TEXTURES = 1u << 10;    // UVs, COLOR_0; base colour, metal-rough, emissive
DRT_CONST uint FEATURE_NORMAL_MAPS = 1u << 11; // normalTexture in tangent space
DRT_CONST uint FEATURE_ALPHA = 1u << 12;       // MASK / BLEND triangles: a test in traversal
DRT_CONST uint FEATURE_SPHERE_LIGHTS = 1u << 13; // an emissive sphere: the cone sampling of it
DRT_CONST uint FEATURE_ROUGH_SPECULAR = 1u << 14; // metal or glass of roughness > 0: fuzz()
DRT_CONST uint FEATURE_EMISSION_ONLY = 1u << 15; // --max-bounces 0: nothing scatters
// At most SPHERE_LIST_MAX spheres: they stay out of the BVH and every ray tests each of them
// (bvh.glsl). A property of the flattened scene (FlatScene::spheres_listed), not of the code.
DRT_CONST uint FEATURE_SPHERE_LIST = 1u << 16;
DRT_CONST uint FEATURE_SPHERES_ONLY = 1u << 17; // spheres and no triangle: triangle code out
// The images' texels are more than TEXEL_SPLIT: the rest are in BINDING_TEXELS_HIGH. Like
// FEATURE_SPHERE_LIST, a property of the flattened scene (FlatScene::texel_split).
DRT_CONST uint FEATURE_SPLIT_TEXELS = 1u << 18;
// At most TRIANGLE_LIST_MAX triangles beside listed spheres or none: no tree at all, every ray
// tests each triangle too (bvh.glsl). A property of the flattened scene
// (FlatScene::triangles_listed).
DRT_CONST uint FEATURE_TRIANGLE_LIST = 1u << 19;
DRT_CONST uint FEATURE_QUAD_LIGHTS = 1u << 20; // a LIGHT_QUAD: its sampling and its pdf's half
// No tree (every primitive listed) and one light to sample a vertex: a vertex's shadow ray is
// traced with the path's next ray (integrate.glsl, PAIR_SHADOWS). Off with DRT_SHADOW_PAIRS=0.
DRT_CONST uint FEATURE_SHADOW_PAIRS = 1u << 21;
// The camera is orthographic (glTF `orthographic`): parallel rays along the view axis. Like
// FEATURE_EMISSION_ONLY it changes what the kernel computes, so it is never forced.
DRT_CONST uint FEATURE_ORTHOGRAPHIC = 1u << 22;
DRT_CONST uint FEATURE_COUNT = 23; // bits in use (host/render/features.cpp names each)
DRT_CONST uint SPHERE_LIST_MAX = 16;
DRT_CONST uint TRIANGLE_LIST_MAX = 8;
// The images' texels a binding takes before the rest go to BINDING_TEXELS_HIGH: 2^27, the
// maxTexelBufferElements of lavapipe and of the common desktop GPUs, so the two bindings hold
// the loader's 1 GiB of images (host/scene/limits.h). A device that allows less refuses a
// scene whose texels exceed its limit, with one line (vk/buffer.cpp).
DRT_CONST uint TEXEL_SPLIT = 1u << 27;

// Specialization constant ids.
DRT_CONST uint SPEC_FEATURES = 0;
DRT_CONST uint SPEC_SAMPLER = 1;
DRT_CONST uint SPEC_LIGHT_SAMPLES = 2; // area-light samples per diffuse hit; 0: BSDF sampling only
DRT_CONST uint SPEC_LOOP_LIMITED = 3; // 1 where loops stop after a fixed count (lavapipe)
DRT_CONST uint SPEC_MOTION_POSES = 4;  // tracks whose poses a path holds (motion.glsl)
DRT_CONST uint SPEC_STRATA_X = 5;      // the sampler's epoch: STRATA_X x STRATA_Y = spp
DRT_CONST uint SPEC_STRATA_Y = 6;      //   (host/render/sampler.h, strata_grid)
DRT_CONST uint SPEC_GUIDE_TARGETS = 7; // spheres that diffuse bounces are guided toward (guiding.glsl)
DRT_CONST uint SPEC_RENDER_COUNT = 8;  // the constants both render kernels take
DRT_CONST uint MOTION_POSES_MAX = 4;   // more tracks than this: searched per access
DRT_CONST uint GUIDE_TARGETS_MAX = 4;  // SceneGlobals::guide_spheres holds this many
// The largest epoch (log2 of STRATA) whose `sobol` points take SceneGlobals::sobol_epoch_columns:
// MAX_SPP (host/app/options.h) is 2^20.
DRT_CONST uint SOBOL_EPOCH_LOG2_MAX = 20;
DRT_CONST uint SPEC_ADAPTIVE_KERNEL = SPEC_RENDER_COUNT; // adaptive.comp: its ADAPTIVE_* mode

// Pixel samplers (--sampler), the value of the SAMPLER specialization constant.
DRT_CONST uint SAMPLER_RANDOM = 0;
DRT_CONST uint SAMPLER_REGULAR = 1;
DRT_CONST uint SAMPLER_JITTERED = 2;
DRT_CONST uint SAMPLER_SOBOL = 3;
DRT_CONST uint SAMPLER_ADAPTIVE = 4;

// Kernel workgroup size (both render kernels). 8x8 keeps neighbouring rays coherent; render.comp
// gives each eight invocations a 4 x 2 block of pixels, so the sides hold whole blocks.
DRT_CONST uint WORKGROUP_SIZE_X = 8;
DRT_CONST uint WORKGROUP_SIZE_Y = 8;
#ifdef __cplusplus
static_assert(WORKGROUP_SIZE_X % 4 == 0 && WORKGROUP_SIZE_Y % 2 == 0);
#endif

// Stack of the BVH traversal: the host refuses a tree deeper than this.
DRT_CONST uint BVH_STACK_SIZE = 64;

// Sentinel for "no light" / "no node".
DRT_CONST uint NONE = 0xffffffffu;

// Counters in the STATS buffer, zeroed before every dispatch round.
DRT_CONST uint STAT_PRIMARY_RAYS = 0;
DRT_CONST uint STAT_TOTAL_RAYS = 1;     // every ray traced, shadow rays included
DRT_CONST uint STAT_PIXELS_BEHIND = 2;  // pixels the loop limit stopped short of their samples
DRT_CONST uint STAT_PIXELS_STUCK = 3;   // ... before they finished a single one
DRT_CONST uint STAT_SAMPLES_CUT = 4;    // samples kept although the loop limit cut them short
DRT_CONST uint STAT_COUNT = 5;

// Iterations of the loop that probes lavapipe's loop limit (bindings.glsl, "lavapipe's loop
// limit"): once the limit is reached every loop runs one iteration, so a probe that runs
// fewer than this has found it. Passed in SceneGlobals.loop_probe, so the compiler cannot
// count the loop's iterations and remove it.
DRT_CONST uint LOOP_PROBE_ITERATIONS = 2;

// ---- Geometry ---------------------------------------------------------------------------------

// A BVH node, 32 bytes (tinybvh's "wald32" layout). Inner node: count == 0 and its children are
// nodes left_first and left_first + 1, stored next to each other so one index finds both.
// Leaf: count > 0 primitives starting at prim_index[left_first].
// Traversal packs a node's left_first and count into one uint (bvh.glsl node_ref): count takes
// NODE_REF_COUNT_BITS (leaves hold at most BVH_MAX_LEAF primitives) and left_first the rest,
// which bounds a tree to 2^27 nodes (flatten() refuses more; the loader's limits on triangles
// and spheres keep real scenes far below).
DRT_CONST uint NODE_REF_COUNT_BITS = 5;
DRT_CONST uint NODE_REF_COUNT_MASK = (1u << NODE_REF_COUNT_BITS) - 1u;
DRT_CONST uint BVH_MAX_LEAF = NODE_REF_COUNT_MASK;
struct BvhNode {
    vec3 lo;
    uint left_first;
    vec3 hi;
    uint count;
};

// A world-space triangle. The watertight test (Woop et al. 2013) needs the vertices themselves.
struct Triangle {
    vec3 p0;
    uint material;
    vec3 p1;
    uint light; // index into AreaLight[], NONE when the material does not emit
    vec3 p2;
    uint motion; // MotionTrack index, NONE when static
};

// Per-vertex shading normals of a triangle (w unused). Used only with FEATURE_SHADING_NORMALS.
struct TriangleNormals {
    vec4 n0;
    vec4 n1;
    vec4 n2;
};

struct Sphere {
    vec3 center;
    float radius;
    uint material;
    uint light; // index into AreaLight[], NONE when the material does not emit
    uint motion; // MotionTrack index, NONE when static
    uint pad0;
};

// Material flags. ALPHA_MASK and ALPHA_BLEND are glTF's alphaMode (OPAQUE: neither).
DRT_CONST uint MATERIAL_DOUBLE_SIDED = 1u << 0;
DRT_CONST uint MATERIAL_ALPHA_MASK = 1u << 1;
DRT_CONST uint MATERIAL_ALPHA_BLEND = 1u << 2;

struct Material {
    vec4 base_color; // rgb linear albedo, a the baseColorFactor's alpha
    vec4 emission;   // rgb emitted radiance (emissiveFactor x emissiveStrength)
    float metallic;
    float roughness;
    float transmission;
    float ior;
    uint flags;
    float alpha_cutoff; // MATERIAL_ALPHA_MASK: coverage below this is a hole
    float normal_scale; // normalTexture.scale
    uint pad2;
};

// ---- Textures (shaders/textures.glsl, host/render/textures.cpp) ---------------------------------
// Every image's texels, RGBA8 (R in the low byte: unpackUnorm4x8) one uint a texel, row after
// row, images back to back in BINDING_TEXELS; a glTF texture is its image's place there and
// its sampler's wrap modes and filter.
DRT_CONST uint TEXTURE_WRAP_REPEAT = 0;
DRT_CONST uint TEXTURE_WRAP_CLAMP = 1;
DRT_CONST uint TEXTURE_WRAP_MIRROR = 2;
DRT_CONST uint TEXTURE_WRAP_T_SHIFT = 2; // flags: wrap S in bits 0-1, wrap T in bits 2-3
DRT_CONST uint TEXTURE_NEAREST = 1u << 4; // else bilinear

struct TextureInfo {
    uint offset; // first texel in BINDING_TEXELS
    uint width;  // 0: no image (never sampled: its slots are NONE)
    uint height;
    uint flags;
};

// A material's use of a texture: uv' = (dot(u_row, (u, v, 1)), dot(v_row, (u, v, 1))) of
// TEXCOORD_<texcoord> (KHR_texture_transform's matrix), texture NONE when the slot is empty.
struct TextureSlot {
    vec3 u_row;
    uint texture;
    vec3 v_row;
    uint texcoord;
};

struct MaterialTextures {
    TextureSlot base_color;         // sRGB rgb, linear alpha
    TextureSlot metallic_roughness; // B metallic, G roughness
    TextureSlot emissive;           // sRGB
    TextureSlot normal;             // tangent space
};

// One vertex attribute of a triangle beyond position and normal, at its corners 0, 1, 2. Three
// tables of them (BINDING_UVS, _COLORS, _TANGENTS): uv = (TEXCOORD_0, TEXCOORD_1), color =
// COLOR_0 (1 when absent), tangent = world-space tangent (w: handedness; 0 when it has none).
struct TriangleCorners {
    vec4 c0;
    vec4 c1;
    vec4 c2;
};

// ---- Lights -----------------------------------------------------------------------------------

DRT_CONST uint LIGHT_TRIANGLE = 0;
DRT_CONST uint LIGHT_SPHERE = 1;
// Two emissive triangles of one material and equal area that share an edge (a glTF quad),
// sampled as one light through one continuous map of the unit square (lights.glsl), so the
// sample's 2D strata cover the quad as they would a square.
DRT_CONST uint LIGHT_QUAD = 2;

// An emitter sampled by next-event estimation. Lights are picked in proportion to power:
// cdf is the running sum of the pick probabilities, up to and including this light.
struct AreaLight {
    uint kind; // LIGHT_TRIANGLE, LIGHT_SPHERE or LIGHT_QUAD
    uint prim; // index into Triangle[] or Sphere[]; a quad's first triangle
    float pick_probability;
    float cdf;
    // LIGHT_QUAD only: the second triangle, and the corner of each (the vertex off the shared
    // edge: 0, 1 or 2) in bits 0-1 (prim's) and 2-3 (partner's).
    uint partner;
    uint corners;
    uint pad0;
    uint pad1;
};

DRT_CONST uint PUNCTUAL_POINT = 0;
DRT_CONST uint PUNCTUAL_SPOT = 1;
DRT_CONST uint PUNCTUAL_DIRECTIONAL = 2;

// KHR_lights_punctual, taken radiometrically: intensity is W/sr (point, spot) or W/m^2
// (directional). direction is the way the light shines (the node's -Z).
struct PunctualLight {
    vec3 position;
    uint kind;
    vec3 direction;
    float cos_outer;
    vec3 intensity; // colour x intensity
    float cos_inner;
    uint motion; // MotionTrack index, NONE when static
    uint pad0;
    uint pad1;
    uint pad2;
};

// ---- Motion -----------------------------------------------------------------------------------

// A moving node's pose relative to shutter_open at one time: the affine matrix as three rows
// (world = rows . (p, 1)). Between two keys the rows are interpolated linearly.
struct MotionKey {
    vec4 row0;
    vec4 row1;
    vec4 row2;
    float time;
    uint pad0;
    uint pad1;
    uint pad2;
};

// The keys of one moving node: MotionKey[first .. first + count), times non-decreasing.
struct MotionTrack {
    uint first;
    uint count;
    uint pad0;
    uint pad1;
};

// ---- Per-render constants ---------------------------------------------------------------------

struct SceneGlobals {
    vec4 camera_position; // xyz, w unused
    vec4 camera_right;    // unit world vectors of the camera frame
    vec4 camera_up;
    vec4 camera_forward; // the view axis (the camera node's -Z)
    vec4 background;     // rgb radiance of rays that leave the scene
    // Half the height of the view: on the plane at unit distance along the view axis for a
    // perspective camera (tan(yfov / 2)), in scene units for an orthographic one (ymag).
    float view_half_height;
    float aspect; // width / height of the image
    float aperture_radius;
    float focus_distance;
    float shutter_open;
    float shutter_close;
    uint width;
    uint height;
    uint num_triangles;
    uint num_spheres;
    uint num_lights;
    uint num_punctual;
    uint max_bounces;
    uint seed;
    uint camera_motion; // MotionTrack of the camera's node, NONE when it does not move
    uint loop_probe;    // LOOP_PROBE_ITERATIONS
    uint env_width;     // environment map pixels (0: no map, the background is uniform)
    uint env_height;
    float env_cos;      // the map's rotation about +Y (--env-rotate): world = R_y local
    float env_sin;
    uint texel_split;   // with FEATURE_SPLIT_TEXELS, the texels in BINDING_TEXELS (the rest: _HIGH)
    uint orthographic;  // 1: the camera is orthographic (FEATURE_ORTHOGRAPHIC decides from it)
    uint pad1;          // to a whole vec4
    uint pad2;
    // The spheres diffuse bounces are guided toward (guiding.glsl): xyz the centre, w the radius,
    // the first SPEC_GUIDE_TARGETS of them. Read by every lane alike: a uniform load, where the
    // Sphere[] table would be a gather.
    vec4 guide_spheres[GUIDE_TARGETS_MAX];
    // The `sobol` sampler's generator columns for the epoch number's bits, y's columns m to 31
    // for an epoch of 2^m samples (host/render/sobol_epochs.h; sampling.glsl, sobol_2d): column
    // m + k is sobol_epoch_columns[k / 4][k % 4]. Zero for any other spp.
    uvec4 sobol_epoch_columns[8];
};

// Push constants of a dispatch: which tile and which sample indices it adds, and where its
// film (the accumulation buffer) lies in the frame. A region render's film holds only the
// region: film_width x film_height pixels from (film_x, film_y); pixels outside it are not
// rendered. A film holding a sample range [A, B) counts its samples from count_base = A, so a
// pixel holding c samples resumes at sample A + c.
struct DispatchParams {
    uint tile_x; // the tile's first pixel, in the frame
    uint tile_y;
    uint sample_start;
    uint sample_count;
    uint keep_cut; // 1: keep a pixel's first sample even if the loop limit cuts it short
    uint count_base;
    uint film_x;
    uint film_y;
    uint film_width;
    uint film_height;
    uint pad0;
    uint pad1;
};

// The accumulation buffer (BINDING_ACCUM), ACCUM_UVEC4S_PER_PIXEL uvec4s a pixel: the sums of its
// samples' r, g and b as 128-bit unsigned fixed-point numbers (x the least significant word,
// in units of 2^-ACCUM_FRACTION_BITS), then (sample count, 0, 0, 0). Integer addition is exact
// and associative, so the sums do not depend on how the samples were split into passes, tiles
// or machines (film.glsl). A sample above ACCUM_MAX_SAMPLE (2^40, 10^12) is clamped to it, so
// 2^20 of them cannot overflow the 64 integer bits; below 2^-64 (5e-20) a sample rounds to 0.
DRT_CONST uint ACCUM_UVEC4S_PER_PIXEL = 4;
DRT_CONST uint ACCUM_FRACTION_BITS = 64;
DRT_CONST float ACCUM_MAX_SAMPLE = 1099511627776.0;

// ---- The adaptive sampler (shaders/adaptive.comp, host/adaptive.cpp) ----------------------------
// Its kernel binds the render set plus these: the lattice of one band of rows (rgb as 3 floats
// per point, and a state per point), the lists (below) and one vec4 per pixel that collects a
// pass's estimate across bands.
// The list buffer: [0] counts the points to trace next, [1-3] is the indirect dispatch that
// traces them; two lists of subdivided cells (ping-pong between levels) count at [4 + 4r] with
// their children's decide dispatch at [5 + 4r .. 7 + 4r], r = 0, 1. The points follow from
// ADAPTIVE_LIST_ITEMS (capacity: a band's points), then cells list r from
// ADAPTIVE_LIST_ITEMS + capacity + r * capacity / 4 (a level below the finest has at most a
// quarter of the band's points as cells).
DRT_CONST uint ADAPTIVE_BINDING_COLOR = BINDING_COUNT + 0u;   // float[3 * points]
DRT_CONST uint ADAPTIVE_BINDING_STATE = BINDING_COUNT + 1u;   // uint[points]: ADAPTIVE_POINT_*
DRT_CONST uint ADAPTIVE_BINDING_LIST = BINDING_COUNT + 2u;    // uint[12 + 1.5 points]
DRT_CONST uint ADAPTIVE_BINDING_SCRATCH = BINDING_COUNT + 3u; // vec4[pixels]
DRT_CONST uint ADAPTIVE_BINDING_COUNT = BINDING_COUNT + 4u;
DRT_CONST uint ADAPTIVE_LIST_ITEMS = 12;
// Where cells list r (0 or 1) keeps its count (its decide dispatch in the next three uints),
// where its cells start, and the list buffer's length in uints, for a band of `capacity` points.
DRT_FUNCTION uint adaptive_cells_count(uint r) { return 4u + 4u * r; }
DRT_FUNCTION uint adaptive_cells_start(uint r, uint capacity) {
    return ADAPTIVE_LIST_ITEMS + capacity + r * (capacity / 4u);
}
DRT_FUNCTION uint adaptive_list_length(uint capacity) { return adaptive_cells_start(2u, capacity); }

DRT_CONST uint ADAPTIVE_POINT_NONE = 0;    // not needed (yet)
DRT_CONST uint ADAPTIVE_POINT_CLAIMED = 1; // needed, on the list, not traced yet
DRT_CONST uint ADAPTIVE_POINT_DONE = 2;    // traced: its colour is valid

// What one dispatch of the adaptive kernel does (AdaptiveParams.mode). Each mode is its own
// pipeline, specialised by SPEC_ADAPTIVE_KERNEL, except that both trace modes share the trace
// pipeline (specialised as ADAPTIVE_TRACE_COARSE): lavapipe runs every branch of a kernel,
// masked, so one kernel for all modes paid for the path tracer in every dispatch.
DRT_CONST uint ADAPTIVE_TRACE_COARSE = 0; // trace the band's pixel-corner points not yet traced
DRT_CONST uint ADAPTIVE_DECIDE = 1; // cells of a level (level > 0: the children of the cells
                                    // subdivided at level - 1): subdivide? claim new points
DRT_CONST uint ADAPTIVE_TRACE_LIST = 2;   // trace the claimed points
DRT_CONST uint ADAPTIVE_RESOLVE = 3;      // add the band's area-weighted cells to the pixels
DRT_CONST uint ADAPTIVE_COMMIT = 4;       // add each pixel's pass estimate (count 1) to accum
DRT_CONST uint ADAPTIVE_ARGS = 5; // indirect dispatches: trace the claims, decide the children
                                  // (the last mode: host/adaptive.h sizes its pipelines by it)
DRT_CONST uint ADAPTIVE_WORKGROUP_SIZE = 64; // 1D dispatches: invocation = first + global id
DRT_CONST uint ADAPTIVE_MAX_DEPTH = 6;

// Push constants of the adaptive kernel. Lattice point (i, j) of a pass, 0 <= i <= S cells_x,
// 0 <= j <= S cells_y with S = 2^depth, lies at film position origin + (i, j) / S; a band holds
// the points of cell rows [band_row0, band_row0 + band_rows] (its last row is the next band's
// first).
struct AdaptiveParams {
    uint mode;
    uint first;     // the dispatch's invocations are first + gl_GlobalInvocationID.x
    uint count;     // ... up to count
    uint level;     // ADAPTIVE_DECIDE: the level of the cells (0: pixel-sized)
    uint pass;      // the sample index: keys the lattice shift and every point's Sampler
    uint depth;
    uint cells_x;   // lattice cells (pixel-sized) of the pass, per row and column
    uint cells_y;
    uint band_row0; // the band's first cell row
    uint band_rows;
    float origin_x; // film position of lattice point (0, 0), in pixels
    float origin_y;
    float threshold;
    uint pixel_row0; // ADAPTIVE_RESOLVE: the first pixel row it adds to
    uint capacity;   // lattice points a band may hold (the list buffer's layout)
    uint pad0;
};

// ---- The viewer's display kernel (shaders/display.comp) ----------------------------------------
// It reads the render kernels' accumulation buffer (BINDING_ACCUM's layout) at its own
// binding DISPLAY_BINDING_ACCUM and writes one 8-bit RGBA pixel per uint, in the swapchain's
// byte order, to DISPLAY_BINDING_PIXELS. DISPLAY_BINDING_PREVIEW is a low-resolution
// accumulation shown where the full one has no sample yet.
DRT_CONST uint DISPLAY_BINDING_ACCUM = 0;
DRT_CONST uint DISPLAY_BINDING_PIXELS = 1;
DRT_CONST uint DISPLAY_BINDING_PREVIEW = 2;
DRT_CONST uint DISPLAY_BINDING_COUNT = 3;

struct DisplayParams {
    uint width;
    uint height;
    float scale;  // 2^exposure, computed on the host exactly as image_io.cpp's to_srgb8 does
    uint swap_rb; // 1: bytes B, G, R, A (B8G8R8A8 swapchains); 0: R, G, B, A
    uint preview_width;
    uint preview_height;
    uint preview_divisor; // pixel (x, y) is preview pixel (x, y) / divisor; 0: no preview
    uint pad0;
};

// ---- Texel strides ------------------------------------------------------------------------------
// The records read through texel buffers, in 16-byte texels each (bindings.glsl's readers).
DRT_CONST uint NODE_TEXELS = 2;
DRT_CONST uint TRIANGLE_TEXELS = 3;
DRT_CONST uint NORMALS_TEXELS = 3;
DRT_CONST uint SPHERE_TEXELS = 2;
DRT_CONST uint MATERIAL_TEXELS = 4;
DRT_CONST uint AREA_LIGHT_TEXELS = 2;
DRT_CONST uint PUNCTUAL_TEXELS = 4;
DRT_CONST uint TRACK_TEXELS = 1;
DRT_CONST uint KEY_TEXELS = 4;
DRT_CONST uint TEXTURE_INFO_TEXELS = 1;
DRT_CONST uint MATERIAL_TEXTURES_TEXELS = 8;
DRT_CONST uint SLOT_TEXELS = 2;
DRT_CONST uint CORNER_TEXELS = 3;
DRT_CONST uint ENV_TEXELS = 1;

#ifdef __cplusplus
static_assert(sizeof(BvhNode) == 16 * NODE_TEXELS);
static_assert(sizeof(Triangle) == 16 * TRIANGLE_TEXELS);
static_assert(sizeof(TriangleNormals) == 16 * NORMALS_TEXELS);
static_assert(sizeof(Sphere) == 16 * SPHERE_TEXELS);
static_assert(sizeof(Material) == 16 * MATERIAL_TEXELS);
static_assert(sizeof(AreaLight) == 16 * AREA_LIGHT_TEXELS);
static_assert(sizeof(PunctualLight) == 16 * PUNCTUAL_TEXELS);
static_assert(sizeof(MotionTrack) == 16 * TRACK_TEXELS);
static_assert(sizeof(MotionKey) == 16 * KEY_TEXELS);
static_assert(sizeof(TextureInfo) == 16 * TEXTURE_INFO_TEXELS);
static_assert(sizeof(TextureSlot) == 16 * SLOT_TEXELS);
static_assert(sizeof(MaterialTextures) == 16 * MATERIAL_TEXTURES_TEXELS);
static_assert(sizeof(TriangleCorners) == 16 * CORNER_TEXELS);
static_assert(GUIDE_TARGETS_MAX == 4, "shaders/guiding.glsl writes out one cone a target");
static_assert(FEATURE_COUNT <= 32 && (FEATURE_ORTHOGRAPHIC >> (FEATURE_COUNT - 1)) == 1u);
// Offsets: the texel readers in bindings.glsl and std430/std140 expect exactly these.
#define DRT_AT(type, member, offset) static_assert(offsetof(type, member) == offset)
DRT_AT(BvhNode, lo, 0); DRT_AT(BvhNode, left_first, 12); DRT_AT(BvhNode, hi, 16);
DRT_AT(BvhNode, count, 28);
DRT_AT(Triangle, p0, 0); DRT_AT(Triangle, material, 12); DRT_AT(Triangle, p1, 16);
DRT_AT(Triangle, light, 28); DRT_AT(Triangle, p2, 32); DRT_AT(Triangle, motion, 44);
DRT_AT(TriangleNormals, n0, 0); DRT_AT(TriangleNormals, n1, 16); DRT_AT(TriangleNormals, n2, 32);
DRT_AT(Sphere, center, 0); DRT_AT(Sphere, radius, 12); DRT_AT(Sphere, material, 16);
DRT_AT(Sphere, light, 20); DRT_AT(Sphere, motion, 24);
DRT_AT(Material, base_color, 0); DRT_AT(Material, emission, 16); DRT_AT(Material, metallic, 32);
DRT_AT(Material, roughness, 36); DRT_AT(Material, transmission, 40); DRT_AT(Material, ior, 44);
DRT_AT(Material, flags, 48); DRT_AT(Material, alpha_cutoff, 52); DRT_AT(Material, normal_scale, 56);
DRT_AT(TextureSlot, texture, 12); DRT_AT(TextureSlot, texcoord, 28);
DRT_AT(AreaLight, kind, 0); DRT_AT(AreaLight, prim, 4); DRT_AT(AreaLight, pick_probability, 8);
DRT_AT(AreaLight, cdf, 12); DRT_AT(AreaLight, partner, 16); DRT_AT(AreaLight, corners, 20);
DRT_AT(PunctualLight, position, 0); DRT_AT(PunctualLight, kind, 12);
DRT_AT(PunctualLight, direction, 16); DRT_AT(PunctualLight, cos_outer, 28);
DRT_AT(PunctualLight, intensity, 32); DRT_AT(PunctualLight, cos_inner, 44);
DRT_AT(PunctualLight, motion, 48);
DRT_AT(MotionKey, row0, 0); DRT_AT(MotionKey, row1, 16); DRT_AT(MotionKey, row2, 32);
DRT_AT(MotionKey, time, 48);
DRT_AT(MotionTrack, first, 0); DRT_AT(MotionTrack, count, 4);
DRT_AT(SceneGlobals, camera_position, 0); DRT_AT(SceneGlobals, background, 64);
DRT_AT(SceneGlobals, view_half_height, 80); DRT_AT(SceneGlobals, width, 104);
DRT_AT(SceneGlobals, seed, 132); DRT_AT(SceneGlobals, loop_probe, 140);
DRT_AT(SceneGlobals, env_width, 144); DRT_AT(SceneGlobals, env_cos, 152);
DRT_AT(SceneGlobals, guide_spheres, 176); DRT_AT(SceneGlobals, sobol_epoch_columns, 240);
DRT_AT(DispatchParams, sample_start, 8); DRT_AT(DispatchParams, keep_cut, 16);
DRT_AT(DispatchParams, count_base, 20); DRT_AT(DispatchParams, film_width, 32);
DRT_AT(AdaptiveParams, threshold, 48); DRT_AT(AdaptiveParams, capacity, 56);
DRT_AT(DisplayParams, scale, 8); DRT_AT(DisplayParams, preview_divisor, 24);
#undef DRT_AT
static_assert(sizeof(DisplayParams) == 32);
static_assert(sizeof(BvhNode) == 32);
static_assert(sizeof(Triangle) == 48);
static_assert(sizeof(TriangleNormals) == 48);
static_assert(sizeof(Sphere) == 32);
static_assert(sizeof(Material) == 64);
static_assert(sizeof(AreaLight) == 32);
static_assert(sizeof(PunctualLight) == 64);
static_assert(sizeof(MotionKey) == 64);
static_assert(sizeof(MotionTrack) == 16);
static_assert(sizeof(SceneGlobals) % 16 == 0);
static_assert(sizeof(DispatchParams) == 48);
static_assert(sizeof(AdaptiveParams) == 64);
} // namespace drt::gpu
#endif

#endif // DRT_LAYOUT_H
