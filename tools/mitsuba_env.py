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

Run as a script in the venv, it renders one scene dict written as JSON (by a caller that needs
no Mitsuba itself: Scene.to_mitsuba(mitsuba_env.SHIM, ...) writes look_at transforms as
{"__look_at__": ...}) and writes the image as EXR and as .npy:

    PY tools/mitsuba_env.py render SPEC.json OUT   # OUT.exr, OUT.npy; prints phase times
    SPEC = {"scene": dict, "spp": N, "seed": S, "variant": "llvm_ad_rgb",
            "slices": K, "moving": {"shape": [c0, c1, radius]}}

With slices K > 1 the moving spheres (Mitsuba 3 has no animated shapes) are put at K times
t_k = (k + u_k) / K, u_k uniform from the seed, and K renders of spp / K samples averaged: an
unbiased estimate of the image over the shutter [0, 1], stratified in time by K.
"""
import glob
import json
import os
import random
import subprocess
import sys
import time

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


# ---- scene dicts as JSON -----------------------------------------------------------------------

class _Transform:
    def look_at(self, origin, target, up):
        return {"__look_at__": {"origin": [float(x) for x in origin],
                                "target": [float(x) for x in target],
                                "up": [float(x) for x in up]}}


class SHIM:
    """Stands in for the mitsuba module where only a scene dict is built (no venv needed)."""
    ScalarTransform4f = _Transform


def _decode(mi, v):
    if isinstance(v, dict):
        if "__look_at__" in v:
            return mi.ScalarTransform4f().look_at(**v["__look_at__"])
        return {k: _decode(mi, x) for k, x in v.items()}
    if isinstance(v, list):
        return [_decode(mi, x) for x in v]
    return v


# ---- the renderer process ----------------------------------------------------------------------

def render_spec(spec_path, out):
    t0 = time.time()
    import mitsuba as mi
    import numpy as np
    spec = json.load(open(spec_path))
    mi.set_variant(spec.get("variant", "llvm_ad_rgb"))
    t1 = time.time()
    scene = mi.load_dict(_decode(mi, spec["scene"]))
    t2 = time.time()
    slices, moving = int(spec.get("slices", 1)), spec.get("moving", {})
    spp, seed = int(spec["spp"]), int(spec["seed"])
    if slices <= 1 or not moving:
        img = np.array(mi.render(scene, spp=spp, seed=seed))
    else:
        params = mi.traverse(scene)
        rng = random.Random(seed)
        img = 0.0
        for k in range(slices):
            t = (k + rng.random()) / slices
            for name, (c0, c1, r) in moving.items():
                c = [c0[i] + t * (c1[i] - c0[i]) for i in range(3)]
                params[name + ".to_world"] = mi.ScalarTransform4f().translate(c).scale(r)
            params.update()
            img = img + np.array(mi.render(scene, spp=spp // slices,
                                           seed=seed * slices + k)) / slices
    t3 = time.time()
    mi.Bitmap(np.ascontiguousarray(img, dtype=np.float32)).write(out + ".exr")
    np.save(out + ".tmp.npy", np.asarray(img, dtype=np.float32))
    os.replace(out + ".tmp.npy", out + ".npy")  # whole or absent: callers cache by existence
    t4 = time.time()
    print(json.dumps({"import": t1 - t0, "load": t2 - t1, "render": t3 - t2, "write": t4 - t3,
                      "mitsuba": mi.__version__}))


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[1] != "render":
        sys.exit("usage: %s render SPEC.json OUT" % sys.argv[0])
    render_spec(sys.argv[2], sys.argv[3])
