// test_controls.cpp — the viewer's camera arithmetic (host/viewer/controls.cpp) for both kinds
// of camera: the ray through a framebuffer position is the one shaders/camera.glsl traces, pan
// moves the pivot's plane by the cursor's footprint there, and the wheel dollies a perspective
// view but zooms an orthographic one, whose image the distance does not change.
#include "viewer/controls.h"

#include <gtest/gtest.h>
#include <cmath>

namespace drt {
namespace {

// A camera at (0, 0, 10) looking down -Z at a pivot 10 units ahead (the bounds' centre).
Scene framed(float ymag) {
    Scene s;
    s.camera.position = glm::vec3(0, 0, 10);
    s.camera.ymag = ymag;
    s.camera.yfov = 2.0f * std::atan(0.5f); // tan(yfov / 2) = 0.5
    s.bounds_lo = glm::vec3(-1.0f);
    s.bounds_hi = glm::vec3(1.0f);
    return s;
}

void expect_vec(glm::vec3 a, glm::vec3 b) {
    EXPECT_NEAR(a.x, b.x, 1e-5f);
    EXPECT_NEAR(a.y, b.y, 1e-5f);
    EXPECT_NEAR(a.z, b.z, 1e-5f);
}

TEST(ViewControls, TheRayThroughAPixelIsTheOneTheKernelTraces) {
    // Framebuffer position (150, 25) of 200 x 100: x 1/2 and y 1/2 of the way from the centre to
    // the right and top edges. Perspective: the direction (0.5 aspect tan, 0.5 tan, -1) from
    // the eye; orthographic with ymag 2: from (0.5 aspect ymag, 0.5 ymag) on the view
    // rectangle, down the view axis.
    ViewCamera p = ViewCamera::of(framed(0.0f), 3.5f);
    ViewCamera::Ray rp = p.ray_through(150.0f, 25.0f, 200.0f, 100.0f);
    expect_vec(rp.origin, {0, 0, 10});
    expect_vec(rp.dir, {0.5f, 0.25f, -1.0f});
    ViewCamera o = ViewCamera::of(framed(2.0f), 3.5f);
    ViewCamera::Ray ro = o.ray_through(150.0f, 25.0f, 200.0f, 100.0f);
    expect_vec(ro.origin, {2.0f, 1.0f, 10.0f});
    expect_vec(ro.dir, {0, 0, -1});
    EXPECT_EQ(o.camera(framed(2.0f).camera, false).ymag, 2.0f);
}

TEST(ViewControls, PanFollowsTheCursorOnThePivotsPlane) {
    // 10 pixels right on a 100-pixel-high image: the pivot's plane is 2 * 10 * 0.5 = 10 units
    // high in perspective, 2 ymag = 4 units orthographic; the view moves left by a tenth of that.
    ViewCamera p = ViewCamera::of(framed(0.0f), 3.5f);
    p.pan(10.0f, 0.0f, 100);
    expect_vec(p.position, {-1.0f, 0, 10});
    expect_vec(p.pivot, {-1.0f, 0, 0});
    ViewCamera o = ViewCamera::of(framed(2.0f), 3.5f);
    o.pan(10.0f, 0.0f, 100);
    expect_vec(o.position, {-0.4f, 0, 10});
}

TEST(ViewControls, TheWheelDolliesAPerspectiveViewAndZoomsAnOrthographicOne) {
    ViewCamera p = ViewCamera::of(framed(0.0f), 3.5f);
    p.dolly(1.0f, 3.5f);
    expect_vec(p.position, {0, 0, 10.0f * DOLLY_PER_WHEEL_STEP});
    EXPECT_EQ(p.ymag, 0.0f);
    ViewCamera o = ViewCamera::of(framed(2.0f), 3.5f);
    o.dolly(1.0f, 3.5f);
    expect_vec(o.position, {0, 0, 10}); // moving would change nothing but what is behind it
    EXPECT_FLOAT_EQ(o.ymag, 2.0f * DOLLY_PER_WHEEL_STEP);
    o.dolly(-1.0f, 3.5f);
    EXPECT_FLOAT_EQ(o.ymag, 2.0f);
}

} // namespace
} // namespace drt
