// fuzz_gltf.cpp — libFuzzer target: any bytes as a .gltf or .glb file (the GLB magic decides),
// through drt's whole loader (host/scene: the JSON scan, the schema checks, tinygltf, every
// reader) to the flattened scene and its BVH (drt::flatten), everything before the Vulkan
// device. Accepted scenes must pass check_scene.h; refusals must be one drt::Error line; any
// other exception, crash or sanitizer report is a finding. JSON inputs are mutated as trees
// too (json_mutator.h).
#include "check_scene.h"
#include "json_mutator.h"
#include "render/flatten.h"
#include "scene/gltf.h"

#include <cstdint>
#include <span>

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size,
                                          unsigned int seed) {
    return drt::fuzz::mutate_json(data, size, max_size, seed);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    drt::fuzz::load_and_check(std::span<const unsigned char>(data, size), "fuzz.gltf");
    return 0;
}
