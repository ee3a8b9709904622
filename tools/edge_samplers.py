#!/usr/bin/python3
"""tools/edge_samplers.py — which 2D point set integrates an edge best: the squared error of the
area under random straight edges through the unit square, estimated from N points of each of
drt's stratified patterns, built as shaders/sampling.glsl builds them:

  jittered  plain N = m x n jittered cells (Shirley 10.11.1), for comparison;
  mj        multi-jittered (Chiu, Shirley & Wang 1994): CMJ's cells and sub-cells, but each
            row and each column shuffled on its own, for comparison;
  cmj       correlated multi-jittered (Kensler 2013), drt's `jittered`;
  sobol     the (0,2)-net of Sobol' dimensions 0 and 1 under drt's hashed Owen scramble
            (Burley 2020's Laine-Karras hash), drt's `sobol`;
  owen      the same net under a fully random nested uniform scramble (Owen 1995);
  xor       the same net under a random digital shift only (one XOR a dimension).

mj against cmj shows where CMJ's lead comes from: the same strata, but in CMJ every cell of a
column takes the same sub-row and every cell of a row the same sub-column, so its points sit
almost on a jittered lattice; shuffled independently they lose that, and more than the net
gives up. The digital shift keeps the net's own regular structure and comes closest to CMJ.

An edge in one 2D pair is where a pixel's error comes from at a silhouette (the pixel pair) and
at a shadow's edge (the light pair), so this is the comparison behind README "Which sampler
when". Each trial draws a fresh randomisation of every pattern and one random line; the exact
area comes from clipping the square by the line.

    tools/edge_samplers.py [--points 64,128,256,512] [--trials 40000] [--seed 1]
"""
import argparse

import numpy as np

M32 = np.uint64(0xFFFFFFFF)


def u32(x):
    return x & M32


def reverse_bits(x):
    r = np.zeros_like(x)
    for b in range(32):
        r |= ((x >> np.uint64(b)) & np.uint64(1)) << np.uint64(31 - b)
    return r


def sobol_dim1_digits(i):
    """Sobol' dimension 1 in the index's digit order (sampling.glsl, sobol_dim1_digits)."""
    x = i.copy()
    for shift, mask in [(1, 0x55555555), (2, 0x33333333), (4, 0x0F0F0F0F), (8, 0x00FF00FF),
                        (16, 0x0000FFFF)]:
        x ^= (x >> np.uint64(shift)) & np.uint64(mask)
    return x


def laine_karras(x, seed):
    """sampling.glsl's laine_karras_permutation."""
    x = u32(x + seed)
    for c in (0x6C50B47C, 0xB82F1E52, 0xC7AFE638, 0x8D22F6E6):
        x = u32(x ^ u32(x * np.uint64(c)))
    return x


def mix64(h):
    h ^= h >> np.uint64(31)
    h *= np.uint64(0xD6E8FEB86659FD93)
    h ^= h >> np.uint64(32)
    return h


def owen_random(digits, seed):
    """A fully random nested uniform scramble: digit d flips by a hash of the digits above it."""
    out = digits.copy()
    with np.errstate(over="ignore"):
        for d in range(24):
            prefix = digits & np.uint64((1 << d) - 1)
            h = mix64(prefix * np.uint64(0x9E3779B97F4A7C15) + seed * np.uint64(0xBF58476D1CE4E5B9)
                      + np.uint64(d + 1) * np.uint64(0x94D049BB133111EB))
            out ^= (h & np.uint64(1)) << np.uint64(d)
    return out


def grid(n):
    """sampler.cpp's strata_grid: as square as n allows."""
    x = int(n ** 0.5)
    while x > 1 and n % x:
        x -= 1
    return x, n // x


def net(n, trials, scramble, rng):
    i = np.arange(n, dtype=np.uint64)[None, :].repeat(trials, 0)
    pts = []
    for digits in (i.copy(), sobol_dim1_digits(i)):
        seed = rng.integers(0, 2 ** 32, (trials, 1), dtype=np.uint64)
        d = scramble(digits, seed)
        # The top 24 digits as a float, the rest uniform, as the GPU's float would round.
        pts.append((reverse_bits(d) >> np.uint64(8)).astype(np.float64) / 2 ** 24
                   + rng.random(d.shape) / 2 ** 24)
    return np.stack(pts, -1)


def cmj(n, trials, rng):
    m, k = grid(n)
    c = np.arange(n)[None, :].repeat(trials, 0)
    cx, cy = c % m, c // m
    # The sub-column of a sample follows a permutation of its row, the sub-row one of its column.
    col_of_row = np.argsort(rng.random((trials, k)), 1)
    row_of_col = np.argsort(rng.random((trials, m)), 1)
    sy = np.take_along_axis(col_of_row, cy, 1)
    sx = np.take_along_axis(row_of_col, cx, 1)
    j = rng.random((trials, n, 2))
    return np.stack([(cx + (sy + j[..., 0]) / k) / m, (cy + (sx + j[..., 1]) / m) / k], -1)


def mj(n, trials, rng):
    m, k = grid(n)
    c = np.arange(n)[None, :].repeat(trials, 0)
    cx, cy = c % m, c // m
    t = np.arange(trials)[:, None]
    # Each row's cells take their sub-rows in a shuffle of their own, each column's cells their
    # sub-columns (CMJ shares one shuffle among all rows, one among all columns).
    sub_row = np.argsort(rng.random((trials, k, m)), 2)[t, cy, cx]
    sub_col = np.argsort(rng.random((trials, m, k)), 2)[t, cx, cy]
    j = rng.random((trials, n, 2))
    return np.stack([(cx + (sub_col + j[..., 0]) / k) / m, (cy + (sub_row + j[..., 1]) / m) / k],
                    -1)


def digital_shift(digits, seed):
    return digits ^ seed


def jittered(n, trials, rng):
    m, k = grid(n)
    c = np.arange(n)[None, :].repeat(trials, 0)
    j = rng.random((trials, n, 2))
    return np.stack([(c % m + j[..., 0]) / m, (c // m + j[..., 1]) / k], -1)


def clipped_area(normal, offset):
    """Area of {p in [0,1]^2 : normal . (p - centre) > offset} (Sutherland-Hodgman, one plane)."""
    square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    f = [normal[0] * (x - 0.5) + normal[1] * (y - 0.5) - offset for x, y in square]
    poly = []
    for k in range(4):
        a, b, fa, fb = square[k], square[(k + 1) % 4], f[k], f[(k + 1) % 4]
        if fa > 0:
            poly.append(a)
        if (fa > 0) != (fb > 0):
            t = fa / (fa - fb)
            poly.append((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))
    area = 0.0
    for k in range(len(poly)):
        (x1, y1), (x2, y2) = poly[k], poly[(k + 1) % len(poly)]
        area += x1 * y2 - x2 * y1
    return abs(area) / 2


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", default="64,128,256,512")
    ap.add_argument("--trials", type=int, default=40000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    theta = rng.random(a.trials) * 2 * np.pi
    normal = np.stack([np.cos(theta), np.sin(theta)], -1)
    offset = rng.random(a.trials) - 0.5
    exact = np.array([clipped_area(normal[t], offset[t]) for t in range(a.trials)])

    def error(p):
        inside = ((p[..., 0] - 0.5) * normal[:, None, 0] + (p[..., 1] - 0.5) * normal[:, None, 1]
                  - offset[:, None]) > 0
        return float(np.mean((inside.mean(1) - exact) ** 2))

    print("mean squared error of the area under a random edge, %d trials" % a.trials)
    names = ["jittered", "mj", "cmj", "sobol", "owen", "xor"]
    print(("%6s" + " %11s" * len(names) + "   cmj/sobol cmj/owen cmj/mj cmj/xor")
          % tuple(["points"] + names))
    for n in [int(x) for x in a.points.split(",")]:
        e = {"jittered": error(jittered(n, a.trials, rng)), "mj": error(mj(n, a.trials, rng)),
             "cmj": error(cmj(n, a.trials, rng)),
             "sobol": error(net(n, a.trials, laine_karras, rng)),
             "owen": error(net(n, a.trials, owen_random, rng)),
             "xor": error(net(n, a.trials, digital_shift, rng))}
        print(("%6d" + " %11.4g" * len(names) + "   %9.3f %8.3f %6.3f %7.3f") % tuple(
            [n] + [e[k] for k in names] +
            [e["cmj"] / e["sobol"], e["cmj"] / e["owen"], e["cmj"] / e["mj"], e["cmj"] / e["xor"]]))


if __name__ == "__main__":
    main()
