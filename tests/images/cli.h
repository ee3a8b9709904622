// cli.h — running build/drt as a user does, for the CLI tests of pieces, merge and
// checkpoints (and tests/images/test_cli.cpp): a scratch directory per test process, the exit code and stderr of a run, and
// the "refused in one line, nothing left behind" check of docs/conventions.md.
#pragma once

#include "temp_dir.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace drt::test {

struct CliRun {
    int code; // the exit status; 128 + n when killed by signal n
    std::string out, err;
};

// Inside the test process's one temporary directory, removed when it ends (tests/temp_dir.h).
inline std::string cli_scratch(const std::string& name) { return temp_path("cli", name); }

inline std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

inline CliRun run_drt(const std::string& args) {
    const std::string out = cli_scratch("stdout.txt"), err = cli_scratch("stderr.txt");
    const std::string cmd = std::string(DRT_BINARY) + " " + args + " >" + out + " 2>" + err;
    const int status = std::system(cmd.c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return {code, slurp(out), slurp(err)};
}

inline int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s)
        n += c == '\n';
    return n;
}

// Refused: a non-zero status that is not a crash, one "drt: error: " line, `out` not made.
inline void expect_refusal(const std::string& args, const std::string& out,
                           const std::string& says = "") {
    std::filesystem::remove(out);
    CliRun r = run_drt(args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_LT(r.code, 128) << "crashed: " << args << "\n" << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("drt: error: ", 0), 0u) << r.err;
    if (!says.empty()) {
        EXPECT_NE(r.err.find(says), std::string::npos) << args << "\n" << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(out)) << "output left by " << args;
}

} // namespace drt::test
