// accessors.cpp — buffers, bufferViews and accessors (glTF 2.0 spec 3.6): checks every view and
// accessor lies inside the bytes it names (strides, element sizes with padded matrix columns,
// sparse substitutions) and reads them as floats or unsigned indices, normalized integers mapped
// as the spec's 3.11 table says. Nothing is read before it is checked.
#include "scene/gltf_internal.h"

#include <algorithm>
#include <cstring>

namespace drt::gltf {

namespace {

int component_count(int type) {
    int n = tinygltf::GetNumComponentsInType(uint32_t(type));
    return n > 0 ? n : 0;
}

// Bytes of one element; matrix columns of 1- and 2-byte components are padded to 4 bytes.
uint64_t element_size(const tinygltf::Accessor& a) {
    uint64_t cs = component_size(a.componentType);
    int n = component_count(a.type);
    int columns = a.type == TINYGLTF_TYPE_MAT2   ? 2
                  : a.type == TINYGLTF_TYPE_MAT3 ? 3
                  : a.type == TINYGLTF_TYPE_MAT4 ? 4
                                                 : 0;
    if (columns > 0 && cs < 4) return uint64_t(columns) * ((uint64_t(columns) * cs + 3) / 4 * 4);
    return cs * uint64_t(n);
}

// [offset, offset + bytes) must lie inside bufferView `view`.
void check_in_view(const Model& m, int view, int64_t offset, uint64_t bytes,
                   const std::string& where) {
    if (view < 0 || size_t(view) >= m.bufferViews.size())
        fail(where + ": bufferView " + std::to_string(view) + " does not exist");
    const uint64_t length = m.bufferViews[size_t(view)].byteLength;
    if (offset < 0 || uint64_t(offset) > length || bytes > length - uint64_t(offset))
        fail(where + ": " + str(bytes) + " bytes from byteOffset " + std::to_string(offset) +
             " run past the end of bufferView " + std::to_string(view) + " (" + str(length) +
             " bytes)");
}

const unsigned char* view_data(const Model& m, int view, size_t offset) {
    const auto& v = m.bufferViews[size_t(view)];
    return m.buffers[size_t(v.buffer)].data.data() + v.byteOffset + offset;
}

// One component, converted to float; normalized integers map to [0, 1] or [-1, 1].
float read_component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
    case kFloat: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
    }
    case kUByte:
        return normalized ? float(p[0]) / 255.0f : float(p[0]);
    case kByte: {
        float v = float(static_cast<int8_t>(p[0]));
        return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case kUShort: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return normalized ? float(u) / 65535.0f : float(u);
    }
    case kShort: {
        int16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
    }
    case kUInt: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return float(u);
    }
    default:
        return 0.0f;
    }
}

uint32_t read_index(const unsigned char* p, int type) {
    if (type == kUByte) return p[0];
    if (type == kUShort) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return u;
    }
    uint32_t u;
    std::memcpy(&u, p, 4);
    return u;
}

// Sparse substitution indices: strictly increasing and below the accessor's count (spec).
std::vector<uint32_t> sparse_indices(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const auto& s = a.sparse.indices;
    const unsigned char* p = view_data(m, s.bufferView, size_t(s.byteOffset));
    const size_t cs = component_size(s.componentType);
    std::vector<uint32_t> out(size_t(a.sparse.count));
    for (size_t k = 0; k < out.size(); ++k) {
        out[k] = read_index(p + k * cs, s.componentType);
        if (out[k] >= a.count || (k > 0 && out[k] <= out[k - 1]))
            fail("accessors[" + str(i) + "]: sparse indices must increase and stay below " +
                 str(a.count));
    }
    return out;
}

} // namespace

size_t component_size(int type) {
    switch (type) {
    case kByte:
    case kUByte:
        return 1;
    case kShort:
    case kUShort:
        return 2;
    case kUInt:
    case kFloat:
        return 4;
    default:
        return 0;
    }
}

void validate_buffers(const Model& m) {
    for (size_t i = 0; i < m.buffers.size(); ++i)
        if (m.buffers[i].data.empty()) fail("buffers[" + str(i) + "] is empty");
    for (size_t i = 0; i < m.bufferViews.size(); ++i) {
        const auto& v = m.bufferViews[i];
        const std::string where = "bufferViews[" + str(i) + "]";
        if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size())
            fail(where + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const uint64_t size = m.buffers[size_t(v.buffer)].data.size();
        if (v.byteLength == 0) fail(where + ": byteLength must be at least 1");
        if (v.byteOffset > size || v.byteLength > size - v.byteOffset)
            fail(where + ": bytes " + str(v.byteOffset) + " + " + str(v.byteLength) +
                 " run past the end of buffer " + std::to_string(v.buffer) + " (" + str(size) +
                 " bytes)");
        if (v.byteStride != 0) {
            if (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0)
                fail(where + ": byteStride " + str(v.byteStride) + " is not 4..252 in steps of 4");
            if (v.byteStride > v.byteLength)
                fail(where + ": byteStride " + str(v.byteStride) + " is larger than the view (" +
                     str(v.byteLength) + " bytes)");
            if (v.target == TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER)
                fail(where + ": byteStride on an index (ELEMENT_ARRAY_BUFFER) bufferView");
        }
    }
}

void validate_accessor(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const std::string where = "accessors[" + str(i) + "]";
    if (component_size(a.componentType) == 0)
        fail(where + ": componentType " + std::to_string(a.componentType) +
             " is not allowed in glTF 2.0");
    if (component_count(a.type) == 0) fail(where + ": unknown type");
    if (a.count == 0) fail(where + ": count must be at least 1");
    const uint64_t elem = element_size(a);
    if (a.bufferView < 0) {
        if (a.count > limits::kMaxUnbackedAccessorBytes / elem)
            fail(where + ": count " + str(a.count) + " of " + str(elem) +
                 "-byte elements is over drt's limit of " + str(limits::kMaxUnbackedAccessorBytes) +
                 " bytes for an accessor without a " +
                 "bufferView (all zeros, backed by no bytes in the file)");
    } else {
        check_in_view(m, a.bufferView, 0, 0, where);
        const auto& v = m.bufferViews[size_t(a.bufferView)];
        if (v.byteStride != 0 && v.byteStride < elem)
            fail(where + ": bufferView byteStride " + str(v.byteStride) +
                 " is smaller than an element (" + str(elem) + " bytes)");
        const uint64_t stride = v.byteStride != 0 ? v.byteStride : elem;
        // Every element takes at least a byte, so a larger count cannot fit (and the product
        // below cannot overflow).
        if (a.count > v.byteLength)
            fail(where + ": " + str(a.count) + " elements cannot fit in bufferView " +
                 std::to_string(a.bufferView));
        check_in_view(m, a.bufferView, int64_t(a.byteOffset), stride * (a.count - 1) + elem, where);
    }
    if (a.sparse.isSparse) {
        const auto& s = a.sparse;
        if (s.count < 1 || uint64_t(s.count) > a.count)
            fail(where + ": sparse count " + std::to_string(s.count) + " is not 1.." +
                 str(a.count));
        const int ic = s.indices.componentType;
        if (ic != kUByte && ic != kUShort && ic != kUInt)
            fail(where + ": sparse indices must be unsigned byte, short or int");
        check_in_view(m, s.indices.bufferView, s.indices.byteOffset,
                      uint64_t(s.count) * component_size(ic), where + " sparse indices");
        check_in_view(m, s.values.bufferView, s.values.byteOffset, uint64_t(s.count) * elem,
                      where + " sparse values");
    }
}

// A validated, non-matrix accessor as count x components floats, sparse values applied.
std::vector<float> read_floats(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const size_t n = size_t(component_count(a.type));
    const size_t cs = component_size(a.componentType);
    std::vector<float> out(a.count * n, 0.0f);
    auto fill = [&](const unsigned char* p, size_t row) {
        for (size_t c = 0; c < n; ++c)
            out[row * n + c] = read_component(p + c * cs, a.componentType, a.normalized);
    };
    if (a.bufferView >= 0) {
        const auto& v = m.bufferViews[size_t(a.bufferView)];
        const size_t stride = v.byteStride != 0 ? v.byteStride : n * cs;
        const unsigned char* base = view_data(m, a.bufferView, a.byteOffset);
        for (size_t r = 0; r < a.count; ++r)
            fill(base + r * stride, r);
    }
    if (a.sparse.isSparse) {
        std::vector<uint32_t> rows = sparse_indices(m, i);
        const auto& s = a.sparse.values;
        const unsigned char* base = view_data(m, s.bufferView, size_t(s.byteOffset));
        for (size_t k = 0; k < rows.size(); ++k)
            fill(base + k * n * cs, rows[k]);
    }
    return out;
}

// A validated SCALAR unsigned accessor (indices).
std::vector<uint32_t> read_uints(const Model& m, size_t i) {
    const auto& a = m.accessors[i];
    const size_t cs = component_size(a.componentType);
    std::vector<uint32_t> out(a.count, 0);
    if (a.bufferView >= 0) {
        const auto& v = m.bufferViews[size_t(a.bufferView)];
        const size_t stride = v.byteStride != 0 ? v.byteStride : cs;
        const unsigned char* base = view_data(m, a.bufferView, a.byteOffset);
        for (size_t r = 0; r < a.count; ++r)
            out[r] = read_index(base + r * stride, a.componentType);
    }
    if (a.sparse.isSparse) {
        std::vector<uint32_t> rows = sparse_indices(m, i);
        const unsigned char* base =
            view_data(m, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset));
        for (size_t k = 0; k < rows.size(); ++k)
            out[rows[k]] = read_index(base + k * cs, a.componentType);
    }
    return out;
}

// An accessor reference that must exist and must not be one of unknown type.
const tinygltf::Accessor& accessor_ref(const Model& m, int i, const std::set<int>& unknown,
                                       const std::string& where) {
    if (i < 0 || size_t(i) >= m.accessors.size())
        fail(where + ": accessor " + std::to_string(i) + " does not exist");
    if (unknown.count(i)) fail(where + ": accessor " + std::to_string(i) + " has an unknown type");
    return m.accessors[size_t(i)];
}

} // namespace drt::gltf
