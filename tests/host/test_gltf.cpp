// test_gltf.cpp — the glTF loader (host/scene/gltf.cpp) and animation posing
// (host/scene/animation.cpp): Khronos sample models load with the right geometry and warnings,
// every validator test file is refused with one line (or loads, where the validator only warns),
// and drt's own scenes (tests/data/gltf/drt, made by make.py) pin each scene convention.
#include "scene/animation.h"
#include "scene/gltf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace {

using drt::Scene;

std::string data(const std::string& rel) {
    return std::string(DRT_TEST_DATA) + "/gltf/" + rel;
}

Scene load(const std::string& rel, const std::string& camera = "") {
    drt::LoadOptions options;
    options.camera = camera;
    return drt::load_gltf(data(rel), options);
}

// The message of the drt::Error that loading throws ("" if it loads): checked to be one line
// that starts with the path.
std::string load_error(const std::string& rel, const std::string& camera = "") {
    try {
        load(rel, camera);
    } catch (const drt::Error& e) {
        std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        EXPECT_EQ(what.find('\r'), std::string::npos) << what;
        EXPECT_EQ(what.rfind(data(rel) + ": ", 0), 0u) << what;
        EXPECT_GT(what.size(), data(rel).size() + 2) << "empty reason: " << what;
        return what;
    } catch (const std::exception& e) {
        ADD_FAILURE() << rel << " threw something other than drt::Error: " << e.what();
        return e.what();
    }
    return "";
}

#define EXPECT_ERROR_HAS(rel, text)                                                                \
    do {                                                                                           \
        std::string msg_ = load_error(rel);                                                        \
        EXPECT_NE(msg_.find(text), std::string::npos) << "message: '" << msg_ << "'";              \
    } while (0)

bool has_warning(const Scene& s, const std::string& text) {
    for (const auto& w : s.warnings)
        if (w.find(text) != std::string::npos) return true;
    return false;
}

void expect_vec(const glm::vec3& got, const glm::vec3& want, float tol = 1e-5f) {
    EXPECT_NEAR(got.x, want.x, tol);
    EXPECT_NEAR(got.y, want.y, tol);
    EXPECT_NEAR(got.z, want.z, tol);
}

glm::vec3 face_normal(const drt::Triangle& t) {
    return glm::normalize(glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]));
}

const drt::Sphere* sphere_of(const Scene& s, uint32_t node) {
    for (const auto& sp : s.spheres)
        if (sp.node == node) return &sp;
    return nullptr;
}

// ---- Khronos sample models ---------------------------------------------------------------------

TEST(GltfSamples, EveryValidFileLoadsWithItsTriangleCount) {
    const struct {
        const char* file;
        size_t triangles;
    } cases[] = {
        {"Triangle.gltf", 1},           {"TriangleWithoutIndices.gltf", 1},
        {"SimpleMeshes.gltf", 2},       {"Box.gltf", 12},
        {"BoxVertexColors.gltf", 12},   {"AnimatedTriangle.gltf", 1},
        {"BoxAnimated.gltf", 62 + 192}, {"Cameras.gltf", 2},
        {"BoxTextured.gltf", 12},       {"SimpleSkin.gltf", 8},
        {"SimpleMorph.gltf", 1},        {"SimpleSparseAccessor.gltf", 12},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.file);
        Scene s;
        ASSERT_NO_THROW(s = load(std::string("valid/") + c.file));
        EXPECT_EQ(s.triangles.size(), c.triangles);
        EXPECT_TRUE(s.spheres.empty());
        ASSERT_FALSE(s.materials.empty());
        std::set<std::string> unique(s.warnings.begin(), s.warnings.end());
        EXPECT_EQ(unique.size(), s.warnings.size()) << "duplicate warnings";
        for (const auto& t : s.triangles)
            EXPECT_LT(t.material, s.materials.size());
        EXPECT_LE(s.bounds_lo.x, s.bounds_hi.x);
    }
}

TEST(GltfSamples, TriangleHasFaceNormalsDefaultMaterialAndBlackBackground) {
    Scene s = load("valid/Triangle.gltf");
    ASSERT_EQ(s.triangles.size(), 1u);
    const auto& t = s.triangles[0];
    EXPECT_FALSE(t.has_normals);
    EXPECT_EQ(t.material, 0u);
    expect_vec(t.p[0], {0, 0, 0});
    expect_vec(t.p[1], {1, 0, 0});
    expect_vec(t.p[2], {0, 1, 0});
    for (const auto& n : t.n)
        expect_vec(n, {0, 0, 1});
    ASSERT_EQ(s.materials.size(), 1u);
    expect_vec(s.materials[0].base_color, glm::vec3(0.8f));
    EXPECT_EQ(s.materials[0].metallic, 0.0f);
    EXPECT_EQ(s.materials[0].roughness, 1.0f);
    expect_vec(s.background, {0, 0, 0});
    EXPECT_TRUE(s.warnings.empty());
}

TEST(GltfSamples, SimpleMeshesSecondInstanceIsTranslated) {
    Scene s = load("valid/SimpleMeshes.gltf"); // no top-level "scene": scenes[0]
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_TRUE(s.triangles[0].has_normals);
    EXPECT_EQ(s.triangles[0].node, 0u);
    EXPECT_EQ(s.triangles[1].node, 1u);
    for (int k = 0; k < 3; ++k)
        expect_vec(s.triangles[1].p[k], s.triangles[0].p[k] + glm::vec3(1, 0, 0));
}

TEST(GltfSamples, BoxZUpMatrixIsApplied) {
    Scene s = load("valid/Box.gltf");
    ASSERT_EQ(s.triangles.size(), 12u);
    // The file's first triangle (-.5,-.5,.5) (.5,-.5,.5) (-.5,.5,.5), normal +Z, under the
    // parent's Z-up to Y-up matrix (x, y, z) -> (x, z, -y).
    const auto& t = s.triangles[0];
    expect_vec(t.p[0], {-0.5f, 0.5f, 0.5f});
    expect_vec(t.p[1], {0.5f, 0.5f, 0.5f});
    expect_vec(t.p[2], {-0.5f, 0.5f, -0.5f});
    EXPECT_TRUE(t.has_normals);
    for (const auto& n : t.n)
        expect_vec(n, {0, 1, 0});
    expect_vec(s.bounds_lo, glm::vec3(-0.5f));
    expect_vec(s.bounds_hi, glm::vec3(0.5f));
    // glTF's own defaults for what the material leaves out: metallic 1, roughness 1.
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(t.material, 1u);
    expect_vec(s.materials[1].base_color, {0.8f, 0.0f, 0.0f});
    EXPECT_EQ(s.materials[1].metallic, 1.0f);
    EXPECT_EQ(s.materials[1].roughness, 1.0f);
}

TEST(GltfSamples, IgnoredFeaturesAreWarned) {
    // Textures and vertex colours are read (test_textures.cpp): no warning.
    const Scene textured = load("valid/BoxTextured.gltf");
    EXPECT_TRUE(textured.warnings.empty()) << textured.warnings[0];
    ASSERT_EQ(textured.images.size(), 1u);
    EXPECT_TRUE(textured.images[0].ok());
    EXPECT_TRUE(textured.materials[1].base_color_texture.used());
    EXPECT_TRUE(has_warning(load("valid/SimpleSkin.gltf"), "skins (1) ignored"));
    EXPECT_TRUE(has_warning(load("valid/SimpleMorph.gltf"), "morph targets ignored"));
    EXPECT_FALSE(has_warning(load("valid/BoxVertexColors.gltf"), "vertex colours"));
    EXPECT_TRUE(load("valid/Cameras.gltf").warnings.empty()); // its orthographic camera is read
    EXPECT_TRUE(load("valid/Box.gltf").warnings.empty());
}

TEST(GltfSamples, CamerasGivesItsFirstCameraThePerspectiveOne) {
    Scene s = load("valid/Cameras.gltf");
    EXPECT_FALSE(s.default_camera);
    EXPECT_NEAR(s.camera.yfov, 0.7f, 1e-6f);
    EXPECT_EQ(s.camera.aspect, 1.0f);
    expect_vec(s.camera.position, {0.5f, 0.5f, 3.0f});
    expect_vec(s.camera.forward, {0, 0, -1});
    expect_vec(s.camera.up, {0, 1, 0});
    expect_vec(s.camera.right, {1, 0, 0});
    EXPECT_EQ(s.camera.aperture_radius, 0.0f);
    EXPECT_EQ(s.camera.focus_distance, 1.0f);
    EXPECT_EQ(s.camera.ymag, 0.0f);
    EXPECT_EQ(s.camera_names.size(), 2u); // and the orthographic one after it
}

TEST(GltfSamples, AnimatedTriangleAtTimeZeroIsItsFirstKeyframe) {
    Scene s = load("valid/AnimatedTriangle.gltf");
    EXPECT_EQ(s.animation_count, 1u);
    EXPECT_EQ(s.animated_nodes, 1u);
    ASSERT_EQ(s.triangles.size(), 1u);
    // The first rotation key is the identity.
    expect_vec(s.triangles[0].p[0], {0, 0, 0});
    expect_vec(s.triangles[0].p[1], {1, 0, 0});
    expect_vec(s.triangles[0].p[2], {0, 1, 0});
}

TEST(GltfSamples, SparseAccessorValuesAreApplied) {
    Scene s = load("valid/SimpleSparseAccessor.gltf");
    // Without the sparse substitution every y is 0 or 1; vertices 8, 10, 12 move up to y = 4.
    EXPECT_EQ(s.bounds_hi.y, 4.0f);
    std::set<std::tuple<float, float, float>> points;
    for (const auto& t : s.triangles)
        for (const auto& p : t.p)
            points.insert({p.x, p.y, p.z});
    EXPECT_TRUE(points.count({1.0f, 2.0f, 0.0f}));
    EXPECT_TRUE(points.count({3.0f, 3.0f, 0.0f}));
    EXPECT_TRUE(points.count({5.0f, 4.0f, 0.0f}));
    EXPECT_FALSE(points.count({1.0f, 1.0f, 0.0f})); // vertex 8's base value, replaced
}

// ---- glTF-Validator test files -----------------------------------------------------------------

TEST(GltfInvalid, EachFileIsRefusedWithOneLineOrLoadsWhereOnlyWarned) {
    const struct {
        const char* file;
        bool loads; // the validator calls it only a warning: drt loads it and skips the part
    } cases[] = {
        {"KHR_lights_punctual_light_spot_invalid_angles.gltf", false},
        {"accessor_byteoffset_no_bufferview.gltf", false},
        {"accessor_empty_object.gltf", false},
        {"accessor_unknown_type.gltf", true},
        {"asset_1_0_version.gltf", false},
        {"asset_empty.gltf", false},
        {"asset_invalid_version.gltf", false},
        {"buffer_empty_object.gltf", false},
        {"buffer_invalid_object.gltf", false},
        {"buffer_invalid_uri_data.gltf", false},
        {"buffer_invalid_uri_data_bytelength.gltf", false},
        {"buffer_invalid_uri_data_mime.gltf", false},
        {"buffer_view_empty_object.gltf", false},
        {"buffer_view_invalid_length.gltf", false},
        {"buffer_view_invalid_stride_too_big.gltf", false},
        {"buffer_view_invalid_stride_wrong_target.gltf", false},
        {"buffer_view_unresolved_buffer.gltf", false},
        {"buffer_zero_bytelength.gltf", false},
        {"gltf_invalid_extensions_arrays.gltf", false},
        {"gltf_undefined_used_extensions.gltf", false},
        {"image_invalid_data_uri.gltf", false},
        {"mesh_indices_invalid_format.gltf", false},
        {"mesh_position_accessor_invalid_format.gltf", false},
        {"mesh_primitive_no_position.gltf", true},
        {"mesh_unresolved_indices.gltf", false},
        {"node_node_loop.gltf", false},
        {"node_node_loop_scene.gltf", false},
        {"node_node_parent_override.gltf", false},
        {"node_unresolved_child_node.gltf", false},
        {"node_unresolved_mesh.gltf", false},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.file);
        std::string msg = load_error(std::string("invalid/") + c.file);
        if (c.loads)
            EXPECT_EQ(msg, "");
        else
            EXPECT_NE(msg, "");
    }
}

TEST(GltfInvalid, MessagesNameWhatIsWrong) {
    EXPECT_ERROR_HAS("invalid/node_node_loop.gltf", "node 0");
    EXPECT_ERROR_HAS("invalid/node_node_loop.gltf", "loop");
    EXPECT_ERROR_HAS("invalid/node_node_parent_override.gltf", "node 2 has two parents");
    EXPECT_ERROR_HAS("invalid/gltf_undefined_used_extensions.gltf", "_test_extension2");
    EXPECT_ERROR_HAS("invalid/KHR_lights_punctual_light_spot_invalid_angles.gltf",
                     "outerConeAngle");
    EXPECT_ERROR_HAS("invalid/mesh_position_accessor_invalid_format.gltf",
                     "POSITION must be VEC3 FLOAT");
    EXPECT_ERROR_HAS("invalid/buffer_view_invalid_length.gltf", "bufferViews[0]");
    EXPECT_ERROR_HAS("invalid/asset_1_0_version.gltf", "1.0");
    EXPECT_ERROR_HAS("invalid/buffer_zero_bytelength.gltf", "buffers[0].byteLength: 0");
}

TEST(GltfInvalid, WarnedFilesSayWhatWasSkipped) {
    EXPECT_TRUE(has_warning(load("invalid/accessor_unknown_type.gltf"), "unknown type (2)"));
    EXPECT_TRUE(
        has_warning(load("invalid/mesh_primitive_no_position.gltf"), "without POSITION (1)"));
}

// ---- Files, containers, limits -----------------------------------------------------------------

TEST(GltfFiles, GlbIsToldApartByItsMagic) {
    for (const char* f : {"drt/triangle.glb", "drt/glb_named.gltf", "drt/json_named.glb"}) {
        SCOPED_TRACE(f);
        Scene s;
        ASSERT_NO_THROW(s = load(f));
        ASSERT_EQ(s.triangles.size(), 1u);
    }
    expect_vec(load("drt/triangle.glb").triangles[0].p[1], {1, 0, -1});
}

TEST(GltfFiles, UnreadableFilesAreOneLineErrors) {
    EXPECT_ERROR_HAS("drt/does_not_exist.gltf", "no such file");
    EXPECT_ERROR_HAS("drt", "directory");
    EXPECT_ERROR_HAS("drt/make.py", "malformed JSON");
    EXPECT_ERROR_HAS("drt/malformed.gltf", "malformed JSON");
    EXPECT_ERROR_HAS("drt/glb_truncated.glb", "truncated");
    EXPECT_ERROR_HAS("drt/number_overflow.gltf", "1e400");
}

TEST(GltfFiles, BadGeometryIsRefused) {
    EXPECT_ERROR_HAS("drt/nan_position.gltf", "POSITION contains NaN");
    EXPECT_ERROR_HAS("drt/index_out_of_range.gltf", "index 5 is out of range");
    EXPECT_ERROR_HAS("drt/unknown_required_extension.gltf", "KHR_texture_basisu");
    EXPECT_ERROR_HAS("drt/overflowing_transform.gltf", "node 'far'");
    EXPECT_ERROR_HAS("drt/animated_matrix_node.gltf", "node 'animated_matrix'");
}

TEST(GltfFiles, TooLargeScenesAreRefusedBeforeDecoding) {
    EXPECT_ERROR_HAS("drt/too_many_triangles.gltf", "too large: 35000000 triangles");
    EXPECT_ERROR_HAS("drt/too_many_instances.gltf", "too large: 34000000 triangles");
}

// ---- Geometry conventions ----------------------------------------------------------------------

TEST(GltfGeometry, StripsAndFansBecomeTrianglesLinesAreSkipped) {
    Scene s = load("drt/modes.gltf");
    ASSERT_EQ(s.triangles.size(), 2u + 3u);
    for (const auto& t : s.triangles)
        expect_vec(face_normal(t), {0, 0, 1}); // windings agree
    EXPECT_TRUE(has_warning(s, "point and line primitives (2) skipped"));
}

TEST(GltfGeometry, NormalsUseTheInverseTransposeAndMirrorsKeepTheFront) {
    Scene s = load("drt/mirror.gltf");
    ASSERT_EQ(s.triangles.size(), 2u);
    const float h = std::sqrt(0.5f);
    // scale (-1, 1, 1): the triangle still faces +Z, the normal (h, 0, h) becomes (-h, 0, h).
    const auto& m = s.triangles[0];
    expect_vec(face_normal(m), {0, 0, 1});
    for (const auto& n : m.n)
        expect_vec(n, {-h, 0, h});
    // scale (2, 1, 1): inverse transpose diag(1/2, 1, 1), so (h, 0, h) -> normalize(1/2, 0, 1).
    for (const auto& n : s.triangles[1].n)
        expect_vec(n, glm::normalize(glm::vec3(0.5f, 0, 1)));
}

TEST(GltfGeometry, SpheresTakeTheNodeTransformAndMaterial) {
    Scene s = load("drt/spheres.gltf");
    ASSERT_EQ(s.spheres.size(), 3u);
    ASSERT_EQ(s.materials.size(), 3u);
    // "ball" (node 0): parent translation (1,2,3) and scale 2, own translation (1,0,0).
    const drt::Sphere* ball = sphere_of(s, 0);
    ASSERT_NE(ball, nullptr);
    expect_vec(ball->center, {3, 2, 3});
    EXPECT_FLOAT_EQ(ball->radius, 1.0f);
    EXPECT_EQ(ball->material, 2u); // file material 1 ("blue")
    EXPECT_EQ(s.materials[2].name, "blue");
    const drt::Sphere* plain = sphere_of(s, 2);
    ASSERT_NE(plain, nullptr);
    EXPECT_EQ(plain->material, 0u);
    expect_vec(plain->center, {0, -5, 0});
    // "both" carries a mesh and a sphere; both are there.
    const drt::Sphere* both = sphere_of(s, 3);
    ASSERT_NE(both, nullptr);
    EXPECT_EQ(both->material, 1u);
    ASSERT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.triangles[0].node, 3u);
    expect_vec(s.triangles[0].p[0], {0, 0, -4});
    expect_vec(s.bounds_lo, {-1, -6, -4.25f});
    expect_vec(s.bounds_hi, {4, 3, 4});
}

TEST(GltfGeometry, SphereErrorsNameTheNode) {
    EXPECT_ERROR_HAS("drt/sphere_nonuniform_scale.gltf", "node 'squashed'");
    EXPECT_ERROR_HAS("drt/sphere_nonuniform_scale.gltf", "uniform scale");
    EXPECT_ERROR_HAS("drt/sphere_bad_material.gltf", "material");
    EXPECT_ERROR_HAS("drt/sphere_negative_radius.gltf", "radius");
    EXPECT_ERROR_HAS("drt/sphere_scale_animated_nonuniform.gltf", "node 'stretched'");
    EXPECT_ERROR_HAS("drt/sphere_scale_animated_nonuniform.gltf", "within the shutter");
    // The same animation with the shutter closed: the scene is posed at time 0, uniform there.
    EXPECT_EQ(load("drt/sphere_scale_animated_after_shutter.gltf").spheres.size(), 1u);
    EXPECT_ERROR_HAS("drt/sphere_blend_emitter_double_sided.gltf", "node 'lantern'");
    EXPECT_ERROR_HAS("drt/sphere_blend_emitter_double_sided.gltf", "BLEND");
}

TEST(GltfGeometry, AMaskedSphereBelowItsCutoffIsCutOutWhole) {
    // DESIGN.md: "alphaMode MASK is a cutout for every ray". A sphere's coverage is its factor's
    // alpha everywhere (spheres take no textures): 0.3 below the cutoff 0.5 leaves nothing of
    // "cut"; "kept" (0.7) and the BLEND "veil" (0.3, stochastic) stay.
    Scene s = load("drt/sphere_alpha.gltf");
    ASSERT_EQ(s.spheres.size(), 2u);
    EXPECT_EQ(sphere_of(s, 0), nullptr);
    ASSERT_NE(sphere_of(s, 1), nullptr);
    ASSERT_NE(sphere_of(s, 2), nullptr);
    EXPECT_EQ(s.materials[sphere_of(s, 2)->material].alpha_mode, drt::AlphaMode::Blend);
}

// ---- Materials and background ------------------------------------------------------------------

TEST(GltfMaterials, FileMaterialsFollowGltfDefaultsAndExtensions) {
    Scene s = load("drt/materials.gltf");
    ASSERT_EQ(s.materials.size(), 6u);
    const auto& dflt = s.materials[0];
    expect_vec(dflt.base_color, glm::vec3(0.8f));
    EXPECT_EQ(dflt.metallic, 0.0f);
    const auto& empty = s.materials[1];
    EXPECT_EQ(empty.name, "empty");
    expect_vec(empty.base_color, glm::vec3(1.0f));
    EXPECT_EQ(empty.metallic, 1.0f);
    EXPECT_EQ(empty.roughness, 1.0f);
    EXPECT_FALSE(empty.emits());
    EXPECT_EQ(empty.transmission, 0.0f);
    EXPECT_EQ(empty.ior, 1.5f);
    EXPECT_FALSE(empty.double_sided);
    expect_vec(s.materials[2].emission, {10.0f, 5.0f, 0.0f}); // factor x emissiveStrength
    EXPECT_TRUE(s.materials[2].emits());
    EXPECT_EQ(s.materials[3].transmission, 1.0f);
    EXPECT_EQ(s.materials[3].ior, 1.5f); // KHR_materials_ior's default
    EXPECT_EQ(s.materials[4].transmission, 0.5f);
    EXPECT_FLOAT_EQ(s.materials[4].ior, 1.33f);
    const auto& matte = s.materials[5];
    expect_vec(matte.base_color, {0.2f, 0.3f, 0.4f});
    EXPECT_EQ(matte.metallic, 0.0f);
    EXPECT_EQ(matte.roughness, 0.5f);
    EXPECT_TRUE(matte.double_sided);
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[0].material, 0u); // no material: drt's default
    EXPECT_EQ(s.triangles[1].material, 2u); // file material 1
    EXPECT_TRUE(has_warning(s, "extension EXT_drt_test_unknown ignored"));
    EXPECT_EQ(matte.alpha_mode, drt::AlphaMode::Blend); // stochastic transparency
    EXPECT_FALSE(has_warning(s, "alpha"));
    EXPECT_FALSE(has_warning(s, "KHR_materials"));
}

TEST(GltfMaterials, BackgroundComesFromSceneExtras) {
    expect_vec(load("drt/materials.gltf").background, {0.1f, 0.2f, 0.3f});
    EXPECT_ERROR_HAS("drt/background_negative.gltf", "background");
    EXPECT_ERROR_HAS("drt/material_out_of_range.gltf", "material 'hot': emissiveFactor");
    // Above glTF's bound of 1 the factor is used as given (docs/conventions.md: the radiance is
    // emissiveFactor x emissiveStrength), with a warning.
    Scene bright = load("drt/material_bright.gltf");
    expect_vec(bright.materials[1].emission, {2.0f, 0.5f, 0.0f});
    EXPECT_TRUE(has_warning(bright, "emissiveFactor above 1"));
}

// ---- Cameras -----------------------------------------------------------------------------------

TEST(GltfCameras, FirstCameraInTraversalWithObjectExtrasFirst) {
    Scene s = load("drt/cameras.gltf");
    EXPECT_FALSE(s.default_camera);
    EXPECT_EQ(s.camera.node_name, "Alpha");
    EXPECT_EQ(s.camera.camera_name, "Beta");
    // The camera object's extras win over its node's (apertureRadius 9 there).
    EXPECT_FLOAT_EQ(s.camera.aperture_radius, 0.1f);
    EXPECT_FLOAT_EQ(s.camera.focus_distance, 4.0f);
    EXPECT_EQ(s.camera.shutter_open, 0.0f);
    EXPECT_EQ(s.camera.shutter_close, 1.0f);
    EXPECT_FLOAT_EQ(s.camera.yfov, 0.8f);
    EXPECT_FLOAT_EQ(s.camera.aspect, 1.5f);
    // Rotated 90 degrees about +Y and scaled 3: unit axes, the scale does not leak in.
    expect_vec(s.camera.position, {1, 2, 3});
    expect_vec(s.camera.forward, {-1, 0, 0});
    expect_vec(s.camera.right, {0, 0, -1});
    expect_vec(s.camera.up, {0, 1, 0});
    EXPECT_EQ(s.camera.ymag, 0.0f); // perspective
    const std::vector<std::string> names = {"Alpha/Beta", "Beta/Gamma", "DeltaNode/Delta",
                                            "OrthoNode/Ortho"};
    EXPECT_EQ(s.camera_names, names);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
}

TEST(GltfCameras, AnOrthographicCameraGivesItsViewsHalfHeightAndAspect) {
    // xmag 3, ymag 1.5: a view 6 x 3 scene units, ymag its half height, the image 2:1.
    Scene s = load("drt/cameras.gltf", "Ortho");
    EXPECT_EQ(s.camera.node_name, "OrthoNode");
    EXPECT_FLOAT_EQ(s.camera.ymag, 1.5f);
    EXPECT_FLOAT_EQ(s.camera.aspect, 2.0f);
    expect_vec(s.camera.forward, {0, 0, -1});
}

TEST(GltfCameras, SelectionByNodeNameThenCameraName) {
    // "Beta" is node Beta's name and node Alpha's camera's name: the node name wins. Its camera
    // object has no extras, so the node's extras give lens and shutter.
    Scene beta = load("drt/cameras.gltf", "Beta");
    EXPECT_EQ(beta.camera.node_name, "Beta");
    EXPECT_FLOAT_EQ(beta.camera.aperture_radius, 0.2f);
    EXPECT_FLOAT_EQ(beta.camera.focus_distance, 2.0f);
    EXPECT_FLOAT_EQ(beta.camera.shutter_open, 0.25f);
    EXPECT_FLOAT_EQ(beta.camera.shutter_close, 0.5f);
    expect_vec(beta.camera.position, {0, 0, 5});
    // A camera name: camera "Delta" on node "DeltaNode", extras without "drt": defaults.
    Scene delta = load("drt/cameras.gltf", "Delta");
    EXPECT_EQ(delta.camera.node_name, "DeltaNode");
    EXPECT_EQ(delta.camera.aperture_radius, 0.0f);
    EXPECT_EQ(delta.camera.focus_distance, 1.0f);
    EXPECT_EQ(delta.camera.shutter_open, 0.0f);
    EXPECT_EQ(delta.camera.shutter_close, 0.0f);
    EXPECT_EQ(delta.camera.aspect, 0.0f);
    EXPECT_EQ(load("drt/cameras.gltf", "DeltaNode").camera.camera_name, "Delta");
}

TEST(GltfCameras, UnknownCameraListsTheNames) {
    std::string msg = load_error("drt/cameras.gltf", "Nope");
    EXPECT_NE(msg.find("'Nope'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Alpha/Beta, Beta/Gamma, DeltaNode/Delta, OrthoNode/Ortho"),
              std::string::npos)
        << msg;
    EXPECT_NE(load_error("valid/Box.gltf", "Any").find("none"), std::string::npos);
}

TEST(GltfCameras, BadLensAndShutterNameTheField) {
    EXPECT_ERROR_HAS("drt/camera_negative_aperture.gltf", "apertureRadius");
    EXPECT_ERROR_HAS("drt/camera_aperture_without_focus.gltf", "focusDistance");
    EXPECT_ERROR_HAS("drt/camera_zero_focus.gltf", "focusDistance");
    EXPECT_ERROR_HAS("drt/camera_shutter_reversed.gltf", "shutterClose");
    EXPECT_ERROR_HAS("drt/camera_shutter_not_number.gltf", "shutterOpen");
}

TEST(GltfCameras, DefaultCameraFramesTheBounds) {
    const float yfov = std::numbers::pi_v<float> / 4.0f;
    Scene s = load("drt/no_camera.gltf");
    EXPECT_TRUE(s.default_camera);
    EXPECT_FLOAT_EQ(s.camera.yfov, yfov);
    EXPECT_EQ(s.camera.aspect, 0.0f);
    expect_vec(s.camera.forward, {0, 0, -1});
    expect_vec(s.camera.up, {0, 1, 0});
    expect_vec(s.camera.right, {1, 0, 0});
    // A unit sphere at (1,2,3): bounds (0,1,2)..(2,3,4), half diagonal sqrt(3).
    const float r = std::sqrt(3.0f);
    expect_vec(s.camera.position, {1, 2, 3 + r / std::sin(yfov / 2)}, 1e-4f);
    EXPECT_TRUE(s.camera_names.empty());
    // Nothing at all: centre 0, r = 1.
    expect_vec(load("drt/empty_scene.gltf").camera.position, {0, 0, 1 / std::sin(yfov / 2)}, 1e-4f);
    EXPECT_TRUE(load("valid/Box.gltf").default_camera);
}

// ---- Punctual lights ---------------------------------------------------------------------------

TEST(GltfLights, PunctualLightsTakeTheirNodes) {
    Scene s = load("drt/lights.gltf");
    ASSERT_EQ(s.punctual_lights.size(), 4u);
    const auto& bulb = s.punctual_lights[0];
    EXPECT_EQ(bulb.kind, drt::PunctualKind::Point);
    EXPECT_EQ(bulb.name, "bulb");
    expect_vec(bulb.position, {0, 3, 0});
    expect_vec(bulb.intensity, {4.0f, 2.0f, 1.0f}); // colour x intensity
    const auto& cone = s.punctual_lights[1];
    EXPECT_EQ(cone.kind, drt::PunctualKind::Spot);
    expect_vec(cone.position, {1, 4, 0});
    expect_vec(cone.direction, {0, -1, 0}); // unit despite the node's scale 5
    expect_vec(cone.intensity, glm::vec3(2.0f));
    EXPECT_FLOAT_EQ(cone.inner_cone, 0.1f);
    EXPECT_FLOAT_EQ(cone.outer_cone, 0.5f);
    const auto& sun = s.punctual_lights[2];
    EXPECT_EQ(sun.kind, drt::PunctualKind::Directional);
    expect_vec(sun.direction, {0, 0, -1});
    expect_vec(sun.intensity, glm::vec3(1.0f));
    EXPECT_NEAR(s.punctual_lights[3].outer_cone, std::numbers::pi / 4, 1e-6);
    EXPECT_TRUE(has_warning(s, "light range ignored"));
    EXPECT_ERROR_HAS("drt/light_spot_too_wide.gltf", "outerConeAngle");
    EXPECT_ERROR_HAS("drt/light_unresolved.gltf", "node 'dangling'");
}

// ---- Animation ---------------------------------------------------------------------------------

drt::Channel channel(drt::ChannelPath path, drt::Interpolation interp, std::vector<float> times,
                     std::vector<glm::vec4> values, uint32_t node = 0) {
    drt::Channel c;
    c.node = node;
    c.path = path;
    c.interpolation = interp;
    c.times = std::move(times);
    c.values = std::move(values);
    return c;
}

glm::vec4 quat_z(float angle) { // rotation about +Z as xyzw
    return {0.0f, 0.0f, std::sin(angle / 2), std::cos(angle / 2)};
}

TEST(GltfAnimation, LinearTranslationInterpolatesAndClamps) {
    auto c = channel(drt::ChannelPath::Translation, drt::Interpolation::Linear, {0.0f, 2.0f},
                     {{0, 0, 0, 0}, {2, 4, 0, 0}});
    expect_vec(glm::vec3(drt::sample_channel(c, 1.0f)), {1, 2, 0});
    expect_vec(glm::vec3(drt::sample_channel(c, 0.5f)), {0.5f, 1, 0});
    expect_vec(glm::vec3(drt::sample_channel(c, -3.0f)), {0, 0, 0});
    expect_vec(glm::vec3(drt::sample_channel(c, 7.0f)), {2, 4, 0});
}

TEST(GltfAnimation, StepHoldsTheEarlierKey) {
    auto c = channel(drt::ChannelPath::Scale, drt::Interpolation::Step, {0.0f, 1.0f, 2.0f},
                     {{1, 1, 1, 0}, {3, 3, 3, 0}, {5, 5, 5, 0}});
    EXPECT_EQ(drt::sample_channel(c, 0.99f).x, 1.0f);
    EXPECT_EQ(drt::sample_channel(c, 1.0f).x, 3.0f);
    EXPECT_EQ(drt::sample_channel(c, 1.5f).x, 3.0f);
    EXPECT_EQ(drt::sample_channel(c, 9.0f).x, 5.0f);
}

TEST(GltfAnimation, RotationSlerpsAlongTheShorterArc) {
    const float pi = std::numbers::pi_v<float>;
    auto c = channel(drt::ChannelPath::Rotation, drt::Interpolation::Linear, {0.0f, 1.0f},
                     {quat_z(0), quat_z(pi / 2)});
    glm::vec4 q = drt::sample_channel(c, 0.5f);
    glm::vec4 want = quat_z(pi / 4); // 45 degrees
    EXPECT_NEAR(q.z, want.z, 1e-6f);
    EXPECT_NEAR(q.w, want.w, 1e-6f);
    EXPECT_NEAR(glm::length(q), 1.0f, 1e-6f);
    // -q is the same rotation: the result must still be 45 degrees, not the long way round.
    c.values[1] = -c.values[1];
    glm::vec4 q2 = drt::sample_channel(c, 0.5f);
    EXPECT_NEAR(std::abs(glm::dot(q2, want)), 1.0f, 1e-6f);
    EXPECT_NEAR(std::abs(q2.z), want.z, 1e-6f);
}

drt::Channel cubic_channel(drt::ChannelPath path, std::vector<float> times,
                           std::vector<glm::vec4> in, std::vector<glm::vec4> values,
                           std::vector<glm::vec4> out) {
    drt::Channel c = channel(path, drt::Interpolation::CubicSpline, std::move(times),
                             std::move(values));
    c.in_tangents = std::move(in);
    c.out_tangents = std::move(out);
    return c;
}

TEST(GltfAnimation, CubicSplineFollowsTheHermiteSpline) {
    // Keys at t = 0 and 2 (span 2). x: values 0 -> 1, flat tangents: the smoothstep
    // 3u^2 - 2u^3. y: out-tangent 1 at the first key: span (u^3 - 2u^2 + u). z: in-tangent 3 at
    // the second key: 3 span (u^3 - u^2) (glTF 2.0, Appendix C). At t = 0.5, u = 1/4:
    // x = 0.15625, y = 2 (1/64 - 1/8 + 1/4) = 0.28125, z = 6 (1/64 - 1/16) = -0.28125.
    auto c = cubic_channel(drt::ChannelPath::Translation, {0.0f, 2.0f},
                           {{9, 9, 9, 0}, {0, 0, 3, 0}}, {{0, 0, 0, 0}, {1, 0, 0, 0}},
                           {{0, 1, 0, 0}, {9, 9, 9, 0}});
    expect_vec(glm::vec3(drt::sample_channel(c, 0.5f)), {0.15625f, 0.28125f, -0.28125f});
    expect_vec(glm::vec3(drt::sample_channel(c, 1.0f)), {0.5f, 0.25f, -0.75f}); // u = 1/2
    // Through its values at the keys, held outside them; the first key's in-tangent and the
    // last's out-tangent (9) play no part.
    expect_vec(glm::vec3(drt::sample_channel(c, 0.0f)), {0, 0, 0});
    expect_vec(glm::vec3(drt::sample_channel(c, 2.0f)), {1, 0, 0});
    expect_vec(glm::vec3(drt::sample_channel(c, -1.0f)), {0, 0, 0});
    expect_vec(glm::vec3(drt::sample_channel(c, 5.0f)), {1, 0, 0});
    // Its slope leaving the first key is the out-tangent (per second): (0, 1, 0).
    const float h = 1e-3f;
    expect_vec((glm::vec3(drt::sample_channel(c, h)) - glm::vec3(drt::sample_channel(c, 0.0f))) / h,
               {0, 1, 0}, 3e-3f);
}

TEST(GltfAnimation, CubicSplineRotationIsNormalised) {
    const float pi = std::numbers::pi_v<float>;
    // Flat tangents between 0 and 90 degrees about +Z: halfway the polynomial is the average
    // of the two quaternions, which normalised is the 45-degree rotation.
    const glm::vec4 zero(0.0f);
    auto c = cubic_channel(drt::ChannelPath::Rotation, {0.0f, 1.0f}, {zero, zero},
                           {quat_z(0), quat_z(pi / 2)}, {zero, zero});
    glm::vec4 q = drt::sample_channel(c, 0.5f);
    EXPECT_NEAR(glm::length(q), 1.0f, 1e-6f);
    EXPECT_NEAR(q.z, quat_z(pi / 4).z, 1e-6f);
    EXPECT_NEAR(q.w, quat_z(pi / 4).w, 1e-6f);
    EXPECT_NEAR(glm::length(drt::sample_channel(c, 0.3f)), 1.0f, 1e-6f);
}

// World-space position of node 0's origin at time t, and as motion blur's piecewise-linear
// keys give it (the device interpolates the matrices linearly between sample times).
glm::vec3 true_position(const drt::Rig& rig, float t) {
    return glm::vec3(drt::pose_nodes(rig, t)[0][3]);
}

glm::vec3 keyed_position(const std::vector<float>& times,
                         const std::vector<std::vector<glm::mat4>>& poses, float t) {
    size_t k = 0;
    while (k + 2 < times.size() && times[k + 1] <= t)
        ++k;
    const float u = (t - times[k]) / (times[k + 1] - times[k]);
    return glm::vec3(glm::mix(poses[k][0][3], poses[k + 1][0][3], u));
}

TEST(GltfAnimation, MotionBlurKeysFollowACurvedPathAndNotAStraightOne) {
    drt::Rig rig;
    rig.rest.resize(1);
    rig.parent = {-1};
    // There and back within one interval: x = 2 span (2u^3 - 3u^2 + u) with equal tangents 4
    // (span 1), which is 0 at u = 0, 1/2 and 1, so neither its ends nor its midpoint show
    // that it moves; its furthest point is x = 4 (2u^3 - 3u^2 + u) at u = 0.211: 0.385.
    const glm::vec4 zero(0.0f), t4(4, 0, 0, 0);
    rig.channels = {cubic_channel(drt::ChannelPath::Translation, {0.0f, 1.0f}, {zero, t4},
                                  {zero, zero}, {t4, zero})};
    const drt::MovingSet set = drt::moving_set(rig, {0});
    const std::vector<glm::mat4> fixed = drt::pose_nodes(rig, 0.0f);
    std::vector<std::vector<glm::mat4>> poses;
    std::vector<float> times = drt::motion_sample_times(rig, set, fixed, 0.0f, 1.0f, poses);
    ASSERT_EQ(poses.size(), times.size());
    ASSERT_GT(times.size(), 8u);
    float furthest = 0.0f, worst = 0.0f;
    for (int i = 0; i <= 1000; ++i) {
        const float t = float(i) / 1000.0f;
        furthest = std::max(furthest, std::abs(true_position(rig, t).x));
        worst = std::max(worst, glm::length(keyed_position(times, poses, t) -
                                            true_position(rig, t)));
    }
    EXPECT_NEAR(furthest, 0.3849f, 1e-3f);
    // Each interval's midpoint is within MOTION_MAX_SAGITTA of the 0.385 the node travels
    // from its linear interpolation. A quadratic strays most at its midpoint; a cubic's
    // antisymmetric part, which the midpoint cannot see, is smaller still on short intervals:
    // allow 2x.
    EXPECT_LT(worst, 2.0f * drt::MOTION_MAX_SAGITTA * 0.385f);
    EXPECT_LT(times.size(), 100u); // and no more samples than that takes
    std::printf("[ motion ] cubic there and back: %zu sample times, worst %.2g\n", times.size(),
                double(worst));

    // A straight LINEAR translation needs its ends alone.
    rig.channels = {channel(drt::ChannelPath::Translation, drt::Interpolation::Linear,
                            {0.0f, 1.0f}, {{1e4f, 0, 0, 0}, {1e4f + 3.0f, 2.0f, 0, 0}})};
    times = drt::motion_sample_times(rig, drt::moving_set(rig, {0}), drt::pose_nodes(rig, 0.0f),
                                     0.0f, 1.0f, poses);
    EXPECT_EQ(times.size(), 2u);
}

TEST(GltfAnimation, PoseNodesComposesParentsAtTimeT) {
    const float pi = std::numbers::pi_v<float>;
    drt::Rig rig;
    rig.rest.resize(2);
    rig.parent = {-1, 0};
    rig.rest[0].translation = {1, 0, 0};
    rig.rest[1].translation = {1, 0, 0};
    rig.channels.push_back(channel(drt::ChannelPath::Rotation, drt::Interpolation::Linear,
                                   {0.0f, 1.0f}, {quat_z(0), quat_z(pi / 2)}, 0));
    std::vector<glm::mat4> at0 = drt::pose_nodes(rig, 0.0f);
    expect_vec(glm::vec3(at0[1][3]), {2, 0, 0});
    // Parent turned 90 degrees about Z: the child's offset (1,0,0) points along +Y.
    std::vector<glm::mat4> at1 = drt::pose_nodes(rig, 1.0f);
    expect_vec(glm::vec3(at1[1][3]), {1, 1, 0});
    std::vector<glm::mat4> late = drt::pose_nodes(rig, 5.0f); // clamped to the last key
    expect_vec(glm::vec3(late[1][3]), {1, 1, 0});
    const glm::vec2 range = drt::animation_time_range(rig);
    EXPECT_EQ(range.x, 0.0f);
    EXPECT_EQ(range.y, 1.0f);
}

TEST(GltfAnimation, PoseNodesHandlesDeepChainsAndRefusesLoops) {
    drt::Rig rig;
    const int n = 100000; // deep enough to overflow a recursive walk's stack
    rig.rest.resize(n);
    rig.parent.resize(n);
    for (int i = 0; i < n; ++i) {
        rig.parent[size_t(i)] = i - 1;
        rig.rest[size_t(i)].translation = {0, 0, 1};
    }
    EXPECT_FLOAT_EQ(drt::pose_nodes(rig, 0.0f).back()[3].z, float(n));
    rig.parent[0] = n - 1;
    EXPECT_THROW(drt::pose_nodes(rig, 0.0f), drt::Error);
}

TEST(GltfAnimation, SceneIsPosedAtTheCamerasShutterOpen) {
    Scene start = load("drt/animated.gltf"); // camera "start": shutterOpen 0
    EXPECT_EQ(start.animation_count, 3u);
    EXPECT_EQ(start.animated_nodes, 4u);
    EXPECT_FALSE(has_warning(start, "CUBICSPLINE")); // drt follows the spline (below)
    ASSERT_EQ(start.spheres.size(), 3u);
    expect_vec(sphere_of(start, 0)->center, {0, 0, 0});
    EXPECT_FLOAT_EQ(sphere_of(start, 1)->radius, 1.0f);
    expect_vec(sphere_of(start, 3)->center, {0, -10, 0});
    expect_vec(start.triangles[0].p[1], {1, 0, -10});

    Scene late = load("drt/animated.gltf", "late"); // shutterOpen 1
    EXPECT_EQ(late.camera.shutter_open, 1.0f);
    EXPECT_EQ(late.camera.shutter_close, 2.0f);
    expect_vec(sphere_of(late, 0)->center, {1, 2, 0});   // LINEAR midpoint of (0,0,0)..(2,4,0)
    EXPECT_FLOAT_EQ(sphere_of(late, 1)->radius, 3.0f);   // STEP reached its second key
    expect_vec(sphere_of(late, 3)->center, {4, -10, 0}); // CUBICSPLINE: its last key's value
    expect_vec(late.triangles[0].p[1], {0, 1, -10});     // 90 degrees about +Z

    // At t = 0.25 the CUBICSPLINE node follows its spline, not the chord between its keys:
    // values x 0 -> 4, out-tangent 5 at the first key, in-tangent 5 at the second (span 1),
    // u = 1/4: x = 5 (u^3 - 2u^2 + u) + 4 (3u^2 - 2u^3) + 5 (u^3 - u^2)
    //            = 0.703125 + 0.625 - 0.234375 = 1.09375 (a straight line: 1).
    Scene quarter = load("drt/animated.gltf", "quarter"); // shutter [0.25, 0.25]
    expect_vec(sphere_of(quarter, 3)->center, {1.09375f, -10, 0});
}

} // namespace
