// viewer.cpp — `drt view`: the window's event loop. Input (GLFW callbacks) changes the view
// (controls.h) or the switches (sampler, bounces, lens, motion, exposure); a change restarts
// the progressive accumulation (progressive.h), or makes a new Renderer when the kernel must
// be specialised anew (size, sampler, features); every frame adds a slice of samples and
// presents the accumulation (display.h) on the Renderer's own device.
#include "viewer/viewer.h"

#include "app/identity.h"
#include "app/setup.h"
#include "image/image_io.h"
#include "image/partial.h"
#include "render/features.h"
#include "render/renderer.h"
#include "viewer/controls.h"
#include "viewer/display.h"
#include "viewer/picking.h"
#include "viewer/progressive.h"
#include "viewer/window.h"
#include "vk/context.h"
#include "vk/swapchain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace drt {
namespace {

bool sampler_accepted(uint32_t sampler) {
    // The command line is the one list of samplers drt renders with: ask it.
    std::string name = sampler_name(sampler);
    const char* argv[] = {"drt", "view", "scene.gltf", "--sampler", name.c_str(), "--spp", "1"};
    try {
        parse_options(7, const_cast<char**>(argv));
        return true;
    } catch (const Error&) {
        return false;
    }
}

std::string next_free_path(const std::string& stem, const std::string& ext) {
    for (int i = 1;; ++i) {
        char name[64];
        std::snprintf(name, sizeof(name), "%s-%03d%s", stem.c_str(), i, ext.c_str());
        if (!std::filesystem::exists(name)) return name;
    }
}

float diagonal_of(const Scene& s) {
    if (s.bounds_lo.x > s.bounds_hi.x) return 1.0f;
    return std::max(1e-6f, glm::length(s.bounds_hi - s.bounds_lo));
}

class Viewer {
  public:
    explicit Viewer(const Options& o);
    Viewer(const Viewer&) = delete;
    Viewer& operator=(const Viewer&) = delete;
    int run();

  private:
    static Viewer* of(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
    // Input (GLFW callbacks forward here).
    void on_key(int key, int mods);
    void on_button(int button, int action, int mods);
    void on_cursor(double x, double y);
    void focus_at_cursor();
    void set_sampler(uint32_t sampler);
    void save();
    void save_partial(const std::string& path);
    void print_help() const;

    // Rendering.
    uint32_t epoch_spp() const; // the jittered/regular stratification epoch
    uint64_t target_band_samples() const;
    RenderSettings settings(uint32_t width, uint32_t height) const;
    void apply_changes();
    bool present(bool read_back); // false: nothing shown (recreate the swapchain first)
    void update_title(double frame_seconds);

    const Options& o_;
    Glfw glfw_;
    Scene scene_;
    const RenderSettings base_; // from the command line
    Window window_;
    vk::Context ctx_;
    FlatScene flat_;
    const float diagonal_;

    // What the user controls.
    ViewCamera camera_;
    uint32_t sampler_;
    uint32_t bounces_;
    bool motion_ = true;
    float exposure_;

    Progressive accumulation_;
    uint32_t restarts_ = 0; // names each "done" line
    bool restart_ = true, rebuild_ = true, redraw_ = true, reported_ = false;

    vk::Swapchain swapchain_;
    Display display_;
    bool stale_ = true, lost_ = false; // the swapchain, the surface need recreating

    double cursor_x_ = 0.0, cursor_y_ = 0.0;
    bool orbiting_ = false, panning_ = false;
};

Viewer::Viewer(const Options& o)
    : o_(o), scene_(load_scene(o)), base_(render_settings(o, scene_)),
      window_(base_.width, base_.height), ctx_(window_context_options(o, window_.handle)),
      flat_(flatten(scene_)), diagonal_(diagonal_of(scene_)),
      camera_(ViewCamera::of(scene_, diagonal_)), sampler_(o.sampler), bounces_(o.max_bounces),
      exposure_(o.exposure), swapchain_(ctx_), display_(ctx_) {
    GLFWwindow* w = window_.handle;
    glfwSetWindowUserPointer(w, this);
    glfwSetKeyCallback(w, [](GLFWwindow* w, int key, int, int action, int mods) {
        if (action != GLFW_RELEASE) of(w)->on_key(key, mods);
    });
    glfwSetMouseButtonCallback(w, [](GLFWwindow* w, int button, int action, int mods) {
        of(w)->on_button(button, action, mods);
    });
    glfwSetCursorPosCallback(w, [](GLFWwindow* w, double x, double y) { of(w)->on_cursor(x, y); });
    glfwSetScrollCallback(w, [](GLFWwindow* w, double, double dy) {
        of(w)->camera_.dolly(float(dy), of(w)->diagonal_);
        of(w)->restart_ = true;
    });
    glfwSetFramebufferSizeCallback(w, [](GLFWwindow* w, int, int) { of(w)->stale_ = true; });
    glfwSetWindowRefreshCallback(w, [](GLFWwindow* w) { of(w)->redraw_ = true; });
}

// ---- Input --------------------------------------------------------------------------------------

void Viewer::print_help() const {
    std::printf("drt view keys:\n");
    for (const KeyHelp& k : KEYS) std::printf("  %-20s %s\n", k.keys, k.what);
    std::fflush(stdout);
}

void Viewer::on_key(int key, int mods) {
    const bool ctrl = mods & GLFW_MOD_CONTROL;
    const float step = FLY_STEP * diagonal_;
    auto fly = [&](glm::vec3 move) {
        camera_.fly(move);
        restart_ = true;
    };
    switch (key) {
    case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window_.handle, GLFW_TRUE);
        return;
    case GLFW_KEY_H:
        print_help();
        return;
    case GLFW_KEY_R:
        std::printf("drt view: restart\n");
        restart_ = true;
        break;
    case GLFW_KEY_S:
        if (ctrl)
            save();
        else
            fly(-step * camera_.forward);
        return;
    case GLFW_KEY_W:
        fly(step * camera_.forward);
        return;
    case GLFW_KEY_A:
        fly(-step * camera_.right);
        return;
    case GLFW_KEY_D:
        fly(step * camera_.right);
        return;
    case GLFW_KEY_Q:
        fly(-step * camera_.up);
        return;
    case GLFW_KEY_E:
        fly(step * camera_.up);
        return;
    case GLFW_KEY_F:
        focus_at_cursor();
        return;
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET: {
        if (key == GLFW_KEY_RIGHT_BRACKET)
            camera_.open_aperture(diagonal_);
        else
            camera_.close_aperture(diagonal_);
        std::printf("drt view: aperture radius %g%s\n", camera_.aperture,
                    camera_.aperture > 0.0f ? "" : " (pinhole)");
        restart_ = true;
        break;
    }
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
        exposure_ +=
            (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) ? -EXPOSURE_STEP : EXPOSURE_STEP;
        std::printf("drt view: exposure %+.1f EV\n", exposure_);
        redraw_ = true;
        break;
    case GLFW_KEY_COMMA:
    case GLFW_KEY_PERIOD:
        if (key == GLFW_KEY_COMMA && bounces_ > 0) --bounces_;
        if (key == GLFW_KEY_PERIOD && bounces_ < MAX_BOUNCES) ++bounces_;
        std::printf("drt view: max bounces %u\n", bounces_);
        restart_ = true;
        break;
    case GLFW_KEY_M:
        motion_ = !motion_;
        std::printf("drt view: motion blur %s\n", motion_ ? "on" : "off");
        restart_ = true;
        break;
    default:
        if (key >= GLFW_KEY_1 && key < GLFW_KEY_1 + int(SAMPLERS.size()))
            set_sampler(SAMPLERS[key - GLFW_KEY_1]);
        return;
    }
    std::fflush(stdout);
}

void Viewer::set_sampler(uint32_t sampler) {
    if (!sampler_accepted(sampler)) {
        std::printf("drt view: the %s sampler is not available yet\n", sampler_name(sampler));
    } else {
        sampler_ = sampler;
        std::printf("drt view: sampler %s", sampler_name(sampler));
        if (sampler == gpu::SAMPLER_REGULAR && epoch_spp() != o_.spp)
            std::printf(" (an n x n grid: %u spp instead of %u)", epoch_spp(), o_.spp);
        std::printf("\n");
        rebuild_ = true;
    }
    std::fflush(stdout);
}

void Viewer::on_button(int button, int action, int mods) {
    // The cursor is where the last motion event put it, not where glfwGetCursorPos says it is
    // now: events may be processed after the pointer moved on (scripted input, slow frames).
    bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT && down && (mods & GLFW_MOD_CONTROL)) {
        focus_at_cursor();
        return;
    }
    if (button == GLFW_MOUSE_BUTTON_LEFT) orbiting_ = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE) panning_ = down;
}

void Viewer::on_cursor(double x, double y) {
    float dx = float(x - cursor_x_), dy = float(y - cursor_y_);
    cursor_x_ = x;
    cursor_y_ = y;
    if (dx == 0.0f && dy == 0.0f) return;
    if (orbiting_) {
        camera_.orbit(dx, dy);
        restart_ = true;
    } else if (panning_) {
        camera_.pan(dx, dy, swapchain_.extent.height);
        restart_ = true;
    }
}

void Viewer::focus_at_cursor() {
    int ww, wh;
    glfwGetWindowSize(window_.handle, &ww, &wh);
    const VkExtent2D f = window_.framebuffer();
    if (ww <= 0 || wh <= 0 || f.width == 0) return;
    float fx = float(cursor_x_ * f.width / ww), fy = float(cursor_y_ * f.height / wh);
    const ViewCamera::Ray ray = camera_.ray_through(fx, fy, float(f.width), float(f.height));
    float hit = pick(scene_, ray.origin, ray.dir);
    if (hit <= 0.0f) {
        std::printf("drt view: nothing under the cursor to focus on\n");
    } else {
        camera_.focus = hit;
        std::printf("drt view: focus distance %g%s\n", hit,
                    camera_.aperture > 0.0f ? "" : " (open the aperture with ] to see it)");
        restart_ = true;
    }
    std::fflush(stdout);
}

void Viewer::save() {
    std::string exr = !o_.out.empty() ? o_.out : next_free_path("drt-view", ".exr");
    std::string png =
        !o_.png.empty() ? o_.png : std::filesystem::path(exr).replace_extension(".png").string();
    try {
        Renderer& r = accumulation_.renderer();
        Image image{r.globals().width, r.globals().height, r.image()};
        write_exr(exr, image);
        write_png(png, image, exposure_);
        std::printf("drt view: saved %s and %s (%.1f spp)\n", exr.c_str(), png.c_str(),
                    accumulation_.spp());
        save_partial(checkpoint_path(exr));
    } catch (const Error& e) {
        std::printf("drt view: not saved: %s\n", e.what());
    }
    std::fflush(stdout);
}

// The accumulation as a partial of the render this view is (README "Rendering on a
// cluster"): its header has the view's settings and camera pose, so drt render --resume
// continues it to --spp, and drt merge takes it, where they are the command line's (the camera
// not moved). Pixels may hold different counts (the bands of a frame); a resume evens them.
void Viewer::save_partial(const std::string& path) {
    Renderer& r = accumulation_.renderer();
    const RenderSettings now = settings(r.globals().width, r.globals().height);
    std::vector<FilmPixel> film = r.film();
    uint32_t most = 0;
    for (const FilmPixel& p : film)
        most = std::max(most, p.count.x);
    if (most > now.spp) {
        std::printf("drt view: no partial saved: the view holds more than its %u samples per "
                    "pixel (a partial is a piece of one --spp render)\n",
                    now.spp);
        return;
    }
    Partial p{identify_render(o_.scene, content_hash(o_), o_.camera, now, r.globals(), now.spp,
                              device_description(ctx_)),
              std::move(film)};
    p.info.seconds_render = r.device_seconds();
    p.info.primary_rays = r.primary_rays();
    p.info.rays_total = r.total_rays();
    write_partial(path, p);
    std::printf("drt view: saved %s (drt render --resume continues it)\n", path.c_str());
}

// ---- Rendering ----------------------------------------------------------------------------------

uint32_t Viewer::epoch_spp() const {
    if (sampler_ != gpu::SAMPLER_REGULAR) return o_.spp;
    uint32_t n = std::max(1u, uint32_t(std::lround(std::sqrt(double(o_.spp)))));
    return n * n; // the nearest square: regular traces an n x n grid
}

uint64_t Viewer::target_band_samples() const {
    uint32_t spp = o_.spp_given || o_.frames > 0 ? epoch_spp() : MAX_SPP;
    return uint64_t(spp) * accumulation_.bands();
}

RenderSettings Viewer::settings(uint32_t width, uint32_t height) const {
    RenderSettings s = base_;
    s.width = width;
    s.height = height;
    s.spp = epoch_spp();
    s.sampler = sampler_;
    s.max_bounces = bounces_;
    s.camera = camera_.camera(scene_.camera, motion_);
    return s;
}

void Viewer::apply_changes() {
    const VkExtent2D e = swapchain_.extent;
    if (!rebuild_) { // a new size needs a new Renderer
        const gpu::SceneGlobals& g = accumulation_.renderer().globals();
        rebuild_ = g.width != e.width || g.height != e.height;
    }
    if (!rebuild_ && !restart_) return;
    const RenderSettings now = settings(e.width, e.height);
    const gpu::SceneGlobals globals = make_globals(scene_, flat_, now);
    if (!rebuild_) { // so do a new sampler or epoch (specialization constants), new features
        const Renderer& r = accumulation_.renderer();
        rebuild_ = r.features() != scene_features(flat_, globals) ||
                   r.sampler() != now.sampler || r.spp() != now.spp;
    }
    if (rebuild_) {
        // The old renderer is released first, so the two never hold memory together.
        accumulation_.start(nullptr, e.width, e.height);
        accumulation_.start(make_renderer(ctx_, scene_, flat_, now), e.width, e.height);
        display_.resize(e); // same size (a new sampler, lens): the old pixels stay until covered
    } else {
        const VkExtent2D p = accumulation_.preview_extent();
        accumulation_.restart(globals, make_globals(scene_, flat_, settings(p.width, p.height)));
    }
    ++restarts_;
    reported_ = false;
    redraw_ = true;
    rebuild_ = restart_ = false;
}

bool Viewer::present(bool read_back) {
    Renderer& r = accumulation_.renderer();
    Renderer* preview = accumulation_.preview();
    // Without a preview the binding still needs a buffer; the kernel does not read it then.
    display_.bind(r.buffer(gpu::BINDING_ACCUM), (preview ? *preview : r).buffer(gpu::BINDING_ACCUM));
    const VkExtent2D e = swapchain_.extent, pe = accumulation_.preview_extent();
    gpu::DisplayParams p{e.width,   e.height,  std::exp2(exposure_), swapchain_.swap_rb ? 1u : 0u,
                         pe.width, pe.height, accumulation_.preview_ready() ? PREVIEW_DIVISOR : 0u,
                         0u};
    Display::Result shown = display_.present(swapchain_, p, read_back);
    stale_ |= shown.stale;
    lost_ |= shown.lost;
    return shown.shown;
}

void Viewer::update_title(double frame_seconds) {
    const Renderer& r = accumulation_.renderer();
    double seconds = r.device_seconds();
    double mrays = seconds > 0.0 ? double(r.total_rays()) / seconds * 1e-6 : 0.0;
    const uint64_t total = target_band_samples() / accumulation_.bands();
    char spp[64];
    if (total >= MAX_SPP)
        std::snprintf(spp, sizeof(spp), "%.1f spp", accumulation_.spp());
    else
        std::snprintf(spp, sizeof(spp), "%.1f/%u spp", accumulation_.spp(), uint32_t(total));
    char title[512];
    std::snprintf(title, sizeof(title), "drt - %s - %.0f ms/frame - %.2f Mrays/s - %s - %s", spp,
                  frame_seconds * 1e3, mrays, sampler_name(sampler_), ctx_.device_name().c_str());
    glfwSetWindowTitle(window_.handle, title);
}

int Viewer::run() {
    std::printf("drt view: %s on %s; H prints the keys\n", o_.scene.c_str(),
                ctx_.device_name().c_str());
    std::fflush(stdout);
    uint32_t frames = 0;
    bool idle = false;
    while (!glfwWindowShouldClose(window_.handle)) {
        // Nothing to add and nothing to show: sleep until an event (no busy loop).
        if (idle && o_.frames == 0)
            glfwWaitEvents();
        else
            glfwPollEvents();
        if (glfwWindowShouldClose(window_.handle)) break;
        if (glfwGetWindowAttrib(window_.handle, GLFW_ICONIFIED)) { // minimised: nothing to show
            glfwWaitEvents();
            continue;
        }
        auto t0 = std::chrono::steady_clock::now();
        if (lost_) {
            GLFWwindow* w = window_.handle;
            swapchain_.recreate_surface([w](VkInstance i) { return create_surface(i, w); });
            lost_ = false;
            stale_ = true;
        }
        if (stale_) {
            if (!swapchain_.recreate(window_.framebuffer())) { // minimised: nothing to draw
                glfwWaitEvents();
                continue;
            }
            stale_ = false;
            redraw_ = true;
        }
        apply_changes();
        const bool adding = accumulation_.done() < target_band_samples();
        if (adding)
            accumulation_.render_slice(target_band_samples(), o_.frames, [&](uint32_t w, uint32_t h) {
                return make_renderer(ctx_, scene_, flat_, settings(w, h));
            });
        if (!adding && !redraw_ && o_.frames == 0) {
            idle = true;
            continue;
        }
        const bool last = o_.frames > 0 && frames + 1 == o_.frames;
        if (!present(last && !o_.screenshot.empty() && swapchain_.readable)) {
            idle = false;
            continue;
        }
        redraw_ = false;
        double frame_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (adding) update_title(frame_seconds);
        if (accumulation_.done() >= target_band_samples() && !reported_) {
            reported_ = true;
            update_title(frame_seconds);
            std::printf("drt view: #%u done: %u spp in %.2f s\n", restarts_,
                        uint32_t(accumulation_.done() / accumulation_.bands()),
                        accumulation_.seconds());
            std::fflush(stdout);
        }
        idle = accumulation_.done() >= target_band_samples();
        if (o_.frames > 0 && ++frames == o_.frames) {
            if (!o_.screenshot.empty()) {
                const VkExtent2D e = swapchain_.extent;
                write_png_rgba8(o_.screenshot, e.width, e.height, display_.screenshot(swapchain_));
                std::printf("drt view: screenshot %s (%ux%u, %.1f spp)\n", o_.screenshot.c_str(),
                            e.width, e.height, accumulation_.spp());
            }
            break;
        }
    }
    vkDeviceWaitIdle(ctx_.device);
    return 0;
}

} // namespace

int run_view(const Options& options) {
    Viewer viewer(options);
    return viewer.run();
}

} // namespace drt
