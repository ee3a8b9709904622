// json_scan.cpp — the first look at a glTF file's JSON text (RFC 8259), on its raw bytes before
// any parser runs: how deep arrays and objects nest and how many values there are, against
// limits::kMaxJsonDepth and kMaxJsonValues. nlohmann's parser is iterative, but tinygltf
// converts extras and extension values recursively, so depth must be refused here, in one
// pass with no allocation. Malformed JSON is left for the parser to report.
#include "scene/gltf_internal.h"

namespace drt::gltf {

void scan_json(std::string_view text) {
    size_t depth = 0;
    uint64_t values = 1; // the top-level value
    bool in_string = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i; // the escaped character cannot end the string
            else if (c == '"')
                in_string = false;
            continue;
        }
        switch (c) {
        case '"':
            in_string = true;
            break;
        case '[':
        case '{':
            if (++depth > limits::kMaxJsonDepth)
                fail("JSON nests deeper than drt's limit of " + str(limits::kMaxJsonDepth) +
                     " levels (at byte " + str(i) + ")");
            break;
        case ']':
        case '}':
            if (depth > 0) --depth;
            break;
        case ',': // each separates one more element or member
        case ':': // a member's key and its value
            if (++values > limits::kMaxJsonValues)
                fail("JSON has more than drt's limit of " + str(limits::kMaxJsonValues) +
                     " values (at byte " + str(i) + ")");
            break;
        default:
            break;
        }
    }
}

} // namespace drt::gltf
