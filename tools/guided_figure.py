#!/usr/bin/python3
"""tools/guided_figure.py — docs/guided-cornell.png, README "Guided bounces": tools/race's
Cornell box at 256 spp (seed 3) with --guide off and guided, beside the race's converged
Mitsuba reference, cropped to the mirror sphere and the walls it throws light onto.
Needs a tools/race run first (build/race: the scene and its cached references).
    tools/guided_figure.py [--drt build/drt] [--out docs/guided-cornell.png]"""
import argparse, glob, os, subprocess, sys
import numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exr
from measure import relmse
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

ap = argparse.ArgumentParser()
ap.add_argument("--drt", default="build/drt")
ap.add_argument("--out", default="docs/guided-cornell.png")
a = ap.parse_args()
race = "build/race"
refs = sorted(glob.glob(race + "/refs/cornell_*_s100[01].npy"))
if len(refs) < 2:
    sys.exit("guided_figure: no cornell reference in build/race/refs (run tools/race first)")
ref = 0.5 * (np.load(refs[0])[..., :3] + np.load(refs[1])[..., :3])
images = {}
for mode in ("off", "auto"):
    out = "%s/cornell/guide_%s.exr" % (race, mode)
    subprocess.run([a.drt, "render", race + "/cornell/cornell.gltf", "--spp", "256", "--width",
                    "256", "--height", "256", "--max-bounces", "8", "--seed", "3", "--guide",
                    mode, "--out", out], check=True, stdout=subprocess.DEVNULL)
    images[mode] = exr.read(out)[..., :3]

def srgb(x):  # one stop up: the walls the caustic lands on are dim
    x = np.clip(2.0 * x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)

crop = (slice(120, 256), slice(0, 170))
panels = [(images["off"], "--guide off, 256 spp: relMSE %.4f" % relmse(images["off"], ref)),
          (images["auto"], "guided, 256 spp: relMSE %.4f" % relmse(images["auto"], ref)),
          (ref, "reference, Mitsuba 3, 8192 spp")]
fig, axes = plt.subplots(1, 3, figsize=(9, 2.75))
for ax, (im, title) in zip(axes, panels):
    ax.imshow(srgb(im[crop]), interpolation="nearest")
    ax.set_title(title + " (whole image)" if im is not ref else title, fontsize=8)
    ax.axis("off")
plt.tight_layout()
plt.savefig(a.out, dpi=110)
print("wrote", a.out)
