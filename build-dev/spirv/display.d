/work/main/build-dev/spirv/display_spv.h: /work/main/shaders/display.comp /work/main/shaders/layout.h
