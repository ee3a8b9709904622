// sampling.glsl — every sampler of drt. A Sampler hands out the dimensions of one sample
// (pixel position, lens, time, light, BSDF, ...) in a fixed order; what it returns is a pure
// function of (pixel, sample index, dimension, seed).
//  - random:   independent uniform numbers (Shirley 10.11.1, "random sampling");
//  - regular:  pixel positions on the n x n grid ((p + 0.5)/n, (q + 0.5)/n); other dimensions
//              stratified as for jittered, so only the pixel pattern differs;
//  - jittered: every 2D dimension pair is stratified into STRATA_X x STRATA_Y cells, one
//              point per cell (Shirley 10.11.1), placed correlated multi-jittered (Kensler
//              2013) so each dimension alone is stratified too. The cell of sample s is a per-pixel,
//              per-dimension random permutation of s (Kensler, "Correlated Multi-Jittered
//              Sampling", 2013), so frames that add a few samples at a time still visit each
//              cell once per STRATA samples, and the light / lens / time cells are shuffled
//              relative to the pixel cells (the course notes' warning about correlation).
//  - sobol:    a scrambled (0,2)-sequence per dimension pair, its index permuted per pixel and
//              pair within each epoch of STRATA samples (as pbrt-v4's PaddedSobolSampler
//              does). A power-of-two epoch is a (0,m,2)-net in Kensler's correlated layout,
//              built of two Sobol' nets of half the digits, and epochs add up to larger nets;
//              the digits take hashed Owen scrambles (Burley, "Practical Hash-based Owen
//              Scrambling", JCGT 2020) by blocks. Other epochs take Sobol's own sequence.
// Warps and geometric samplers (disk, ball, hemisphere, triangle, cone) follow at the end.
#ifndef DRT_SAMPLING_GLSL
#define DRT_SAMPLING_GLSL

#include "bindings.glsl"
#include "rng.glsl"

#ifndef PI
#define PI 3.14159265358979323846
#endif

// The largest float below 1: every sampler returns numbers in [0, ONE_MINUS_EPSILON].
const float ONE_MINUS_EPSILON = 0.99999994;

// SAMPLER, STRATA_X and STRATA_Y (bindings.glsl) are specialization constants: the kernel is
// built for one sampler and one epoch of STRATA = STRATA_X * STRATA_Y samples (the render's
// spp). So every division and remainder by the strata below is by a constant, which LLVM turns
// into shifts (a power of two) or a multiply and shift, where x86 has no vector integer
// division for one known only at run time; and permute()'s cycle walk is no loop for a
// power-of-two epoch. Against the same divisions read from the globals: 0.65x the time of
// tools/race's furnace with jittered, the same samples (README "Speed").
const uint STRATA = STRATA_X * STRATA_Y;
// sobol's epoch is a correlated net (sobol_2d) when it is a power of two.
const bool SOBOL_CORRELATED = (STRATA & (STRATA - 1u)) == 0u
                              && STRATA <= (1u << SOBOL_EPOCH_LOG2_MAX);

struct Sampler {
    uint pixel;   // linear pixel index
    uint index;   // sample index s within the pixel
    uint dim;     // next dimension (each 1D or 2D request consumes one)
    uint seed;
    uint epoch_y; // sobol: y's digits from the epoch number (sobol_epoch_digits), else 0
};

uint sobol_epoch_digits(uint index);

Sampler make_sampler(uint pixel, uint index, uint seed) {
    return Sampler(pixel, index, 0u, seed, SAMPLER == SAMPLER_SOBOL ? sobol_epoch_digits(index) : 0u);
}

// One round of Kensler's hash (2013, listing 3) on the bits of mask w: a bijection of [0, w].
uint permute_round(uint i, uint w, uint p) {
    i ^= p;
    i *= 0xe170893du;
    i ^= p >> 16u;
    i ^= (i & w) >> 4u;
    i ^= p >> 8u;
    i *= 0x0929eb3fu;
    i ^= p >> 23u;
    i ^= (i & w) >> 1u;
    i *= 1u | p >> 27u;
    i *= 0x6935fa69u;
    i ^= (i & w) >> 11u;
    i *= 0x74dcb303u;
    i ^= (i & w) >> 2u;
    i *= 0x9e501cc3u;
    i ^= (i & w) >> 2u;
    i *= 0xc860a3dfu;
    i &= w;
    i ^= i >> 5u;
    return i;
}

// Kensler 2013, listing 3: a hashed bijection of [0, l) selected by p, l <= 2^20. Cycle-walks
// inside the next power of two, so it terminates; l is one of the strata, a constant, so for a
// power of two the walk, one round, is no loop at all. The final rotation adds 20 bits of p
// where Kensler adds all 32 (the bits the sampler has given since it did so).
uint permute(uint i, uint l, uint p) {
    if (l <= 1u) return 0u;
    uint w = l - 1u;
    w |= w >> 1u;
    w |= w >> 2u;
    w |= w >> 4u;
    w |= w >> 8u;
    w |= w >> 16u;
    if ((l & w) == 0u) {
        i = permute_round(i, w, p);
    } else {
        do {
            i = permute_round(i, w, p);
        } while (i >= l);
    }
    return (i + (p >> 12u)) % l;
}

vec2 random_2d(Sampler s) { return uint_to_unit(pcg4d(uvec4(s.pixel, s.index, s.dim, s.seed)).xy); }

// The jittered cell of sample s in dimension pair `dim`: samples are grouped in epochs of
// STRATA; within an epoch the cells are visited in a permuted order. `keys` are the epoch's
// hashes in this dimension pair: x picks that order, y and z jittered_2d's sub-cell orders (one
// hash for the three: pcg4d's four outputs are independent, Jarzynski & Olano 2020).
uint stratum(Sampler s, out uvec4 keys) {
    uint epoch = s.index / STRATA;
    keys = pcg4d(uvec4(s.pixel, s.dim, s.seed, epoch ^ 0x5bd1e995u));
    return permute(s.index % STRATA, STRATA, keys.x);
}

// Correlated multi-jittered (Kensler 2013, listing 4): the epoch's samples take the
// STRATA_X x STRATA_Y cells in a permuted order (stratum), and within its cell a sample sits in
// the sub-column that a permutation of its row gives and the sub-row that a permutation of its
// column gives. So the samples are stratified in 2D and also in each dimension alone, into
// STRATA intervals ("n-rooks"), where plain jittered samples share a column's 1/STRATA_X of x:
// what a soft shadow's edge, which varies along one direction, needs (tools/race, penumbra).
vec2 jittered_2d(Sampler s) {
    uvec4 keys;
    uint cell = stratum(s, keys);
    uint m = STRATA_X;
    uint n = STRATA_Y;
    uvec2 c = uvec2(cell % m, cell / m);
    uint sx = permute(c.x, m, keys.y);
    uint sy = permute(c.y, n, keys.z);
    vec2 j = random_2d(s);
    return vec2((float(c.x) + (float(sy) + j.x) / float(n)) / float(m),
                (float(c.y) + (float(sx) + j.y) / float(m)) / float(n));
}

// 1D stratified: STRATA intervals, one sample in each per epoch.
float jittered_1d(Sampler s) {
    uvec4 keys;
    return (float(stratum(s, keys)) + random_2d(s).x) / float(STRATA);
}

vec2 regular_2d(Sampler s) {
    uint cell = s.index % STRATA; // the grid in order: the same points every epoch
    uvec2 c = uvec2(cell % STRATA_X, cell / STRATA_X);
    return (vec2(c) + 0.5) / vec2(STRATA_X, STRATA_Y);
}

// ---- Owen-scrambled Sobol (Burley 2020) ----------------------------------------------------

// Second Sobol dimension: direction numbers of the primitive polynomial x + 1, whose generator
// matrix is the Pascal matrix mod 2 (v_k = 2^(31-k) combined by m_k = 2 m_{k-1} xor m_{k-1}).
// By Lucas' theorem C(k, m) is odd exactly when m's bits are a subset of k's, so output bit
// 31 - m is the xor of the index bits k that contain m: a superset sum over the five bit
// positions, one shift-and-mask step each. Returned before the reversal to 31 - m, in the
// index's digit order, which is the order the scramble below works in. The same bits, reversed,
// as the loop over the index's set bits (Joe & Kuo's construction), without its 32 masked
// iterations on lavapipe (tests/shaders/test_sampling.cpp,
// SobolSecondDimensionMatchesTheRecurrence).
uint sobol_dim1_digits(uint index) {
    uint x = index;
    x ^= (x >> 1u) & 0x55555555u;
    x ^= (x >> 2u) & 0x33333333u;
    x ^= (x >> 4u) & 0x0f0f0f0fu;
    x ^= (x >> 8u) & 0x00ff00ffu;
    x ^= (x >> 16u) & 0x0000ffffu;
    return x;
}

// Laine-Karras style hash that mixes only towards higher bits: on a point's digits in reversed
// order, most significant last, it is an Owen scramble, a nested uniform scramble (Burley 2020,
// section 3, improved constants from his listing).
uint laine_karras_permutation(uint x, uint seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// Each dimension pair draws its own Sobol points; which point a sample takes is a hashed
// permutation of its index within its epoch (pbrt-v4's PaddedSobolSampler does the same), so
// the epoch's set of indices, and with it the (0,2)-net of a power-of-two epoch, is kept, while
// the pairs are paired with one another at random. Burley's shuffle, a nested uniform scramble
// of the index, keeps an index's low bits with its high ones, so it ties samples together in
// every pair at once: the indices 2m and 2m + 1 stay neighbours in every pair's shuffled
// order, and neighbouring Sobol points lie in opposite quadrants, so those two samples sit in
// opposite quadrants of the pixel, the lens and every bounce together. That cost 9 % of relMSE
// on tools/race's dof and checker scenes (8 seeds each), where the pixel's samples are
// otherwise as good as jittered's (tests/shaders/test_sampling.cpp,
// SobolTiesNoSamplesAcrossDimensionPairs).
//
// An epoch of 2^m samples (STRATA a power of two) is a (0,m,2)-net laid out as Kensler's
// correlated multi-jitter: the index i = hi 2^a + lo (a = m / 2, b = m - a) gives x's 2^a
// columns from lo and its sub-column from hi (van der Corput: x's digits are i's bits), and y's
// 2^b rows from Sobol' dimension 1 of hi, its sub-row from that of lo. So every cell of a row
// takes the same sub-column and every cell of a column the same sub-row, which on an edge
// within the pair (a silhouette in the pixel, a shadow's edge across a light) is worth 11-29 %
// of squared error over the same net with its sub-cells drawn apart, as Owen's scramble of
// Sobol's own net draws them, and 6-20 % over Kensler's jittered points at 16 to 1024 samples
// (tools/edge_samplers.py). The epoch number's bits add y's columns that make every 2^k
// samples for k >= m a (0,k,2)-net, so epochs accumulate as Sobol's do (tools/sobol_epochs.py
// finds them; the host passes the render's in SceneGlobals, read from the uniform buffer by
// every lane alike, and only past the first epoch). The digits take two nested scrambles
// (Burley's hash, independent per pixel and pair): the sub-cell digits one of their own, apart
// from the cell's, so the correlation survives; the cell digits and those below the epoch's
// (the jitter within a sub-cell, and the later epochs' digits) one on every digit above. Both
// keep the nets, and each point is uniform.
uint sobol_block_scramble(uint digits, uint top, uint m, uvec2 seeds) {
    uint sub_mask = ((1u << m) - 1u) & ~((1u << top) - 1u);
    return (laine_karras_permutation(digits, seeds.x) & ~sub_mask)
         | ((laine_karras_permutation(digits >> top, seeds.y) << top) & sub_mask);
}

// y's digits from the bits of the sample's epoch number: the xor of their generator columns.
// Computed once a sample, in make_sampler: in sobol_2d, inlined at every dimension's call, the
// loop (which a render of one epoch never enters) made tools/race's furnace 1.24x slower.
uint sobol_epoch_digits(uint index) {
    uint digits = 0u;
    if (SOBOL_CORRELATED)
        for (uint k = 0u, e = index / STRATA; e != 0u; ++k, e >>= 1u)
            if ((e & 1u) != 0u) digits ^= globals_ubo.sobol_epoch_columns[k >> 2u][k & 3u];
    return digits;
}

// The sample's index within the epoch (permuted), its epoch, and the dimension pair's four
// scramble seeds (x's cell-and-rest and sub-cell ones, then y's).
struct SobolIndex {
    uint within;
    uint epoch;
    uvec4 seeds;
};

SobolIndex sobol_index(Sampler s) {
    uint key = hash4(s.pixel, s.dim, s.seed, 0x68bc21ebu);
    return SobolIndex(permute(s.index % STRATA, STRATA, key), s.index / STRATA,
                      pcg4d(uvec4(key, 1u, 0u, 0u)));
}

// x's scrambled digits: van der Corput's, whose digits are the index's own (the epoch's
// above the epoch's m), for both layouts of sobol_2d.
uint sobol_x_digits(SobolIndex i) {
    if (SOBOL_CORRELATED) {
        uint m = uint(findMSB(STRATA));
        return sobol_block_scramble(i.within | (i.epoch << m), m / 2u, m, i.seeds.xy);
    }
    return laine_karras_permutation(i.epoch * STRATA + i.within, i.seeds.x);
}

// x alone (next_1d): the same number as sobol_2d's x, without y's work.
float sobol_1d(Sampler s) {
    return uint_to_unit(bitfieldReverse(sobol_x_digits(sobol_index(s))));
}

vec2 sobol_2d(Sampler s) {
    SobolIndex i = sobol_index(s);
    // The points' digits in the index's order, most significant first (bit 0).
    uint y;
    if (SOBOL_CORRELATED) {
        uint m = uint(findMSB(STRATA));
        uint a = m / 2u;
        uint b = m - a;
        uint lo = i.within & ((1u << a) - 1u);
        uint hi = i.within >> a;
        y = (sobol_dim1_digits(hi) | (sobol_dim1_digits(lo) << b)) ^ s.epoch_y;
        y = sobol_block_scramble(y, b, m, i.seeds.zw);
    } else {
        // Any other epoch: Sobol's own sequence, Owen-scrambled as a whole (Burley 2020).
        y = laine_karras_permutation(sobol_dim1_digits(i.epoch * STRATA + i.within), i.seeds.z);
    }
    return uint_to_unit(bitfieldReverse(uvec2(sobol_x_digits(i), y)));
}

// The next 2D sample of a dimension that is stratified with the pixel sampler.
vec2 next_2d(inout Sampler s) {
    vec2 u;
    if (SAMPLER == SAMPLER_RANDOM) {
        u = random_2d(s);
    } else if (SAMPLER == SAMPLER_SOBOL) {
        u = sobol_2d(s);
    } else {
        u = jittered_2d(s);
    }
    s.dim++;
    return u;
}

// The pixel position within the pixel, in [0, 1)^2: the one dimension where regular differs.
vec2 next_pixel_2d(inout Sampler s) {
    if (SAMPLER == SAMPLER_REGULAR) {
        vec2 u = regular_2d(s);
        s.dim++;
        return u;
    }
    return next_2d(s);
}

// The next 1D sample (time, lobe choice, roulette): stratified in STRATA intervals for
// jittered and regular, the first Sobol dimension for sobol.
float next_1d(inout Sampler s) {
    float u;
    if (SAMPLER == SAMPLER_RANDOM) {
        u = random_2d(s).x;
    } else if (SAMPLER == SAMPLER_SOBOL) {
        u = sobol_1d(s);
    } else {
        u = jittered_1d(s);
    }
    s.dim++;
    return u;
}

// ---- Warps ---------------------------------------------------------------------------------

// Concentric map of the unit square to the unit disk (Shirley & Chiu 1997; Suffern 6.5), in
// polar form: the point r (cos theta, sin theta), r signed.
vec2 concentric_polar(vec2 u) {
    vec2 o = 2.0 * u - 1.0;
    if (o.x == 0.0 && o.y == 0.0) return vec2(0.0);
    if (abs(o.x) > abs(o.y)) return vec2(o.x, (PI / 4.0) * (o.y / o.x));
    return vec2(o.y, (PI / 2.0) - (PI / 4.0) * (o.x / o.y));
}

vec2 concentric_disk(vec2 u) {
    vec2 p = concentric_polar(u);
    return p.x * vec2(cos(p.y), sin(p.y));
}

// Uniform point in the unit ball from 3 numbers: direction uniform on the sphere, radius
// u^(1/3) (the ball's volume grows as r^3).
vec3 uniform_ball(vec2 u, float w) {
    float z = 1.0 - 2.0 * u.x;
    float r = sqrt(max(0.0, 1.0 - z * z));
    float phi = 2.0 * PI * u.y;
    return pow(w, 1.0 / 3.0) * vec3(r * cos(phi), r * sin(phi), z);
}

// Orthonormal basis around unit n (Duff et al., "Building an Orthonormal Basis, Revisited",
// JCGT 2017).
void onb(vec3 n, out vec3 t, out vec3 b) {
    float sgn = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (sgn + n.z);
    float c = n.x * n.y * a;
    t = vec3(1.0 + sgn * n.x * n.x * a, sgn * c, -sgn * n.x);
    b = vec3(c, sgn + n.y * n.y * a, -n.y);
}

// The direction d.x t + d.y b + z axis in the frame of axis (onb), normalised: the last step
// of every warp to directions about an axis below.
vec3 about_axis(vec3 axis, vec2 d, float z) {
    vec3 t, b;
    onb(axis, t, b);
    return normalize(d.x * t + d.y * b + z * axis);
}

// Cosine-weighted direction about n (Malley's method: disk point lifted to the hemisphere);
// pdf = cos(theta) / pi.
vec3 cosine_hemisphere(vec3 n, vec2 u) {
    vec2 d = concentric_disk(u);
    return about_axis(n, d, sqrt(max(0.0, 1.0 - dot(d, d))));
}

// Uniform point on a triangle as barycentrics (b1, b2) (pbrt-v3 13.6.5): b0 = 1 - b1 - b2.
vec2 uniform_triangle(vec2 u) {
    float su = sqrt(u.x);
    return vec2(1.0 - su, u.y * su);
}

// 1 - cos(theta_max) of the cone a sphere subtends, without cancellation for small spheres.
float one_minus_cos_cone(float sin2_max) {
    return sin2_max / (1.0 + sqrt(max(0.0, 1.0 - sin2_max)));
}

// Uniform direction in the cone of half-angle acos(cos_max) about axis (pbrt-v3 13.6.4);
// pdf = 1 / (2 pi (1 - cos_max)).
vec3 uniform_cone(vec3 axis, float cos_max, vec2 u) {
    float cos_t = (1.0 - u.x) + u.x * cos_max;
    float sin_t = sqrt(max(0.0, 1.0 - cos_t * cos_t));
    float phi = 2.0 * PI * u.y;
    return about_axis(axis, sin_t * vec2(cos(phi), sin(phi)), cos_t);
}

// Uniform direction on the unit sphere.
vec3 uniform_sphere(vec2 u) {
    float z = 1.0 - 2.0 * u.x;
    float r = sqrt(max(0.0, 1.0 - z * z));
    float phi = 2.0 * PI * u.y;
    return vec3(r * cos(phi), r * sin(phi), z);
}

#endif
