"""mitsuba_env.py — Mitsuba 3 for the tools that compare drt with it (tools/crosscheck,
tools/race): sets it up on first use and says how to run Python in it.

Set-up (done on first use, not in CI): Mitsuba 3 and Dr.Jit from PyPI into the venv
build/crosscheck-venv (python3 -m venv), and Debian's libllvm19 (apt-get, when root, else sudo
-n) for the `llvm_ad_rgb` variant: DRJIT_LIBLLVM_PATH is pointed at libLLVM-19.so (Dr.Jit
aborts with Debian 12's default LLVM 14/15).

    import mitsuba_env
    mitsuba_env.ensure_environment(__file__, "crosscheck")  # re-executes the script in the venv
    py, env = mitsuba_env.ensure_installed("race")          # or: run the venv's python yourself
    subprocess.run([py, "-c", "import mitsuba"], env=env)
"""
import glob
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
VENV = os.path.join(ROOT, "build", "crosscheck-venv")
PYTHON = os.path.join(VENV, "bin", "python")


def find_llvm19():
    for pat in ("/usr/lib/llvm-19/lib/libLLVM-19.so*", "/usr/lib/llvm-19/lib/libLLVM.so*",
                "/usr/lib/x86_64-linux-gnu/libLLVM-19.so*",
                "/usr/lib/x86_64-linux-gnu/libLLVM.so.19*", "/usr/lib/*/libLLVM-19.so*"):
        hits = sorted(glob.glob(pat))
        if hits:
            return hits[0]
    return None


def _install_llvm(tool):
    print("%s: installing libllvm19 (Debian) for Mitsuba's LLVM backend" % tool, file=sys.stderr)
    cmd = ["apt-get", "install", "-y", "libllvm19"]
    if os.geteuid() != 0:
        cmd = ["sudo", "-n"] + cmd
    if subprocess.call(cmd) != 0 or find_llvm19() is None:
        sys.exit("%s: libLLVM-19 not found and could not be installed "
                 "(apt-get install libllvm19)" % tool)
    return find_llvm19()


def _install_venv(tool):
    if not os.path.exists(PYTHON):
        print("%s: creating %s" % (tool, VENV), file=sys.stderr)
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
    if subprocess.call([PYTHON, "-c", "import mitsuba, drjit, numpy"],
                       stderr=subprocess.DEVNULL) != 0:
        print("%s: pip install mitsuba drjit numpy" % tool, file=sys.stderr)
        subprocess.check_call([PYTHON, "-m", "pip", "install", "-q", "mitsuba", "drjit",
                               "numpy"])


def ensure_installed(tool="mitsuba_env"):
    """Installs what is missing; returns (the venv's python, an environment to run it in)."""
    llvm = find_llvm19() or _install_llvm(tool)
    _install_venv(tool)
    return PYTHON, dict(os.environ, DRJIT_LIBLLVM_PATH=llvm)


def in_environment():
    return (os.path.realpath(sys.prefix) == os.path.realpath(VENV) and
            bool(os.environ.get("DRJIT_LIBLLVM_PATH")))


def ensure_environment(script, tool):
    """Re-executes `script` (with this process's arguments) in the venv, installing first."""
    if in_environment():
        return
    py, env = ensure_installed(tool)
    os.execve(py, [py, os.path.abspath(script)] + sys.argv[1:], env)
