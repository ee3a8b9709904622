cmake_minimum_required(VERSION 3.25)
project(drt VERSION 0.9.0 LANGUAGES CXX)

# The one build: host C++20, GLSL compute kernels compiled to SPIR-V and embedded in the binary.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The binary lands at build/drt (docs/conventions.md).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(glfw3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(draco REQUIRED) # Debian libdraco-dev: KHR_draco_mesh_compression (host/scene/draco.cpp)
find_package(SPIRV-Tools-opt REQUIRED) # Debian spirv-tools: freezing specialisation constants (host/vk/specialize.h)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp) # Debian libwebp-dev: EXT_texture_webp
find_package(GTest REQUIRED)
find_program(GLSLANG glslangValidator REQUIRED)

# Vulkan create-infos are written {VK_STRUCTURE_TYPE_...}: the rest zero-initialised on purpose.
set(DRT_WARNINGS -Wall -Wextra -Werror -Wno-missing-field-initializers)

# DRT_SANITIZE (ASan + UBSan) and DRT_FUZZ (libFuzzer targets): build-asan/, build-fuzz/.
include(cmake/sanitizers.cmake)

# drt_compile_shader(<out-var> <file.comp>): SPIR-V as a C header (array <name>_spv), with the
# #include dependencies tracked through glslang's depfile. glslang warnings fail the build too
# (cmake/glslang_strict.sh).
function(drt_compile_shader out src)
  get_filename_component(name ${src} NAME_WE)
  set(header ${CMAKE_BINARY_DIR}/spirv/${name}_spv.h)
  set(dep ${CMAKE_BINARY_DIR}/spirv/${name}.d)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/spirv
    COMMAND ${CMAKE_SOURCE_DIR}/cmake/glslang_strict.sh ${GLSLANG} --target-env vulkan1.1
            -I${CMAKE_SOURCE_DIR}/shaders --vn ${name}_spv --depfile ${dep} -o ${header} ${src}
    MAIN_DEPENDENCY ${src}
    DEPFILE ${dep}
    COMMENT "GLSL ${name}.comp"
    VERBATIM)
  set(${out} ${${out}} ${header} PARENT_SCOPE)
endfunction()

set(DRT_SPIRV)
drt_compile_shader(DRT_SPIRV ${CMAKE_SOURCE_DIR}/shaders/render.comp)
drt_compile_shader(DRT_SPIRV ${CMAKE_SOURCE_DIR}/shaders/display.comp)
drt_compile_shader(DRT_SPIRV ${CMAKE_SOURCE_DIR}/shaders/adaptive.comp)
# Every GLSL module compiles on its own, so each includes what it uses (not relying on the
# order a kernel happens to include them in): a one-line kernel per module, compiled and
# discarded.
file(GLOB DRT_GLSL_MODULES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)
set(DRT_MODULE_CHECKS)
foreach(module ${DRT_GLSL_MODULES})
  get_filename_component(name ${module} NAME_WE)
  set(wrapper ${CMAKE_BINARY_DIR}/glsl_modules/${name}_alone.comp)
  file(WRITE ${wrapper}.in "#version 460\n#extension GL_GOOGLE_include_directive : require\n"
       "#include \"${name}.glsl\"\nlayout(local_size_x = 1) in;\nvoid main() {}\n")
  configure_file(${wrapper}.in ${wrapper} COPYONLY)
  set(stamp ${CMAKE_BINARY_DIR}/glsl_modules/${name}.ok)
  add_custom_command(
    OUTPUT ${stamp}
    COMMAND ${CMAKE_SOURCE_DIR}/cmake/glslang_strict.sh ${GLSLANG} --target-env vulkan1.1
            -I${CMAKE_SOURCE_DIR}/shaders -o ${stamp}.spv ${wrapper}
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${module} ${DRT_GLSL_MODULES} ${CMAKE_SOURCE_DIR}/shaders/layout.h
    COMMENT "GLSL module ${name}.glsl on its own"
    VERBATIM)
  list(APPEND DRT_MODULE_CHECKS ${stamp})
endforeach()
add_custom_target(drt_shaders DEPENDS ${DRT_SPIRV} ${DRT_MODULE_CHECKS})

# drt's version and commit, regenerated at every build (cmake/version.cmake): partials
# record which build rendered them.
set(DRT_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/drt_version.h)
add_custom_target(drt_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DOUT=${DRT_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${DRT_VERSION_HEADER}
  COMMENT "drt version"
  VERBATIM)

# The host, one concept a file (README "How it works"): app/ (the commands), scene/ (reading
# glTF, one file per thing it reads: host/scene/gltf_internal.h lists them), render/ (packing
# for the kernels, the BVH, the renderer), vk/ (Vulkan), image/ (EXR, PNG), viewer/ (the
# window).
file(GLOB DRT_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/scene/*.cpp)
add_library(drt_core STATIC
  host/app/cli.cpp
  host/app/identity.cpp
  host/app/interrupt.cpp
  host/app/merge.cpp
  host/app/options.cpp
  host/app/setup.cpp
  host/app/stats.cpp
  host/image/image_io.cpp
  host/image/partial.cpp
  host/render/adaptive.cpp
  host/render/bindings.cpp
  host/render/bvh.cpp
  host/render/camera.cpp
  host/render/environment.cpp
  host/render/features.cpp
  host/render/film.cpp
  host/render/flatten.cpp
  host/render/geometry.cpp
  host/render/guiding.cpp
  host/render/lights.cpp
  host/render/materials.cpp
  host/render/motion.cpp
  host/render/renderer.cpp
  host/render/sampler.cpp
  host/render/textures.cpp
  ${DRT_SCENE_SOURCES}
  host/viewer/controls.cpp
  host/viewer/display.cpp
  host/viewer/picking.cpp
  host/viewer/progressive.cpp
  host/viewer/viewer.cpp
  host/viewer/window.cpp
  host/vk/buffer.cpp
  host/vk/context.cpp
  host/vk/device_select.cpp
  host/vk/kernel_cache.cpp
  host/vk/pipeline.cpp
  host/vk/specialize.cpp
  host/vk/swapchain.cpp
  host/vk/timer.cpp)
if(DRT_TINYGLTF_FROM_HEADER)
  target_sources(drt_core PRIVATE cmake/tinygltf_impl.cpp)
  set_source_files_properties(cmake/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS -w)
  set(DRT_TINYGLTF)
else()
  set(DRT_TINYGLTF TinyGLTF::TinyGLTF)
endif()
add_dependencies(drt_core drt_shaders drt_version)
target_include_directories(drt_core PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR}/shaders
                           ${CMAKE_BINARY_DIR}/spirv ${CMAKE_BINARY_DIR}/generated)
target_compile_options(drt_core PRIVATE ${DRT_WARNINGS})
target_compile_definitions(drt_core PUBLIC GLM_FORCE_RADIANS GLM_FORCE_DEPTH_ZERO_TO_ONE)
target_link_libraries(drt_core PUBLIC Vulkan::Vulkan glm::glm ${DRT_TINYGLTF}
                      nlohmann_json::nlohmann_json PkgConfig::STB OpenEXR::OpenEXR glfw
                      SPIRV-Tools-opt draco::draco PkgConfig::WEBP)

add_executable(drt host/app/main.cpp)
target_compile_options(drt PRIVATE ${DRT_WARNINGS})
target_link_libraries(drt PRIVATE drt_core)

# tools/bench's yardstick: the same camera rays and BVH traced by scalar C++ on every core.
add_executable(drt_native tools/native_trace.cpp)
target_compile_options(drt_native PRIVATE ${DRT_WARNINGS})
target_link_libraries(drt_native PRIVATE drt_core)

enable_testing()
add_subdirectory(tests)
if(DRT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
