// meshopt.cpp — EXT_meshopt_compression: bufferViews whose bytes are stored compressed in another
// buffer, decoded into their own place before anything reads them. Written from the extension's
// specification (its Appendix A, "Bitstream", and B, "Filters"; KhronosGroup/glTF, extensions/
// 2.0/Vendor/EXT_meshopt_compression): the attribute codec (byte-wise deltas in groups of 16),
// the triangle codec (edge and vertex FIFOs) and the index codec (two baselines), then the
// octahedral, quaternion and exponential filters. Every read is bounds-checked: a stream that
// ends early, or is longer than its data, is one error line naming the view.
#include "scene/gltf_internal.h"

#include <cmath>
#include <cstring>

namespace drt::gltf {

namespace {

constexpr const char* kMeshopt = "EXT_meshopt_compression";

// A compressed stream, read forwards; any read past `end` is an Error.
struct Reader {
    const uint8_t* p;
    const uint8_t* end;
    const std::string& where;
    uint8_t byte() {
        if (p >= end) fail(where + ": its " + kMeshopt + " data ends early");
        return *p++;
    }
    const uint8_t* take(size_t n) {
        if (size_t(end - p) < n) fail(where + ": its " + kMeshopt + " data ends early");
        const uint8_t* q = p;
        p += n;
        return q;
    }
    // Unsigned LEB128, at most 5 bytes ("varint-7").
    uint32_t varint() {
        uint32_t v = 0;
        for (int shift = 0; shift < 35; shift += 7) {
            const uint8_t b = byte();
            v |= uint32_t(b & 0x7f) << shift;
            if (!(b & 0x80)) return v;
        }
        fail(where + ": its " + kMeshopt + " data has a varint longer than 32 bits");
    }
};

uint8_t unzigzag8(uint8_t v) { return (v & 1) ? uint8_t(~(v >> 1)) : uint8_t(v >> 1); }

// Mode 0, attributes: header 0xa0, attribute blocks, then the baseline element, the last
// `stride` bytes of a tail of max(stride, 32) bytes.
void decode_attributes(Reader r, size_t count, size_t stride, uint8_t* out) {
    if (r.byte() != 0xa0) fail(r.where + ": not " + kMeshopt + " attribute data (header)");
    const size_t tail = std::max<size_t>(stride, 32);
    if (size_t(r.end - r.p) < tail) fail(r.where + ": its " + kMeshopt + " data ends early");
    const uint8_t* baseline = r.end - stride;
    r.end -= tail; // the blocks end where the tail begins
    std::vector<uint8_t> last(baseline, baseline + stride);
    const size_t max_block = std::min<size_t>((8192 / stride) & ~size_t(15), 256);
    uint8_t deltas[16];
    for (size_t first = 0; first < count; first += max_block) {
        const size_t elements = std::min(count - first, max_block);
        const size_t groups = (elements + 15) / 16;
        for (size_t k = 0; k < stride; ++k) { // one data block a byte of the element
            const uint8_t* header = r.take((groups + 3) / 4);
            uint8_t value = last[k];
            for (size_t g = 0; g < groups; ++g) {
                const int bits = (header[g / 4] >> (2 * (g % 4))) & 3;
                if (bits == 0) {
                    std::memset(deltas, 0, 16);
                } else if (bits == 3) {
                    std::memcpy(deltas, r.take(16), 16);
                } else {
                    // 2- or 4-bit deltas, most significant first in each byte; an all-ones
                    // delta (the sentinel) is followed by its byte, in order, after them.
                    const int width = bits == 1 ? 2 : 4, per_byte = 8 / width;
                    const uint8_t sentinel = uint8_t((1 << width) - 1);
                    const uint8_t* packed = r.take(size_t(16 / per_byte));
                    for (int i = 0; i < 16; ++i) {
                        const int shift = 8 - width * (i % per_byte + 1);
                        const uint8_t d = uint8_t((packed[i / per_byte] >> shift) & sentinel);
                        deltas[i] = d == sentinel ? r.byte() : d;
                    }
                }
                for (size_t i = 0; i < 16 && g * 16 + i < elements; ++i) {
                    value = uint8_t(value + unzigzag8(deltas[i]));
                    out[(first + g * 16 + i) * stride + k] = value;
                }
            }
            last[k] = value;
        }
    }
    if (r.p != r.end) fail(r.where + ": its " + kMeshopt + " attribute data is longer than it says");
}

void put_index(uint8_t* out, size_t i, size_t stride, uint32_t v) {
    if (stride == 2) {
        const uint16_t s = uint16_t(v);
        std::memcpy(out + i * 2, &s, 2);
    } else {
        std::memcpy(out + i * 4, &v, 4);
    }
}

// Mode 1, triangles: header 0xe1, a code byte a triangle, their extra data, and a 16-byte
// table (codeaux) at the end.
void decode_triangles(Reader r, size_t count, size_t stride, uint8_t* out) {
    if (r.byte() != 0xe1) fail(r.where + ": not " + kMeshopt + " triangle data (header)");
    const size_t triangles = count / 3;
    if (size_t(r.end - r.p) < triangles + 16) fail(r.where + ": its " + kMeshopt + " data ends early");
    const uint8_t* codeaux = r.end - 16;
    const uint8_t* codes = r.p;
    Reader data{r.p + triangles, codeaux, r.where};
    uint32_t edges[16][2] = {}, vertices[16] = {};
    size_t edge_at = 0, vertex_at = 0; // next slot to write; the most recent is one before
    uint32_t next = 0, last = 0;
    auto edge = [&](size_t i) { return edges[(edge_at - 1 - i) & 15]; };
    auto vertex = [&](size_t i) { return vertices[(vertex_at - 1 - i) & 15]; };
    auto push_edge = [&](uint32_t a, uint32_t b) {
        edges[edge_at & 15][0] = a, edges[edge_at & 15][1] = b;
        ++edge_at;
    };
    auto push_vertex = [&](uint32_t v) { vertices[vertex_at++ & 15] = v; };
    auto explicit_index = [&] {
        const uint32_t v = data.varint();
        last += (v & 1) ? ~(v >> 1) : (v >> 1);
        return last;
    };
    for (size_t t = 0; t < triangles; ++t) {
        const uint8_t code = codes[t];
        const int hi = code >> 4, lo = code & 15;
        uint32_t a, b, c;
        if (hi < 15) {
            // A recent edge (a, b) and a third vertex.
            const uint32_t* e = edge(size_t(hi));
            a = e[0], b = e[1];
            if (lo == 0) {
                c = next++;
                push_vertex(c);
            } else if (lo < 13) {
                c = vertex(size_t(lo));
            } else if (lo < 15) {
                c = last = lo == 13 ? last - 1 : last + 1;
                push_vertex(c);
            } else {
                c = explicit_index();
                push_vertex(c);
            }
            push_edge(c, b);
            push_edge(a, c);
        } else {
            // Three vertices: from the table (lo < 14) or the data (0xfe, 0xff).
            uint8_t zw;
            if (lo < 14) {
                zw = codeaux[lo];
            } else {
                zw = data.byte();
                if (zw == 0) next = 0;
            }
            const int z = zw >> 4, w = zw & 15;
            a = lo == 15 ? explicit_index() : next++;
            auto pick = [&](int x, bool& pushed) {
                pushed = x == 0 || (lo >= 14 && x == 15);
                if (x == 0) return next++;
                if (lo >= 14 && x == 15) return explicit_index();
                return vertex(size_t(x - 1));
            };
            bool push_b, push_c;
            b = pick(z, push_b);
            c = pick(w, push_c);
            push_edge(b, a);
            push_edge(c, b);
            push_edge(a, c);
            push_vertex(a);
            if (push_b) push_vertex(b);
            if (push_c) push_vertex(c);
        }
        put_index(out, 3 * t, stride, a);
        put_index(out, 3 * t + 1, stride, b);
        put_index(out, 3 * t + 2, stride, c);
    }
    if (data.p != data.end)
        fail(r.where + ": its " + kMeshopt + " triangle data is longer than its triangles");
}

// Mode 2, indices: header 0xd1, a varint a delta from one of two baselines, 4 reserved bytes.
void decode_indices(Reader r, size_t count, size_t stride, uint8_t* out) {
    if (r.byte() != 0xd1) fail(r.where + ": not " + kMeshopt + " index data (header)");
    if (size_t(r.end - r.p) < 4) fail(r.where + ": its " + kMeshopt + " data ends early");
    r.end -= 4;
    uint32_t last[2] = {0, 0};
    for (size_t i = 0; i < count; ++i) {
        const uint32_t v = r.varint();
        const uint32_t delta = (v & 2) ? ~(v >> 2) : (v >> 2);
        last[v & 1] += delta;
        put_index(out, i, stride, last[v & 1]);
    }
    if (r.p != r.end) fail(r.where + ": its " + kMeshopt + " index data is longer than it says");
}

template <typename T> T load(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
template <typename T> void store(uint8_t* p, T v) { std::memcpy(p, &v, sizeof v); }

// Filter 1: four signed 8- or 16-bit components, x and y in octahedral encoding over the third,
// which encodes 1.0 at the element's precision; out, the unit vector and the fourth verbatim.
template <typename T> void octahedral(uint8_t* data, size_t count) {
    const float max = float((1 << (8 * sizeof(T) - 1)) - 1);
    for (size_t i = 0; i < count; ++i) {
        uint8_t* e = data + i * 4 * sizeof(T);
        const float one = float(load<T>(e + 2 * sizeof(T)));
        float x = float(load<T>(e)) / one, y = float(load<T>(e + sizeof(T))) / one;
        const float z = 1.0f - std::abs(x) - std::abs(y);
        const float t = std::min(z, 0.0f);
        x -= std::copysign(t, x);
        y -= std::copysign(t, y);
        const float len = std::sqrt(x * x + y * y + z * z);
        store<T>(e, T(std::lround(x / len * max)));
        store<T>(e + sizeof(T), T(std::lround(y / len * max)));
        store<T>(e + 2 * sizeof(T), T(std::lround(z / len * max)));
    }
}

// Filter 2: three 16-bit components scaled by sqrt(2) and, in the fourth, 1.0 at the
// element's precision with the omitted (largest) component's index in its low two bits.
void quaternion(uint8_t* data, size_t count) {
    const float range = 1.0f / std::sqrt(2.0f);
    for (size_t i = 0; i < count; ++i) {
        uint8_t* e = data + i * 8;
        const int16_t w3 = load<int16_t>(e + 6);
        const float one = float(w3 | 3);
        const float x = float(load<int16_t>(e)) / one * range;
        const float y = float(load<int16_t>(e + 2)) / one * range;
        const float z = float(load<int16_t>(e + 4)) / one * range;
        const float w = std::sqrt(std::max(0.0f, 1.0f - x * x - y * y - z * z));
        const int largest = w3 & 3;
        int16_t q[4];
        q[(largest + 1) % 4] = int16_t(std::lround(x * 32767.0f));
        q[(largest + 2) % 4] = int16_t(std::lround(y * 32767.0f));
        q[(largest + 3) % 4] = int16_t(std::lround(z * 32767.0f));
        q[largest] = int16_t(std::lround(w * 32767.0f));
        std::memcpy(e, q, 8);
    }
}

// Filter 3: 32-bit words of a signed 8-bit exponent over a signed 24-bit mantissa, 2^e m.
void exponential(uint8_t* data, size_t words) {
    for (size_t i = 0; i < words; ++i) {
        const int32_t v = load<int32_t>(data + 4 * i);
        const int32_t e = v >> 24;
        const int32_t m = int32_t(uint32_t(v) << 8) >> 8;
        store<float>(data + 4 * i, std::ldexp(float(m), std::clamp(e, -100, 100)));
    }
}

} // namespace

void decode_meshopt(Model& m, const MeshoptPlaceholders& placeholders) {
    for (const auto& [b, length] : placeholders) {
        if (b >= m.buffers.size()) continue;
        if (length > limits::kMaxBuffersBytes)
            fail("buffers[" + str(b) + "]: " + str(length) + " bytes, over drt's limit");
        m.buffers[b].data.assign(size_t(length), 0);
    }
    for (size_t i = 0; i < m.bufferViews.size(); ++i) {
        tinygltf::BufferView& view = m.bufferViews[i];
        auto ext = view.extensions.find(kMeshopt);
        if (ext == view.extensions.end()) continue;
        const std::string where = "bufferViews[" + str(i) + "]";
        // The schema check has made these numbers and strings what the extension says (and
        // written integers beyond 32 bits as reals, which tinygltf keeps whole).
        const Value& c = ext->second;
        auto number = [&](const char* key) {
            return c.Has(key) ? uint64_t(c.Get(key).GetNumberAsDouble()) : uint64_t(0);
        };
        const size_t source = size_t(number("buffer"));
        const uint64_t offset = number("byteOffset"), length = number("byteLength");
        const uint64_t stride = number("byteStride"), count = number("count");
        const std::string mode = c.Get("mode").Get<std::string>();
        const std::string filter = c.Has("filter") ? c.Get("filter").Get<std::string>() : "NONE";
        if (source >= m.buffers.size() || offset > m.buffers[source].data.size() ||
            length > m.buffers[source].data.size() - offset)
            fail(where + ": its " + kMeshopt + " data lies outside buffer " + str(source));
        if (view.buffer < 0 || size_t(view.buffer) >= m.buffers.size() ||
            view.byteOffset > m.buffers[size_t(view.buffer)].data.size() ||
            count * stride > m.buffers[size_t(view.buffer)].data.size() - view.byteOffset)
            fail(where + ": its decoded bytes do not fit its buffer");
        std::vector<uint8_t> out(size_t(count * stride));
        const uint8_t* in = m.buffers[source].data.data() + offset;
        Reader r{in, in + length, where};
        if (mode == "ATTRIBUTES") {
            decode_attributes(r, size_t(count), size_t(stride), out.data());
            if (filter == "OCTAHEDRAL" && stride == 4) octahedral<int8_t>(out.data(), size_t(count));
            if (filter == "OCTAHEDRAL" && stride == 8) octahedral<int16_t>(out.data(), size_t(count));
            if (filter == "QUATERNION") quaternion(out.data(), size_t(count));
            if (filter == "EXPONENTIAL") exponential(out.data(), size_t(count * stride / 4));
        } else if (mode == "TRIANGLES") {
            decode_triangles(r, size_t(count), size_t(stride), out.data());
        } else {
            decode_indices(r, size_t(count), size_t(stride), out.data());
        }
        std::memcpy(m.buffers[size_t(view.buffer)].data.data() + view.byteOffset, out.data(),
                    out.size());
        view.extensions.erase(ext);
    }
}

} // namespace drt::gltf
