// meshes.cpp — mesh primitives (glTF 2.0 spec 3.7.2): attributes and modes checked and counted
// against drt's triangle limit before any data is read, each mesh decoded once in its own space
// (lists, strips with alternating winding, fans), then instanced under a node's world matrix
// with inverse-transpose normals and mirrored transforms keeping the front face (spec 3.7.2.1).
// TEXCOORD_0/1, COLOR_0 and TANGENT are read for the primitives that need them (a textured
// material, or vertex colours); tangents missing from the file are generated from the UVs.
#include "scene/gltf_internal.h"

#include <algorithm>
#include <map>

namespace drt::gltf {

namespace {

// What a primitive contributes, checked before any of its data is read.
struct PrimitivePlan {
    int position = -1;
    int normal = -1;
    int indices = -1;
    int texcoord[2] = {-1, -1};
    int color = -1;
    int tangent = -1;
    int mode = TINYGLTF_MODE_TRIANGLES;
    uint32_t material = 0;
    uint64_t triangles = 0;
};

PrimitivePlan plan_primitive(const Model& m, size_t mi, size_t pi, const std::set<int>& unknown,
                             Warnings& warnings, size_t& skipped_lines,
                             size_t& skipped_no_position) {
    const tinygltf::Primitive& p = m.meshes[mi].primitives[pi];
    const std::string where = mesh_label(m, mi, pi);
    PrimitivePlan plan;
    plan.mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (plan.mode > TINYGLTF_MODE_TRIANGLE_FAN)
        fail(where + ": unknown mode " + std::to_string(p.mode));
    // KHR_mesh_quantization widens the component types of POSITION, NORMAL, TANGENT and
    // TEXCOORD_n to 8- and 16-bit integers (read as floats, normalized or not: accessors.cpp);
    // the dequantizing scale and offset are the nodes' transforms and the textures'
    // KHR_texture_transform, which drt applies anyway.
    const bool quantized = std::count(m.extensionsUsed.begin(), m.extensionsUsed.end(),
                                      "KHR_mesh_quantization") > 0;
    const std::string or_quantized = quantized ? "" : " (KHR_mesh_quantization allows more)";
    auto small_int = [](const tinygltf::Accessor& a, bool unsigned_too) {
        return a.componentType == kByte || a.componentType == kShort ||
               (unsigned_too && (a.componentType == kUByte || a.componentType == kUShort));
    };
    for (const auto& [name, index] : p.attributes) {
        const auto& a = accessor_ref(m, index, unknown, where + " attribute " + name);
        if (name == "POSITION") {
            // Quantized: any 8- or 16-bit integer, normalized or not.
            if (a.type != TINYGLTF_TYPE_VEC3 ||
                !(a.componentType == kFloat || (quantized && small_int(a, true))))
                fail(where + ": POSITION must be VEC3 FLOAT" +
                     (quantized ? " or 8/16-bit integers" : or_quantized));
            plan.position = index;
        } else if (name == "NORMAL") {
            // Quantized: normalized signed byte or short.
            if (a.type != TINYGLTF_TYPE_VEC3 ||
                !(a.componentType == kFloat || (quantized && a.normalized && small_int(a, false))))
                fail(where + ": NORMAL must be VEC3 FLOAT" +
                     (quantized ? " or normalized byte/short" : or_quantized));
            plan.normal = index;
        } else if (name == "TEXCOORD_0" || name == "TEXCOORD_1") {
            // VEC2 of float or normalized unsigned byte / short (spec 3.7.2.1); quantized, any
            // 8- or 16-bit integer, normalized or not.
            if (a.type != TINYGLTF_TYPE_VEC2 ||
                !(a.componentType == kFloat ||
                  (a.normalized && (a.componentType == kUByte || a.componentType == kUShort)) ||
                  (quantized && small_int(a, true))))
                fail(where + ": " + name + " must be VEC2 float or normalized unsigned byte/short" +
                     (quantized ? " or 8/16-bit integers" : or_quantized));
            plan.texcoord[name == "TEXCOORD_1"] = index;
        } else if (name == "COLOR_0") {
            if ((a.type != TINYGLTF_TYPE_VEC3 && a.type != TINYGLTF_TYPE_VEC4) ||
                !(a.componentType == kFloat ||
                  (a.normalized && (a.componentType == kUByte || a.componentType == kUShort))))
                fail(where + ": COLOR_0 must be VEC3/VEC4 float or normalized unsigned byte/short");
            plan.color = index;
        } else if (name.rfind("COLOR_", 0) == 0 || name.rfind("TEXCOORD_", 0) == 0) {
            warnings.add("vertex colours and texture coordinates beyond COLOR_0, TEXCOORD_1 ignored");
        } else if (name == "TANGENT") {
            // Quantized: normalized signed byte or short.
            if (a.type != TINYGLTF_TYPE_VEC4 ||
                !(a.componentType == kFloat || (quantized && a.normalized && small_int(a, false))))
                fail(where + ": TANGENT must be VEC4 FLOAT" +
                     (quantized ? " or normalized byte/short" : or_quantized));
            plan.tangent = index;
        } else if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0) {
            warnings.add("skinning attributes ignored");
        }
    }
    if (!p.targets.empty()) warnings.add("morph targets ignored");
    if (p.material >= int(m.materials.size()) || p.material < -1)
        fail(where + ": material " + std::to_string(p.material) + " does not exist");
    plan.material = uint32_t(p.material + 1);
    uint64_t vertices = plan.position >= 0 ? m.accessors[size_t(plan.position)].count : 0;
    for (int a : {plan.normal, plan.texcoord[0], plan.texcoord[1], plan.color, plan.tangent})
        if (a >= 0 && plan.position >= 0 && m.accessors[size_t(a)].count != vertices)
            fail(where + ": its attributes and POSITION have different counts");
    uint64_t n = vertices;
    if (p.indices >= 0 || p.indices < -1) {
        const auto& a = accessor_ref(m, p.indices, unknown, where + " indices");
        if (a.type != TINYGLTF_TYPE_SCALAR ||
            (a.componentType != kUByte && a.componentType != kUShort && a.componentType != kUInt))
            fail(where + ": indices must be SCALAR unsigned byte, short or int");
        plan.indices = p.indices;
        n = a.count;
    }
    if (plan.mode < TINYGLTF_MODE_TRIANGLES) {
        ++skipped_lines;
        plan.triangles = 0;
        return plan;
    }
    if (plan.position < 0) {
        ++skipped_no_position;
        return plan;
    }
    if (plan.mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0) fail(where + ": " + str(n) + " vertices do not make whole triangles");
        plan.triangles = n / 3;
    } else {
        plan.triangles = n >= 3 ? n - 2 : 0;
    }
    return plan;
}

// Corner k of triangle t of a list, strip or fan (strips alternate winding, as the spec says).
uint32_t corner(int mode, uint64_t t, int k) {
    if (mode == TINYGLTF_MODE_TRIANGLES) return uint32_t(3 * t + uint64_t(k));
    if (mode == TINYGLTF_MODE_TRIANGLE_FAN) return k == 0 ? 0 : uint32_t(t + uint64_t(k));
    if (t % 2 == 1 && k < 2) return uint32_t(t + uint64_t(1 - k));
    return uint32_t(t + uint64_t(k));
}

// The accessors the meshes read, each decoded and checked once however many primitives share
// it (a file may give a thousand primitives one large vertex accessor), against
// limits::kMaxDecodedBytes.
class Decoded {
  public:
    explicit Decoded(const Model& m) : m_(m) {}

    // A float (or normalized) accessor of `components` (POSITION, NORMAL: 3), all finite; the
    // first primitive to use it names the error.
    const std::vector<float>& floats(int i, const std::string& where, const char* what,
                                     uint64_t components = 3) {
        auto it = floats_.find(i);
        if (it != floats_.end()) return it->second;
        spend(m_.accessors[size_t(i)].count * components * sizeof(float));
        std::vector<float> v = read_floats(m_, size_t(i));
        if (!std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); }))
            fail(where + ": " + what + " contains NaN or infinite values");
        return floats_.emplace(i, std::move(v)).first->second;
    }

    // An index accessor and the largest index in it.
    const std::vector<uint32_t>& uints(int i, uint32_t& largest) {
        auto it = uints_.find(i);
        if (it == uints_.end()) {
            spend(m_.accessors[size_t(i)].count * sizeof(uint32_t));
            std::vector<uint32_t> v = read_uints(m_, size_t(i));
            const uint32_t top = v.empty() ? 0 : *std::max_element(v.begin(), v.end());
            it = uints_.emplace(i, std::make_pair(std::move(v), top)).first;
        }
        largest = it->second.second;
        return it->second.first;
    }

  private:
    void spend(uint64_t bytes) {
        bytes_ += bytes;
        if (bytes_ > limits::kMaxDecodedBytes)
            fail("the meshes' accessors decode to " + str(bytes_) + " bytes, over drt's limit " +
                 "of " + str(limits::kMaxDecodedBytes >> 20) + " MiB");
    }
    const Model& m_;
    std::map<int, std::vector<float>> floats_;
    std::map<int, std::pair<std::vector<uint32_t>, uint32_t>> uints_;
    uint64_t bytes_ = 0;
};

// Whether a primitive carries TriangleAttributes: its material samples a texture, has alpha
// (MASK and BLEND read baseColorTexture's alpha and COLOR_0's), or it has vertex colours.
bool needs_attributes(const PrimitivePlan& plan, const Material& material) {
    return material.textured() || plan.color >= 0;
}

void decode_attributes(const PrimitivePlan& plan, const Material& material, Decoded& decoded,
                       const std::string& where, const std::vector<float>& pos,
                       const std::vector<float>& nor, const std::vector<uint32_t>& idx,
                       size_t first, LocalMesh& out) {
    const size_t vertices = pos.size() / 3;
    const std::vector<float>* uv[2] = {nullptr, nullptr};
    for (int s = 0; s < 2; ++s)
        if (plan.texcoord[s] >= 0)
            uv[s] = &decoded.floats(plan.texcoord[s], where, s ? "TEXCOORD_1" : "TEXCOORD_0", 2);
    const std::vector<float>* color = nullptr;
    size_t color_n = 0;
    if (plan.color >= 0) {
        color = &decoded.floats(plan.color, where, "COLOR_0", 4);
        color_n = color->size() / vertices;
    }
    std::vector<glm::vec4> tangents;
    if (plan.tangent >= 0) {
        const std::vector<float>& t = decoded.floats(plan.tangent, where, "TANGENT", 4);
        tangents.resize(vertices);
        for (size_t v = 0; v < vertices; ++v)
            tangents[v] = glm::vec4(t[4 * v], t[4 * v + 1], t[4 * v + 2], t[4 * v + 3] < 0 ? -1 : 1);
    } else if (material.normal_texture.used() && uv[material.normal_texture.texcoord]) {
        // No TANGENT: generated from "the texture coordinates associated with the normal
        // texture" (glTF 2.0, 3.7.2.1) over the primitive's triangles: those its texels are
        // read at, so through its KHR_texture_transform, whose rotation or flip turns the
        // tangent frame with the texture (its offset and a positive scale change nothing).
        const std::vector<float>& u = *uv[material.normal_texture.texcoord];
        const glm::mat3x2& uv_map = material.normal_texture.transform;
        std::vector<glm::vec3> p(vertices), n;
        std::vector<glm::vec2> t(vertices);
        for (size_t v = 0; v < vertices; ++v) {
            p[v] = glm::vec3(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
            t[v] = uv_map * glm::vec3(u[2 * v], u[2 * v + 1], 1.0f);
        }
        if (!nor.empty()) {
            n.resize(vertices);
            for (size_t v = 0; v < vertices; ++v)
                n[v] = glm::vec3(nor[3 * v], nor[3 * v + 1], nor[3 * v + 2]);
        }
        std::vector<uint32_t> corners(3 * plan.triangles);
        for (uint64_t tr = 0; tr < plan.triangles; ++tr)
            for (int k = 0; k < 3; ++k) {
                uint32_t c = corner(plan.mode, tr, k);
                corners[3 * tr + uint64_t(k)] = idx.empty() ? c : idx[c];
            }
        tangents = generate_tangents(p, n, t, corners);
    }
    for (uint64_t tr = 0; tr < plan.triangles; ++tr) {
        TriangleAttributes a;
        for (int k = 0; k < 3; ++k) {
            uint32_t c = corner(plan.mode, tr, k);
            uint32_t v = idx.empty() ? c : idx[c];
            for (int s = 0; s < 2; ++s)
                if (uv[s]) a.uv[s][k] = glm::vec2((*uv[s])[2 * v], (*uv[s])[2 * v + 1]);
            if (color)
                for (size_t ch = 0; ch < color_n; ++ch) a.color[k][int(ch)] = (*color)[color_n * v + ch];
            if (!tangents.empty()) a.tangent[k] = tangents[v];
        }
        out.triangles[first + tr].attributes = uint32_t(out.attributes.size());
        out.attributes.push_back(a);
    }
}

void decode_primitive(const Model& m, size_t mi, size_t pi, const PrimitivePlan& plan,
                      const std::vector<Material>& materials, Decoded& decoded, LocalMesh& mesh) {
    std::vector<LocalTriangle>& out = mesh.triangles;
    const size_t first = out.size();
    if (plan.triangles == 0) return;
    const std::string where = mesh_label(m, mi, pi);
    const std::vector<float>& pos = decoded.floats(plan.position, where, "POSITION");
    static const std::vector<float> none;
    const std::vector<float>& nor =
        plan.normal >= 0 ? decoded.floats(plan.normal, where, "NORMAL") : none;
    const size_t vertices = pos.size() / 3;
    static const std::vector<uint32_t> no_indices;
    uint32_t largest = 0;
    const std::vector<uint32_t>& idx =
        plan.indices >= 0 ? decoded.uints(plan.indices, largest) : no_indices;
    if (!idx.empty() && largest >= vertices) {
        for (uint32_t v : idx) // the first one out of range, for the message
            if (v >= vertices)
                fail(where + ": index " + str(v) + " is out of range (" + str(vertices) +
                     " vertices)");
    }
    for (uint64_t t = 0; t < plan.triangles; ++t) {
        LocalTriangle tri;
        tri.material = plan.material;
        tri.has_normals = plan.normal >= 0;
        for (int k = 0; k < 3; ++k) {
            uint32_t c = corner(plan.mode, t, k);
            uint32_t v = idx.empty() ? c : idx[c];
            tri.p[k] = glm::vec3(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
            if (tri.has_normals) tri.n[k] = glm::vec3(nor[3 * v], nor[3 * v + 1], nor[3 * v + 2]);
        }
        out.push_back(tri);
    }
    const Material& material = materials[plan.material];
    if (needs_attributes(plan, material))
        decode_attributes(plan, material, decoded, where, pos, nor, idx, first, mesh);
}

std::string too_large(uint64_t triangles, uint64_t limit) {
    return "scene too large: " + str(triangles) + " triangles (drt's limit is " + str(limit) +
           ", about 310 bytes of host memory each while loading and building the BVH)";
}

// Unit normal of the triangle's counter-clockwise front; any unit vector when it has no area.
glm::vec3 face_normal(const glm::vec3 p[3]) {
    glm::vec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
    float len = glm::length(c);
    return len > 0.0f && std::isfinite(len) ? c / len : glm::vec3(0.0f, 0.0f, 1.0f);
}

} // namespace

// Validates every mesh (used or not) and decodes it once, in its own space; instances share it.
std::vector<LocalMesh> decode_meshes(const Model& m, const std::set<int>& unknown,
                                     const std::vector<size_t>& order,
                                     const std::vector<Material>& materials, uint64_t max_triangles,
                                     Warnings& warnings) {
    std::vector<std::vector<PrimitivePlan>> plans(m.meshes.size());
    std::vector<uint64_t> mesh_triangles(m.meshes.size(), 0);
    size_t skipped_lines = 0, skipped_no_position = 0;
    uint64_t all = 0;
    for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
        for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
            plans[mi].push_back(
                plan_primitive(m, mi, pi, unknown, warnings, skipped_lines, skipped_no_position));
            mesh_triangles[mi] += plans[mi].back().triangles;
        }
        all += mesh_triangles[mi];
        if (all > max_triangles) fail(too_large(all, max_triangles));
    }
    warnings.count("point and line primitives", skipped_lines, "skipped");
    warnings.count("primitives without POSITION", skipped_no_position, "skipped");
    uint64_t instanced = 0;
    for (size_t i : order) {
        if (m.nodes[i].mesh >= 0) instanced += mesh_triangles[size_t(m.nodes[i].mesh)];
        if (instanced > max_triangles) fail(too_large(instanced, max_triangles));
    }
    std::vector<LocalMesh> meshes(m.meshes.size());
    Decoded decoded(m);
    for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
        meshes[mi].triangles.reserve(size_t(mesh_triangles[mi]));
        for (size_t pi = 0; pi < plans[mi].size(); ++pi)
            decode_primitive(m, mi, pi, plans[mi][pi], materials, decoded, meshes[mi]);
    }
    return meshes;
}

void instance_mesh(const LocalMesh& mesh, const glm::mat4& world, uint32_t node, uint32_t motion,
                   const std::string& where, Scene& scene) {
    const glm::mat3 linear(world);
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
    // A mirroring transform turns counter-clockwise into clockwise; swapping two corners keeps
    // the front face (emission, glass orientation) where the file meant it (glTF 3.7.2.1).
    const bool mirrored = glm::determinant(linear) < 0.0f;
    for (const LocalTriangle& lt : mesh.triangles) {
        Triangle t;
        t.material = lt.material;
        t.node = node;
        t.motion = motion;
        t.has_normals = lt.has_normals;
        for (int k = 0; k < 3; ++k) {
            t.p[k] = glm::vec3(world * glm::vec4(lt.p[k], 1.0f));
            if (!all_finite(t.p[k])) fail(where + ": transformed positions are not finite");
        }
        if (mirrored) std::swap(t.p[1], t.p[2]);
        const glm::vec3 face = face_normal(t.p);
        for (int k = 0; k < 3; ++k) {
            if (!lt.has_normals) {
                t.n[k] = face;
                continue;
            }
            int src = mirrored && k > 0 ? 3 - k : k;
            glm::vec3 n = normal_matrix * lt.n[src];
            float len = glm::length(n);
            t.n[k] = len > 0.0f && std::isfinite(len) ? n / len : face;
        }
        if (lt.attributes != NO_INDEX) {
            // The corners follow the positions' swap; tangents are vectors of the surface
            // (transformed by the linear part), and a mirror flips the bitangent's side.
            const TriangleAttributes& la = mesh.attributes[lt.attributes];
            TriangleAttributes a;
            for (int k = 0; k < 3; ++k) {
                int src = mirrored && k > 0 ? 3 - k : k;
                a.uv[0][k] = la.uv[0][src];
                a.uv[1][k] = la.uv[1][src];
                a.color[k] = la.color[src];
                glm::vec3 tw = linear * glm::vec3(la.tangent[src]);
                float len = glm::length(tw);
                a.tangent[k] = len > 0.0f && std::isfinite(len)
                                   ? glm::vec4(tw / len, mirrored ? -la.tangent[src].w
                                                                  : la.tangent[src].w)
                                   : glm::vec4(0.0f);
            }
            t.attributes = uint32_t(scene.attributes.size());
            scene.attributes.push_back(a);
        }
        for (const glm::vec3& p : t.p) {
            scene.bounds_lo = glm::min(scene.bounds_lo, p);
            scene.bounds_hi = glm::max(scene.bounds_hi, p);
        }
        scene.triangles.push_back(t);
    }
}

// Tangents from UV derivatives (Lengyel, "Computing Tangent Space Basis Vectors for an
// Arbitrary Mesh", 2001; in the spirit of MikkTSpace, Mikkelsen 2008, which glTF names for
// generated tangents, without its angle weights and vertex splitting): each triangle's tangent
// T and bitangent B solve e1 = du1 T + dv1 B, e2 = du2 T + dv2 B; they are summed at its
// vertices, and each vertex's T is made orthogonal to its normal (Gram-Schmidt), with
// handedness w = sign((N x T) . B). glTF's v runs down the image while a normal map's green
// points up it, so v is negated first (as the exporters that write MikkTSpace tangents do): a
// quad whose image stands upright gets T along +u and w = +1.
std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::vec3>& normals,
                                         const std::vector<glm::vec2>& uvs,
                                         const std::vector<uint32_t>& indices) {
    const size_t n = positions.size();
    std::vector<glm::dvec3> tan(n, glm::dvec3(0.0)), bit(n, glm::dvec3(0.0)), face(n, glm::dvec3(0.0));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const uint32_t i0 = indices[t], i1 = indices[t + 1], i2 = indices[t + 2];
        const glm::dvec3 e1 = glm::dvec3(positions[i1] - positions[i0]);
        const glm::dvec3 e2 = glm::dvec3(positions[i2] - positions[i0]);
        const glm::dvec2 d1(uvs[i1].x - uvs[i0].x, -(uvs[i1].y - uvs[i0].y));
        const glm::dvec2 d2(uvs[i2].x - uvs[i0].x, -(uvs[i2].y - uvs[i0].y));
        const double det = d1.x * d2.y - d2.x * d1.y;
        const glm::dvec3 fn = glm::cross(e1, e2);
        for (uint32_t i : {i0, i1, i2}) face[i] += fn;
        if (!(std::abs(det) > 0.0)) continue; // no UV area: no direction
        const glm::dvec3 T = (e1 * d2.y - e2 * d1.y) / det;
        const glm::dvec3 B = (e2 * d1.x - e1 * d2.x) / det;
        if (!std::isfinite(T.x + T.y + T.z + B.x + B.y + B.z)) continue;
        for (uint32_t i : {i0, i1, i2}) {
            tan[i] += T;
            bit[i] += B;
        }
    }
    std::vector<glm::vec4> out(n, glm::vec4(0.0f));
    for (size_t v = 0; v < n; ++v) {
        glm::dvec3 N = normals.empty() ? face[v] : glm::dvec3(normals[v]);
        const double nl = glm::length(N);
        if (!(nl > 0.0)) continue;
        N /= nl;
        glm::dvec3 T = tan[v] - N * glm::dot(N, tan[v]);
        const double tl = glm::length(T);
        if (!(tl > 1e-20) || !std::isfinite(tl)) continue;
        T /= tl;
        const double w = glm::dot(glm::cross(N, T), bit[v]) < 0.0 ? -1.0 : 1.0;
        out[v] = glm::vec4(glm::vec3(T), float(w));
    }
    return out;
}

} // namespace drt::gltf
