// tests/data/gltf/fuzz/expected.inc — each fuzzer reproducer in this folder and a fragment of the
// one-line error drt now gives for it (tests/host/test_gltf_hardening.cpp reads this table;
// docs/reliability.md tells what each found and how it was fixed).
// Found by fuzz_gltf (json_mutator.h) on the loader before the hardening, within minutes:
// tinygltf's recursive conversion of extras (ParseJsonAsValue) overflowed the stack ...
{"extras_recursion_in_tinygltf.gltf", "JSON nests deeper than drt's limit of 64 levels"},
// ... and so did drt's own re-serialisation of the JSON (nlohmann's dump recurses), reached when
// an accessor of unknown type made drt rewrite the document ...
{"deep_json_rewritten_by_drt.gltf", "JSON nests deeper than drt's limit of 64 levels"},
// ... and KHR_materials_ior's ior of 1e39 became an infinite index of refraction.
{"ior_overflows_a_float.gltf",
 "materials[3].extensions.KHR_materials_ior.ior (material 'water'): 1e+39 does not fit a 32-bit "
 "float"},
