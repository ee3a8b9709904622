// tinygltf_impl.cpp — tinygltf's implementation compiled from Debian's header
// (/usr/include/tiny_gltf.h, libtinygltf-dev; its README.Debian describes this route), for the
// sanitized and fuzzing builds only (cmake/sanitizers.cmake): ASan, UBSan and libFuzzer's
// coverage then reach inside tinygltf. The normal build links libtinygltf.so instead.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
