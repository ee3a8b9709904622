// bvh.glsl — stack-based traversal of the BVH that host/render/bvh.cpp builds (node layout in
// layout.h): closest hit for paths, any hit for shadow rays, a lane's two rays of each kind in
// one call where the path tracer pairs them (trace_pair). Both children of an inner node
// are tested and the nearer visited first; the farther waits on the stack only if its box is
// hit before the current closest t. A few spheres (FEATURE_SPHERE_LIST) stay out of the tree and
// are tested one by one before it: a leaf that may hold either kind runs both tests on lavapipe.
#ifndef DRT_BVH_GLSL
#define DRT_BVH_GLSL

#include "bindings.glsl"
#include "intersect.glsl"
#include "motion.glsl"
#include "sampling.glsl"
#include "textures.glsl"

struct Hit {
    float t;
    uint prim; // < num_triangles: triangle; else sphere (prim - num_triangles)
    vec2 bary; // triangle barycentrics of p1, p2
};

// Tests primitive `prim` and shortens hit.t when it is nearer. `from` is the primitive the ray
// leaves (NONE for camera rays): a flat triangle cannot be met again by a ray leaving it, and a
// ray leaving a sphere meets it again only at the far root, and only going inwards. Skipping
// those roots makes leaving a surface exact whatever the rounding of the ray origin. A triangle
// whose material has an alpha mode is tested for a hole at the hit (HAS_ALPHA). `to` is
// the light a shadow ray aims at (NONE otherwise): it cannot hide its own sampled point, and
// far from the origin the rounded end of the ray may lie just past it.
bool intersect_triangle_prim(Ray ray, RayShear sh, uint prim, Triangle tri, uint from, uint to,
                             inout Hit hit) {
    if (prim == to || prim == from) return false;
    vec2 bary;
    float t;
    if (!intersect_triangle(ray.origin, sh, tri.p0, tri.p1, tri.p2, 0.0, hit.t, t, bary))
        return false;
    // MASK and BLEND triangles may let the ray through here (textures.glsl).
    if (HAS_ALPHA && alpha_hole(tri.material, prim, bary, ray.origin, ray.dir)) return false;
    hit.t = t;
    hit.prim = prim;
    hit.bary = bary;
    return true;
}

bool intersect_sphere_prim(Ray ray, uint prim, Sphere s, uint from, uint to, inout Hit hit) {
    if (prim == to) return false;
    bool leaving = prim == from;
    if (leaving && dot(ray.dir, ray.origin - s.center) >= 0.0) return false; // outwards
    float t;
    if (!intersect_sphere(ray.origin, ray.dir, s.center, s.radius, 0.0, hit.t, leaving, t))
        return false;
    // A BLEND sphere passes the ray at each crossing on a coin of its own (textures.glsl):
    // through the first one, the second, the far root beyond it if there is one, may still
    // stop it. An opaque sphere costs one look at its material.
    if (HAS_ALPHA && sphere_alpha_hole(s.material, prim, false, ray.origin, ray.dir)) {
        float t_second;
        if (!intersect_sphere(ray.origin, ray.dir, s.center, s.radius, t, hit.t, true,
                              t_second) ||
            sphere_alpha_hole(s.material, prim, true, ray.origin, ray.dir))
            return false;
        t = t_second;
    }
    hit.t = t;
    hit.prim = prim;
    hit.bary = vec2(0.0);
    return true;
}

// Any primitive, of the kind its id says.
bool intersect_prim(Ray ray, RayShear sh, uint prim, uint from, uint to, inout Hit hit) {
    if (!HAS_SPHERES || (HAS_TRIANGLES && prim < globals.num_triangles))
        return intersect_triangle_prim(ray, sh, prim, triangle_at(prim, ray.time), from, to, hit);
    return intersect_sphere_prim(ray, prim, sphere_at(prim - globals.num_triangles, ray.time),
                                 from, to, hit);
}

// A node as traversal carries it: left_first and count packed in one uint (layout.h,
// NODE_REF_*), known from its parent's fetch, so visiting a node costs no fetch of its own.
uint node_ref(BvhNode n) { return (n.left_first << NODE_REF_COUNT_BITS) | n.count; }

// A ray to trace: it may hit what lies in (0, t_max) but `from`, the primitive it leaves (NONE:
// the camera), and `to`, the light a shadow ray aims at (NONE otherwise).
struct TraceRay {
    Ray ray;
    float t_max;
    uint from;
    uint to;
};

// The nearest hit in the tree before hit.t, into hit; or, with any_hit, whether the tree holds
// anything before it at all. `root` is node 0, fetched once for the lane's rays.
bool walk_tree(Ray ray, RayShear sh, uint from, uint to, bool any_hit, BvhNode root,
               inout Hit hit) {
    vec3 inv_dir = safe_inverse(ray.dir);
    if (intersect_box(ray.origin, inv_dir, root.lo, root.hi, hit.t) == BOX_MISSED) return false;

    // "While-while" (Aila & Laine 2009): descend through inner nodes until the ray stands at a
    // leaf, then test the leaf. On SIMD hardware and on lavapipe, whose lanes run both sides of
    // every branch, this keeps a subgroup's lanes testing leaves together instead of paying
    // for a masked leaf loop at every step. The loops test at the bottom (bindings.glsl,
    // "Loops on lavapipe"). ref 0 means nothing is left: node 0 is the root, never a child, so
    // no other reference is 0 (and the root's is not: a leaf root has count > 0, an inner
    // root has children from node 1).
    // One slot more than the deepest tree needs: the push below stores unconditionally at sp,
    // which is then one above the top (a free slot) whenever it is not a real push.
    uint stack[BVH_STACK_SIZE + 1u];
    uint sp = 0u;
    uint ref = node_ref(root);
    do {
        if ((ref & NODE_REF_COUNT_MASK) == 0u) do {
            uint first = ref >> NODE_REF_COUNT_BITS;
            BvhNode n0 = node_at(first);
            BvhNode n1 = node_at(first + 1u);
            float d0 = intersect_box(ray.origin, inv_dir, n0.lo, n0.hi, hit.t);
            float d1 = intersect_box(ray.origin, inv_dir, n1.lo, n1.hi, hit.t);
            // Nearer child next, the farther one pushed when it is hit too, or a pop when
            // neither is. Written with selects and an unconditional store: on lavapipe a store
            // under a data-dependent condition is a branch per lane, a select is one blend.
            // The order also makes `missed` (the nearer one missed) mean both missed: any-hit
            // rays need it as much (without it they skip a hit second child: measured once,
            // 0.77x the time for a displaced image 35 % too bright).
            bool swap = d0 > d1;
            float near = swap ? d1 : d0;
            float far = swap ? d0 : d1;
            uint r_near = swap ? node_ref(n1) : node_ref(n0);
            uint r_far = swap ? node_ref(n0) : node_ref(n1);
            bool missed = near == BOX_MISSED;
            uint top = sp > 0u ? stack[max(sp, 1u) - 1u] : 0u; // the read stays in bounds
            stack[min(sp, BVH_STACK_SIZE)] = r_far;
            ref = missed ? top : r_near;
            sp = missed ? max(sp, 1u) - 1u : (far != BOX_MISSED ? sp + 1u : sp);
        } while ((ref & NODE_REF_COUNT_MASK) == 0u && ref != 0u);
        uint first = ref >> NODE_REF_COUNT_BITS;
        uint count = ref & NODE_REF_COUNT_MASK; // 0 when nothing is left
        if (count > 0u) {
            uint i = 0u;
            do {
                // With the spheres listed, or none, the tree holds triangles alone, numbered
                // in leaf order (host/render/flatten.cpp): no index to read.
                uint prim = TREE_OF_TRIANGLES ? first + i : prim_at(first + i);
                if ((SPHERE_LIST ? intersect_triangle_prim(ray, sh, prim,
                                                           triangle_at(prim, ray.time), from, to,
                                                           hit)
                                 : intersect_prim(ray, sh, prim, from, to, hit)) &&
                    any_hit)
                    return true;
            } while (++i < count);
        }
        ref = sp > 0u ? stack[max(sp, 1u) - 1u] : 0u;
        sp = max(sp, 1u) - 1u;
    } while (ref != 0u);
    return hit.prim != NONE;
}

// A lane's shadow ray (any hit: `blocked`) and its path's next ray (nearest hit: `hit`), each
// optional (`shadow`, `path`). A path vertex's shadow ray and the ray to its next vertex are
// both known once it is shaded, and the few primitives listed outside the tree (SPHERE_LIST,
// TRIANGLE_LIST) are read once for the two rays: where they are all there is, the path tracer
// passes both (integrate.glsl, PAIR_SHADOWS). Through a tree each kind of ray goes on its own,
// the shadow rays first. Run through one loop instead, a lane's second ray begun as soon as its
// first was done, the rays still waited on the other lanes at every leaf, and the loop cost
// more than it saved (docs/speed-history.md, "How much of a loop iteration the lanes use").
void trace_pair(bool shadow, TraceRay sr, bool path, TraceRay pr, out bool blocked,
                out Hit hit) {
    blocked = false;
    hit = Hit(pr.t_max, NONE, vec2(0.0));
    Hit shadow_hit = Hit(sr.t_max, NONE, vec2(0.0));
    RayShear s_shear = make_shear(sr.ray.dir);
    RayShear p_shear = make_shear(pr.ray.dir);
    // Both rays of a lane belong to one path, so to one time: one fetch serves the two tests.
    float time = path ? pr.ray.time : sr.ray.time;
    if (SPHERE_LIST) {
        // A few spheres, tested one after the other outside the tree: every lane tests the
        // same sphere at once, and the tree's leaves test triangles alone (on lavapipe a mixed
        // leaf runs the triangle and the sphere test for every primitive).
        uint j = 0u;
        if (globals.num_spheres > 0u) do {
            uint prim = globals.num_triangles + j;
            Sphere sph = sphere_at(j, time);
            if (shadow && !blocked)
                blocked = intersect_sphere_prim(sr.ray, prim, sph, sr.from, sr.to, shadow_hit);
            if (path) intersect_sphere_prim(pr.ray, prim, sph, pr.from, pr.to, hit);
        } while (++j < globals.num_spheres);
    }
    if (TRIANGLE_LIST) {
        // A few triangles, one by one as well (beside listed spheres or none): no tree.
        uint k = 0u;
        if (globals.num_triangles > 0u) do {
            Triangle tri = triangle_at(k, time);
            if (shadow && !blocked)
                blocked = intersect_triangle_prim(sr.ray, s_shear, k, tri, sr.from, sr.to,
                                                  shadow_hit);
            if (path) intersect_triangle_prim(pr.ray, p_shear, k, tri, pr.from, pr.to, hit);
        } while (++k < globals.num_triangles);
        return;
    }
    if (SPHERE_LIST) {
        // No tree (the spheres were all; with DRT_ALL_FEATURES the triangle code stays in).
        if (!HAS_TRIANGLES || globals.num_triangles == 0u) return;
    } else if (globals.num_triangles + globals.num_spheres == 0u) {
        // The empty tree's root has an inverted box, which the slab test would take for an
        // infinite one: nothing to hit.
        return;
    }
    BvhNode root = node_at(0u);
    if (shadow && !blocked)
        blocked = walk_tree(sr.ray, s_shear, sr.from, sr.to, true, root, shadow_hit);
    if (path) walk_tree(pr.ray, p_shear, pr.from, pr.to, false, root, hit);
}

// Nearest hit in (0, t_max) of a ray leaving primitive `from` (NONE: from the camera).
bool trace_closest(Ray ray, float t_max, uint from, out Hit hit) {
    bool blocked;
    trace_pair(false, TraceRay(ray, 0.0, NONE, NONE), true, TraceRay(ray, t_max, from, NONE),
               blocked, hit);
    return hit.prim != NONE;
}

// Whether anything but `to` lies along the ray in (0, t_max), for a ray leaving `from`.
bool occluded(TraceRay r) {
    bool blocked;
    Hit hit;
    trace_pair(true, r, false, r, blocked, hit);
    return blocked;
}

#endif
