// draco.cpp — KHR_draco_mesh_compression: a primitive's indices and attributes decoded from its
// Draco bitstream (Google's Draco library, Debian's libdraco-dev) into buffers of their own, so
// the rest of the loader reads them as it reads any accessor: the accessors keep their
// componentType, type and normalized flag (the extension's rule) and gain a bufferView. Every
// index and size the extension names is checked before it is used, and a stream that does
// not decode, or decodes to other counts than its accessors say, is one error line.
#include "scene/gltf_internal.h"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>

#include <cstring>
#include <limits>

namespace drt::gltf {

namespace {

constexpr const char* kDraco = "KHR_draco_mesh_compression";

// A new tightly packed buffer and its view (each vertex padded to 4 bytes, the glTF rule for
// vertex attributes); returns the view's index.
int add_view(Model& m, std::vector<unsigned char> bytes, size_t stride, int target) {
    tinygltf::Buffer buffer;
    buffer.data = std::move(bytes);
    m.buffers.push_back(std::move(buffer));
    tinygltf::BufferView view;
    view.buffer = int(m.buffers.size() - 1);
    view.byteOffset = 0;
    view.byteLength = m.buffers.back().data.size();
    view.byteStride = stride;
    view.target = target;
    m.bufferViews.push_back(std::move(view));
    return int(m.bufferViews.size() - 1);
}

// Every point's value of `attribute` as the accessor's components of type T, into `out` at
// `stride` bytes a point. Draco checks that each value fits T.
template <typename T>
bool copy_points(const draco::PointAttribute& attribute, uint32_t points, int components,
                 size_t stride, std::vector<unsigned char>& out) {
    T value[16];
    for (uint32_t i = 0; i < points; ++i) {
        const draco::AttributeValueIndex v = attribute.mapped_index(draco::PointIndex(i));
        if (!attribute.ConvertValue<T>(v, uint8_t(components), value)) return false;
        std::memcpy(out.data() + size_t(i) * stride, value, sizeof(T) * size_t(components));
    }
    return true;
}

bool copy_points(int type, const draco::PointAttribute& attribute, uint32_t points,
                 int components, size_t stride, std::vector<unsigned char>& out) {
    switch (type) {
    case kByte: return copy_points<int8_t>(attribute, points, components, stride, out);
    case kUByte: return copy_points<uint8_t>(attribute, points, components, stride, out);
    case kShort: return copy_points<int16_t>(attribute, points, components, stride, out);
    case kUShort: return copy_points<uint16_t>(attribute, points, components, stride, out);
    case kUInt: return copy_points<uint32_t>(attribute, points, components, stride, out);
    case kFloat: return copy_points<float>(attribute, points, components, stride, out);
    default: return false;
    }
}

void decode_primitive(Model& m, tinygltf::Primitive& p, const Value& ext, uint64_t& decoded,
                      const std::string& where) {
    if (!ext.IsObject()) fail(where + ": " + kDraco + " is not an object");
    const Value& view_value = ext.Get("bufferView");
    const Value& attributes = ext.Get("attributes");
    if (!view_value.IsInt() || view_value.Get<int>() < 0 ||
        size_t(view_value.Get<int>()) >= m.bufferViews.size())
        fail(where + ": " + kDraco + ".bufferView is not a bufferView of the file");
    if (!attributes.IsObject()) fail(where + ": " + kDraco + ".attributes is not an object");
    const tinygltf::BufferView& view = m.bufferViews[size_t(view_value.Get<int>())];
    if (view.buffer < 0 || size_t(view.buffer) >= m.buffers.size() ||
        view.byteOffset > m.buffers[size_t(view.buffer)].data.size() ||
        view.byteLength > m.buffers[size_t(view.buffer)].data.size() - view.byteOffset)
        fail(where + ": the bufferView of its " + kDraco + " data lies outside its buffer");

    draco::DecoderBuffer stream;
    stream.Init(reinterpret_cast<const char*>(m.buffers[size_t(view.buffer)].data.data() +
                                              view.byteOffset),
                view.byteLength);
    draco::Decoder decoder;
    auto result = decoder.DecodeMeshFromBuffer(&stream);
    if (!result.ok())
        fail(where + ": its Draco data does not decode (" + result.status().error_msg_string() +
             ")");
    const std::unique_ptr<draco::Mesh> mesh = std::move(result).value();
    const uint64_t points = mesh->num_points(), faces = mesh->num_faces();
    if (points == 0 || points > uint64_t(std::numeric_limits<int32_t>::max()) ||
        faces > uint64_t(std::numeric_limits<int32_t>::max()) / 3)
        fail(where + ": its Draco mesh has " + str(points) + " points and " + str(faces) +
             " faces");
    auto spend = [&](uint64_t bytes) {
        decoded += bytes;
        if (decoded > limits::kMaxDecodedBytes)
            fail(where + ": its Draco data decodes to over drt's limit of " +
                 str(limits::kMaxDecodedBytes >> 20) + " MiB");
    };

    // Indices: 32-bit, whatever the accessor said (its count and type are the stream's now).
    spend(faces * 3 * 4);
    std::vector<unsigned char> index_bytes(size_t(faces) * 3 * 4);
    for (uint64_t f = 0; f < faces; ++f)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh->face(draco::FaceIndex(uint32_t(f)))[k].value();
            if (v >= points) fail(where + ": its Draco mesh indexes past its points");
            std::memcpy(index_bytes.data() + (f * 3 + uint64_t(k)) * 4, &v, 4);
        }
    if (p.indices < 0) {
        m.accessors.emplace_back();
        p.indices = int(m.accessors.size() - 1);
    } else if (size_t(p.indices) >= m.accessors.size()) {
        fail(where + ": indices " + std::to_string(p.indices) + " is not an accessor");
    }
    tinygltf::Accessor& indices = m.accessors[size_t(p.indices)];
    indices.bufferView = add_view(m, std::move(index_bytes), 0, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    indices.byteOffset = 0;
    indices.componentType = kUInt;
    indices.type = TINYGLTF_TYPE_SCALAR;
    indices.normalized = false;
    indices.count = size_t(faces) * 3;
    indices.sparse = {};

    for (const std::string& name : attributes.Keys()) {
        const Value& id = attributes.Get(name);
        auto it = p.attributes.find(name);
        if (it == p.attributes.end())
            fail(where + ": " + kDraco + " decodes " + name + ", which the primitive lacks");
        if (it->second < 0 || size_t(it->second) >= m.accessors.size())
            fail(where + ": attribute " + name + " is not an accessor");
        const draco::PointAttribute* attribute =
            id.IsInt() && id.Get<int>() >= 0 ? mesh->GetAttributeByUniqueId(uint32_t(id.Get<int>()))
                                             : nullptr;
        if (!attribute) fail(where + ": " + name + " is not an attribute of its Draco mesh");
        tinygltf::Accessor& a = m.accessors[size_t(it->second)];
        const int components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
        const size_t size = component_size(a.componentType);
        if (components <= 0 || components > 4 || size == 0 || a.componentType == kUInt)
            fail(where + ": " + name + "'s accessor has no vertex attribute type");
        if (attribute->num_components() != components)
            fail(where + ": " + name + " has " + std::to_string(attribute->num_components()) +
                 " components in its Draco mesh, " + std::to_string(components) +
                 " in its accessor");
        const size_t stride = (size * size_t(components) + 3) / 4 * 4;
        spend(points * stride);
        std::vector<unsigned char> bytes(size_t(points) * stride, 0);
        if (!copy_points(a.componentType, *attribute, uint32_t(points), components, stride, bytes))
            fail(where + ": " + name + "'s Draco values do not fit its accessor's type");
        a.bufferView = add_view(m, std::move(bytes), stride, TINYGLTF_TARGET_ARRAY_BUFFER);
        a.byteOffset = 0;
        a.count = size_t(points);
        a.sparse = {};
    }
}

} // namespace

void decode_draco(Model& m, const DracoIndices& indices) {
    uint64_t decoded = 0;
    for (size_t mi = 0; mi < m.meshes.size(); ++mi)
        for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
            tinygltf::Primitive& p = m.meshes[mi].primitives[pi];
            auto ext = p.extensions.find(kDraco);
            if (ext == p.extensions.end()) continue;
            auto given = indices.find({mi, pi});
            if (given != indices.end()) p.indices = given->second;
            decode_primitive(m, p, ext->second, decoded, mesh_label(m, mi, pi));
            p.extensions.erase(ext);
        }
}

} // namespace drt::gltf
