// Viewer tests: build/drt view in a real X server (Xvfb, started by each test on a free display)
// on the Vulkan device, validation on. Scripted screenshots match `drt render --png`; the real
// window, grabbed with xwd, matches too; xdotool input restarts and changes the image; resizing
// keeps it running; without a display drt view refuses with one line.
#include "image/image_io.h"
#include "temp_dir.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <poll.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace drt::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Mean absolute 8-bit difference allowed between the viewer's pixels and `drt render --png` of
// the same scene, size, spp, sampler and seed. Both hold the same samples (sample s of pixel p is
// a pure function of (p, s, seed)); what differs is only float summation order (the viewer adds
// a sample band by band) and the display kernel's GPU pow and division against C++'s, which
// moves a value across a rounding boundary now and then: measured, 2 of 49152 channel values
// differ, by 1. A wrong exposure, a swapped R/B or a missing sRGB curve gives 10 to 100.
constexpr double MATCH_MEAN = 0.05;
constexpr int MATCH_MAX = 2;
// Viewer runs: 96 x 72 at 8 spp takes a fraction of a second an accumulation on lavapipe; this
// is how long a test waits for any one step before it fails.
constexpr auto STEP_TIMEOUT = std::chrono::seconds(60);

const std::string scene = std::string(DRT_SCENES) + "/default.gltf";
const std::string view_args = " --width 96 --height 72 --spp 8 --seed 3 --validate";

// Inside the process's temporary directory, removed when the tests end (tests/temp_dir.h).
std::string scratch(const std::string& name) {
    return temp_path("viewer", name);
}

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

struct Shell {
    int code;
    std::string out;
    std::string err;
};

Shell shell(const std::string& cmd) {
    std::string out = scratch("out.txt"), err = scratch("err.txt");
    int status = std::system((cmd + " >" + out + " 2>" + err).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, slurp(out), slurp(err)};
}

// An X server of our own on a free display (Xvfb -displayfd picks it), killed at the end.
class Xvfb {
  public:
    Xvfb() {
        int fds[2];
        if (::pipe(fds) != 0) return;
        pid_ = ::fork();
        if (pid_ == 0) {
            ::close(fds[0]);
            int null = ::open("/dev/null", O_WRONLY);
            ::dup2(null, 1);
            ::dup2(null, 2);
            std::string fd = std::to_string(fds[1]);
            ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "640x480x24",
                     "-nolisten", "tcp", static_cast<char*>(nullptr));
            ::_exit(127);
        }
        ::close(fds[1]);
        std::string number;
        pollfd p{fds[0], POLLIN, 0};
        char c;
        while (::poll(&p, 1, 10000) > 0 && ::read(fds[0], &c, 1) == 1 && c != '\n')
            number += c;
        ::close(fds[0]);
        if (!number.empty()) display = ":" + number;
    }
    ~Xvfb() {
        if (pid_ > 0) {
            ::kill(pid_, SIGTERM);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    Xvfb(const Xvfb&) = delete;
    Xvfb& operator=(const Xvfb&) = delete;
    std::string env() const { return "DISPLAY=" + display + " "; }
    std::string display; // empty: Xvfb did not start
  private:
    pid_t pid_ = -1;
};

#define REQUIRE_XVFB(x)                                                                            \
    Xvfb x;                                                                                        \
    ASSERT_FALSE(x.display.empty()) << "Xvfb did not start (tools/setup installs xvfb)"

struct Rgba8 {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> px; // RGBA
};

Rgba8 read_png(const std::string& path) {
    Rgba8 im;
    im.px = read_png_rgba8(path, im.width, im.height);
    return im;
}

// An xwd dump (X Window Dump, 32 bits per pixel: what Xvfb -screen ...x24 gives) as RGBA8.
Rgba8 read_xwd(const std::string& bytes) {
    auto card32 = [&](size_t at) {
        const auto* b = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
        return uint32_t(b[0]) << 24 | uint32_t(b[1]) << 16 | uint32_t(b[2]) << 8 | b[3];
    };
    Rgba8 im;
    if (bytes.size() < 100) return im;
    uint32_t header = card32(0), width = card32(16), height = card32(20);
    uint32_t byte_order = card32(28), bpp = card32(44), line = card32(48);
    uint32_t masks[3] = {card32(56), card32(60), card32(64)};
    uint32_t colors = card32(76);
    size_t data = header + size_t(colors) * 12;
    if (bpp != 32 || bytes.size() < data + size_t(line) * height) return im;
    im.width = width;
    im.height = height;
    im.px.resize(size_t(width) * height * 4);
    const auto* base = reinterpret_cast<const unsigned char*>(bytes.data()) + data;
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            const unsigned char* b = base + size_t(y) * line + 4 * x;
            uint32_t v = byte_order == 0
                             ? uint32_t(b[0]) | b[1] << 8 | b[2] << 16 | uint32_t(b[3]) << 24
                             : uint32_t(b[0]) << 24 | b[1] << 16 | b[2] << 8 | b[3];
            for (int c = 0; c < 3; ++c) {
                uint32_t m = masks[c], shift = 0;
                while (m && !(m & 1u))
                    m >>= 1, ++shift;
                im.px[4 * (size_t(y) * width + x) + c] = uint8_t((v >> shift) & 0xffu);
            }
            im.px[4 * (size_t(y) * width + x) + 3] = 255;
        }
    return im;
}

struct Diff {
    double mean = 1e9;
    int max = 255;
};

Diff diff_rgb(const Rgba8& a, const Rgba8& b) {
    if (a.width != b.width || a.height != b.height || a.px.empty()) return {};
    Diff d{0.0, 0};
    for (size_t i = 0; i < a.px.size(); ++i) {
        if (i % 4 == 3) continue;
        int e = std::abs(int(a.px[i]) - int(b.px[i]));
        d.mean += e;
        d.max = std::max(d.max, e);
    }
    d.mean /= double(a.px.size() / 4 * 3);
    return d;
}

double mean_rgb(const Rgba8& a) {
    double s = 0.0;
    for (size_t i = 0; i < a.px.size(); ++i)
        if (i % 4 != 3) s += a.px[i];
    return a.px.empty() ? 0.0 : s / double(a.px.size() / 4 * 3);
}

double stddev_rgb(const Rgba8& a) {
    double m = mean_rgb(a), s = 0.0;
    for (size_t i = 0; i < a.px.size(); ++i)
        if (i % 4 != 3) s += (a.px[i] - m) * (a.px[i] - m);
    return a.px.empty() ? 0.0 : std::sqrt(s / double(a.px.size() / 4 * 3));
}

// The reference: drt render's PNG preview of the same view.
Rgba8 reference(const std::string& extra = "") {
    std::string exr = scratch("ref.exr"), png = scratch("ref.png");
    Shell r = shell(std::string(DRT_BINARY) + " render " + scene + view_args + extra + " --out " +
                    exr + " --png " + png);
    EXPECT_EQ(r.code, 0) << r.err;
    return read_png(png);
}

TEST(Viewer, NoDisplayFailsWithOneLine) {
    Shell r = shell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(DRT_BINARY) + " view " +
                    scene + view_args);
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.code, 128) << "crashed";
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("drt: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("drt render"), std::string::npos) << r.err;
}

TEST(Viewer, ScriptedScreenshotMatchesRender) {
    REQUIRE_XVFB(x);
    std::string shot = scratch("shot.png");
    fs::remove(shot);
    // 8 spp over 5 frames: frames add parts of samples (bands of rows), which must not change
    // the image.
    Shell r = shell(x.env() + DRT_BINARY + " view " + scene + view_args +
                    " --frames 5 --screenshot " + shot);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
    Rgba8 viewer = read_png(shot);
    Rgba8 ref = reference();
    ASSERT_EQ(viewer.width, 96u);
    ASSERT_EQ(viewer.height, 72u);
    Diff d = diff_rgb(viewer, ref);
    EXPECT_LT(d.mean, MATCH_MEAN);
    EXPECT_LE(d.max, MATCH_MAX);

    // The viewer's screenshot with `opts` against render's image with the same options.
    auto expect_same_with = [&](const std::string& opts) {
        Shell v = shell(x.env() + DRT_BINARY + " view " + scene + view_args + opts +
                        " --frames 3 --screenshot " + shot);
        ASSERT_EQ(v.code, 0) << v.err;
        Diff e = diff_rgb(read_png(shot), reference(opts));
        EXPECT_LT(e.mean, MATCH_MEAN) << opts;
        EXPECT_LE(e.max, MATCH_MAX) << opts;
    };
    // Exposure and another sampler reach the viewer's screenshot the way they reach render's.
    expect_same_with(" --exposure 1.5 --sampler sobol");
    // So do the environment's options: a map (a bright band in the upper hemisphere), turned.
    Image map{8, 4, std::vector<float>(8 * 4 * 4, 0.2f)};
    for (uint32_t i = 0; i < 3; ++i) map.rgba[4 * (8 + i)] = 20.0f;
    std::string env = scratch("env.exr");
    write_exr(env, map);
    expect_same_with(" --env " + env + " --env-rotate 30 --env-intensity 0.5");
}

// One interactive session driven by xdotool, as a person would use it.
class Session {
  public:
    Session(const Xvfb& x, const std::string& args) : env_(x.env()) {
        out_ = scratch("session.out");
        err_ = scratch("session.err");
        pid_ = ::fork();
        if (pid_ == 0) {
            std::string cmd = "exec " + std::string(DRT_BINARY) + " view " + scene + args + " >" +
                              out_ + " 2>" + err_;
            ::setenv("DISPLAY", x.display.c_str(), 1);
            ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        Shell w = shell(env_ + "xdotool search --sync --name '^drt'");
        window_ = w.out.substr(0, w.out.find('\n'));
    }
    ~Session() {
        if (pid_ > 0 && !exited_) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    const std::string& window() const { return window_; }
    std::string out() const { return slurp(out_); }
    std::string err() const { return slurp(err_); }

    void xdotool(const std::string& args) {
        Shell r = shell(env_ + "xdotool " + args);
        EXPECT_EQ(r.code, 0) << "xdotool " << args << ": " << r.err;
    }
    void keys(const std::string& keys) {
        xdotool("windowfocus --sync " + window_ + " key --delay 30 " + keys);
    }

    // The number of the latest finished accumulation ("drt view: #N done: ..."), 0 if none.
    int last_done() const {
        std::string s = out();
        size_t at = s.rfind(" done:");
        if (at == std::string::npos) return 0;
        size_t hash = s.rfind('#', at);
        return hash == std::string::npos ? 0 : std::atoi(s.c_str() + hash + 1);
    }
    // Waits until an accumulation newer than `after` has finished, and after the viewer's
    // last line containing `marker` (when given): several keys sent at once may let a short
    // accumulation finish between them. Returns its number.
    int wait_done(int after, const std::string& marker = "") {
        auto t0 = Clock::now();
        while (Clock::now() - t0 < STEP_TIMEOUT) {
            int n = last_done();
            std::string o = out();
            size_t mark = marker.empty() ? 0 : o.rfind(marker);
            bool after_marker = marker.empty() || (mark != std::string::npos &&
                                                   o.rfind(" done:") > mark);
            if (n > after && after_marker) return n;
            if (!running()) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        ADD_FAILURE() << "no accumulation after #" << after << " finished\n" << out() << err();
        return after;
    }
    Rgba8 grab() {
        std::string path = scratch("window.xwd");
        Shell r = shell(env_ + "xwd -silent -id " + window_ + " -out " + path);
        EXPECT_EQ(r.code, 0) << r.err;
        return read_xwd(slurp(path));
    }
    bool running() {
        if (exited_) return false;
        int status;
        if (::waitpid(pid_, &status, WNOHANG) == pid_) {
            exited_ = true;
            code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
        }
        return !exited_;
    }
    // Waits for the process to end; its exit code (128: crashed, -1: still running).
    int wait_exit() {
        auto t0 = Clock::now();
        while (running() && Clock::now() - t0 < STEP_TIMEOUT)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return exited_ ? code_ : -1;
    }

  private:
    std::string env_, out_, err_, window_;
    pid_t pid_ = -1;
    bool exited_ = false;
    int code_ = -1;
};

TEST(Viewer, InteractiveSession) {
    REQUIRE_XVFB(x);
    Rgba8 ref = reference();
    Session s(x, view_args);
    ASSERT_FALSE(s.window().empty()) << "no drt window appeared\n" << s.err();

    // Converged: the real window (xwd) is not blank and shows what render computes.
    int n = s.wait_done(0);
    Rgba8 shown = s.grab();
    ASSERT_EQ(shown.width, 96u);
    ASSERT_EQ(shown.height, 72u);
    EXPECT_GT(mean_rgb(shown), 20.0);
    EXPECT_GT(stddev_rgb(shown), 10.0);
    Diff d = diff_rgb(shown, ref);
    EXPECT_LT(d.mean, MATCH_MEAN);
    EXPECT_LE(d.max, MATCH_MAX);

    // Exposure only re-tone-maps: brighter, no new accumulation.
    s.keys("equal equal");
    double brighter = 0.0;
    for (auto t0 = Clock::now(); Clock::now() - t0 < STEP_TIMEOUT && brighter <= mean_rgb(ref);)
        brighter = mean_rgb(s.grab());
    EXPECT_GT(brighter, mean_rgb(ref) + 10.0);
    s.keys("minus minus");
    EXPECT_EQ(s.last_done(), n);

    // No bounces: only what emits is seen, a much darker image; back to 8: the same samples
    // again, the same image.
    s.keys("comma comma comma comma comma comma comma comma");
    n = s.wait_done(n, "max bounces 0");
    EXPECT_NE(s.out().find("max bounces 0"), std::string::npos);
    EXPECT_LT(mean_rgb(s.grab()), 0.5 * mean_rgb(ref));
    s.keys("period period period period period period period period");
    n = s.wait_done(n, "max bounces 8");
    EXPECT_LT(diff_rgb(s.grab(), ref).mean, MATCH_MEAN);

    // Another sampler: a different estimate of the same image.
    s.keys("1");
    n = s.wait_done(n);
    EXPECT_NE(s.out().find("sampler random"), std::string::npos);
    d = diff_rgb(s.grab(), ref);
    EXPECT_GT(d.mean, MATCH_MEAN);
    EXPECT_LT(d.mean, 15.0);
    s.keys("3");
    n = s.wait_done(n);

    // Orbit with the left button: a new view.
    s.xdotool("mousemove --window " + s.window() + " 30 36 mousedown 1 mousemove --window " +
              s.window() + " 60 30 mouseup 1");
    n = s.wait_done(n);
    EXPECT_GT(diff_rgb(s.grab(), ref).mean, 5.0);

    // Focus on what is under the cursor; R restarts.
    s.xdotool("mousemove --window " + s.window() + " 48 45");
    s.keys("f");
    n = s.wait_done(n);
    EXPECT_NE(s.out().find("focus distance"), std::string::npos) << s.out();
    s.keys("r");
    n = s.wait_done(n);

    // Resize: a new swapchain and accumulation at the new size, still running.
    s.xdotool("windowsize " + s.window() + " 120 80");
    n = s.wait_done(n);
    Rgba8 resized = s.grab();
    EXPECT_EQ(resized.width, 120u);
    EXPECT_EQ(resized.height, 80u);
    EXPECT_GT(stddev_rgb(resized), 10.0);
    EXPECT_TRUE(s.running());

    // Esc quits cleanly; validation stayed silent (cli.cpp would exit 3).
    s.keys("Escape");
    EXPECT_EQ(s.wait_exit(), 0) << s.err();
    EXPECT_EQ(s.err().find("validation"), std::string::npos) << s.err();
}

} // namespace
} // namespace drt::test

namespace drt::test {
namespace {

// Ctrl+S also saves the accumulation as a partial of the command line's render (README
// "Rendering on a cluster"): drt render --resume takes it (same scene, settings and camera
// pose), and since the viewer's film is exact, the render it finishes equals drt render's
// bit for bit.
TEST(Viewer, SaveWritesAPartialThatRenderResumes) {
    REQUIRE_XVFB(x);
    const std::string exr = scratch("saved.exr"), partial = scratch("saved.partial.exr");
    fs::remove(partial);
    Session s(x, view_args + " --out " + exr);
    ASSERT_FALSE(s.window().empty()) << "no drt window appeared\n" << s.err();
    s.wait_done(0);
    s.keys("ctrl+s");
    for (auto t0 = Clock::now(); Clock::now() - t0 < STEP_TIMEOUT;) {
        if (s.out().find("saved " + partial) != std::string::npos) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_TRUE(fs::exists(partial)) << s.out() << s.err();
    const std::string render = std::string(DRT_BINARY) + " render " + scene +
                               " --width 96 --height 72 --spp 8 --seed 3 --out ";
    Shell fresh = shell(render + scratch("fresh.exr"));
    ASSERT_EQ(fresh.code, 0) << fresh.err;
    Shell resumed = shell(render + scratch("resumed.exr") + " --resume " + partial);
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("drt: resuming " + partial), std::string::npos) << resumed.err;
    Image a = read_exr(scratch("fresh.exr")), b = read_exr(scratch("resumed.exr"));
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
}

} // namespace
} // namespace drt::test
