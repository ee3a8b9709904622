// temp_dir.h — the one temporary directory of a test process: made on first use under the
// system's temporary directory (drt_test_XXXXXX, by mkdtemp), removed with everything in it when
// the process ends — after failed tests too (a failed EXPECT or ASSERT does not end the
// process; the guard is a static object destroyed at exit). A forked child that exits does not
// remove its parent's directory.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unistd.h>

namespace drt::test {

class TempDir {
  public:
    TempDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "drt_test_XXXXXX").string();
        if (!::mkdtemp(pattern.data()))
            throw std::runtime_error("cannot make a temporary directory from " + pattern);
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        if (::getpid() == owner_) std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
    pid_t owner_ = ::getpid();
};

// The process's temporary directory, or its subdirectory `sub` (made when missing).
inline std::filesystem::path temp_dir(const std::string& sub = "") {
    static TempDir dir;
    if (sub.empty()) return dir.path();
    std::filesystem::path p = dir.path() / sub;
    std::filesystem::create_directories(p);
    return p;
}

// A file name inside temp_dir(sub).
inline std::string temp_path(const std::string& sub, const std::string& name) {
    return (temp_dir(sub) / name).string();
}

} // namespace drt::test
