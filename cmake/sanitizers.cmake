# cmake/sanitizers.cmake — the checked builds, each in its own build directory:
#   DRT_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer on everything (build-asan/,
#                    tools/test --sanitize); any report ends the process with an error.
#   DRT_FUZZ=ON      the same with clang, plus the libFuzzer targets of tests/fuzz (build-fuzz/,
#                    tools/fuzz).
# Both compile tinygltf from Debian's header (host/scene/tinygltf_impl.cpp) instead of linking
# libtinygltf.so, so that the sanitizers and the fuzzer's coverage see inside it too; the normal
# build links the library, the same version of the same code.
option(DRT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRT_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies DRT_SANITIZE)" OFF)

if(DRT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(DRT_SANITIZE ON)
endif()

set(DRT_TINYGLTF_FROM_HEADER ${DRT_SANITIZE})
if(DRT_SANITIZE)
  # -O1: quick to compile, fast enough to run, exact stacks (line tables only).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1
                      $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(DRT_SANITIZED=1)
endif()
if(DRT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
  # The gcc build is the -Werror gate; clang warns about other things, which must not stop a
  # fuzzing run.
  list(REMOVE_ITEM DRT_WARNINGS -Werror)
endif()
