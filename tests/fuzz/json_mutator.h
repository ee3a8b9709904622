// json_mutator.h — a structure-aware mutator for fuzz_gltf (libFuzzer's LLVMFuzzerCustomMutator):
// a JSON input is parsed and changed as a tree — a value replaced by a number at an edge drt
// checks (-1, 2^32, 2^64 - 1, 1e39, 1.0, ...) or by another type, wrapped in up to thousands
// of arrays or objects, duplicated, deleted, copied elsewhere, or given a glTF key it did not
// have — so the fuzzer reaches the classes of bugs byte flips rarely build: deep nesting,
// integer wrap-around, type confusion, floats that overflow when narrowed. Other inputs (GLB,
// malformed JSON), and a third of the JSON ones, get libFuzzer's own byte mutations.
// Everything here is iterative: the trees it builds are deeper than any recursion survives.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace drt::fuzz {

using nlohmann::json;

// JSON text of `root` without recursion (nlohmann's dump recurses once per level).
inline std::string dump_iterative(const json& root) {
    std::string out;
    struct Frame {
        const json* v;
        size_t next; // the next child to write
        json::const_iterator it;
    };
    std::vector<Frame> stack;
    auto open = [&](const json& v) {
        if (v.is_object()) {
            out += '{';
            stack.push_back({&v, 0, v.begin()});
        } else if (v.is_array()) {
            out += '[';
            stack.push_back({&v, 0, v.begin()});
        } else {
            out += v.dump(-1, ' ', false, json::error_handler_t::replace);
        }
    };
    open(root);
    while (!stack.empty()) {
        Frame& f = stack.back();
        if (f.it == f.v->end()) {
            out += f.v->is_object() ? '}' : ']';
            stack.pop_back();
            continue;
        }
        if (f.next++ > 0) out += ',';
        const json& child = *f.it;
        if (f.v->is_object()) {
            out += json(f.it.key()).dump(-1, ' ', false, json::error_handler_t::replace);
            out += ':';
        }
        ++f.it;
        open(child); // may grow the stack: `f` is not used after this
    }
    return out;
}

// Whether `v` has at most `limit` values in all (counted without recursion).
inline bool small(const json& v, size_t limit) {
    std::vector<const json*> stack = {&v};
    size_t n = 0;
    while (!stack.empty()) {
        const json* x = stack.back();
        stack.pop_back();
        if (++n > limit) return false;
        if (x->is_structured())
            for (const json& c : *x)
                stack.push_back(&c);
    }
    return true;
}

inline size_t mutate_json(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
    std::minstd_rand rng(seed);
    auto pick = [&](size_t n) { return size_t(rng() % n); };
    if (size == 0 || data[0] != '{' || pick(3) == 0) return LLVMFuzzerMutate(data, size, max_size);
    json doc = json::parse(data, data + size, nullptr, false);
    if (doc.is_discarded()) return LLVMFuzzerMutate(data, size, max_size);

    std::vector<json*> values; // every value, to choose one
    {
        std::vector<json*> stack = {&doc};
        while (!stack.empty()) {
            json* v = stack.back();
            stack.pop_back();
            values.push_back(v);
            if (v->is_structured())
                for (json& c : *v)
                    stack.push_back(&c);
        }
    }
    static const json edges[] = {-1,
                                 0,
                                 1,
                                 2147483647,
                                 2147483648ull,
                                 4294967295ull,
                                 4294967296ull,
                                 9007199254740993ull,
                                 18446744073709551615ull,
                                 -9223372036854775807ll - 1,
                                 1.0,
                                 0.5,
                                 -0.0,
                                 4294967296.0,
                                 3.4e38,
                                 3.5e38,
                                 1e39,
                                 -1e39,
                                 1e308,
                                 1e-45};
    static const char* keys[] = {"byteOffset",
                                 "byteStride",
                                 "byteLength",
                                 "bufferView",
                                 "buffer",
                                 "count",
                                 "componentType",
                                 "type",
                                 "indices",
                                 "mode",
                                 "mesh",
                                 "children",
                                 "extras",
                                 "extensions",
                                 "sparse",
                                 "sampler",
                                 "input",
                                 "output",
                                 "node",
                                 "path",
                                 "uri",
                                 "matrix",
                                 "rotation",
                                 "translation",
                                 "scale",
                                 "camera",
                                 "skin",
                                 "weights",
                                 "aspectRatio",
                                 "yfov",
                                 "znear",
                                 "zfar",
                                 "material",
                                 "attributes",
                                 "POSITION",
                                 "NORMAL",
                                 "drt",
                                 "sphere",
                                 "radius",
                                 "apertureRadius",
                                 "focusDistance",
                                 "shutterOpen",
                                 "shutterClose",
                                 "background",
                                 "intensity",
                                 "color",
                                 "light",
                                 "KHR_lights_punctual",
                                 "emissiveStrength",
                                 "ior",
                                 "scene",
                                 "nodes",
                                 "targets"};
    json& v = *values[pick(values.size())];
    switch (pick(7)) {
    case 0: // an edge number
        v = edges[pick(std::size(edges))];
        break;
    case 1: { // another type
        const json others[] = {"x", true, nullptr, json::array(), json::object(), "data:,"};
        v = others[pick(std::size(others))];
        break;
    }
    case 2: { // wrapped, a few times or thousands
        const size_t times = 1 + (pick(2) ? pick(4) : pick(20000));
        const bool arrays = pick(2);
        for (size_t i = 0; i < times; ++i) {
            json w = arrays ? json::array() : json::object();
            if (arrays)
                w.push_back(std::move(v));
            else
                w[keys[pick(std::size(keys))]] = std::move(v);
            v = std::move(w);
        }
        break;
    }
    case 3: // an element or member deleted
        if (v.is_array() && !v.empty())
            v.erase(pick(v.size()));
        else if (v.is_object() && !v.empty()) {
            auto it = v.begin();
            std::advance(it, long(pick(v.size())));
            v.erase(it);
        }
        break;
    case 4: // a key added, with an edge value or a small array
        if (v.is_object()) {
            json value = edges[pick(std::size(edges))];
            if (pick(3) == 0) value = json::array({value, value, value});
            v[keys[pick(std::size(keys))]] = value;
        }
        break;
    default: { // a copy of another value (small enough to copy; nlohmann's copy recurses)
        const json& u = *values[pick(values.size())];
        if (small(u, 2000)) {
            json copy = u;
            if (v.is_array() && pick(2))
                v.push_back(std::move(copy));
            else
                v = std::move(copy);
        }
        break;
    }
    }
    const std::string text = dump_iterative(doc);
    if (text.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
    std::memcpy(data, text.data(), text.size());
    return text.size();
}

} // namespace drt::fuzz
