# tests/fuzz — libFuzzer targets (configure with -DDRT_FUZZ=ON and clang; tools/fuzz does it in
# build-fuzz/): fuzz_gltf takes any bytes as a .gltf/.glb file, fuzz_glb any bytes as the binary
# chunk of a GLB whose JSON fits it. Both run drt's loader and flatten() with ASan and UBSan.
# fuzz_partial takes any bytes as a partial render (the EXR drt merge and --resume read).
foreach(name gltf glb partial)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${DRT_WARNINGS})
  target_link_libraries(fuzz_${name} PRIVATE drt_core)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
