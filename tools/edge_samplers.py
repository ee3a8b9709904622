#!/usr/bin/python3
"""tools/edge_samplers.py — which 2D point set integrates an edge best: the squared error of the
area under random straight edges through the unit square, estimated from N points of each of
drt's stratified patterns, built as shaders/sampling.glsl builds them:

  jittered  plain N = m x n jittered cells (Shirley 10.11.1), for comparison;
  mj        multi-jittered (Chiu, Shirley & Wang 1994): CMJ's cells and sub-cells, but each
            row and each column shuffled on its own, for comparison;
  cmj       correlated multi-jittered (Kensler 2013), drt's `jittered`;
  sobol     drt's `sobol` for a power-of-two epoch (sampling.glsl, sobol_2d): a (0,2)-net whose
            cells and sub-cells are two Sobol' nets of half the digits, in CMJ's correlated
            arrangement, each block of digits under its own hashed nested scramble;
  net       the (0,2)-net of Sobol' dimensions 0 and 1 under the hashed Owen scramble (Burley
            2020's Laine-Karras hash): drt's `sobol` before, and still for other epochs;
  owen      that net under a fully random nested uniform scramble (Owen 1995);
  xor       that net under a random digital shift only (one XOR a dimension).

mj against cmj shows where CMJ's lead comes from: the same strata, but in CMJ every cell of a
column takes the same sub-row and every cell of a row the same sub-column, so its points sit
almost on a jittered lattice; shuffled independently they lose that, and more than the net
gives up. Owen's scramble draws the net's sub-cells apart in the same way (net, owen). drt's
sobol keeps CMJ's correlation inside a net, and with the net's finer strata it is the best of
them all (6-20 % below cmj at 16 to 1024 points, 40,000 trials).

An edge in one 2D pair is where a pixel's error comes from at a silhouette (the pixel pair) and
at a shadow's edge (the light pair), so this is the comparison behind README "Which sampler
when". Each trial draws a fresh randomisation of every pattern and one random line; the exact
area comes from clipping the square by the line.

    tools/edge_samplers.py [--points 16,64,128,256,512,1024] [--trials 40000] [--seed 1]
                           [--epochs 8]
"""
import argparse
import os
import re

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


def block_scramble(digits, top, m, seeds):
    """sampling.glsl's sobol_block_scramble: the sub-cell digits under a nested scramble of their
    own, the cell digits and the rest under one on every digit above."""
    sub_mask = np.uint64(((1 << m) - 1) & ~((1 << top) - 1))
    return ((laine_karras(digits, seeds[0]) & ~sub_mask & M32)
            | ((laine_karras(digits >> np.uint64(top), seeds[1]) << np.uint64(top)) & sub_mask))


def epoch_columns(m):
    """y's generator columns for the epoch number's bits, from host/render/sobol_epochs.h."""
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "..", "host", "render", "sobol_epochs.h")) as f:
        rows = re.findall(r"\{([^{}]*)\}", f.read().split("= {", 1)[1])
    return [int(c.strip().rstrip("u"), 16) for c in rows[m].split(",")
            if c.strip().startswith("0x")]


def drt_sobol(n, trials, rng, epochs=1):
    """The first `epochs` epochs of n samples each."""
    m = n.bit_length() - 1
    assert n == 1 << m, "drt's sobol epoch is a power of two"
    a, b = m // 2, m - m // 2
    i = np.arange(n * epochs, dtype=np.uint64)[None, :].repeat(trials, 0)
    within, e = i & np.uint64(n - 1), i >> np.uint64(m)
    lo, hi = within & np.uint64((1 << a) - 1), within >> np.uint64(a)
    y = sobol_dim1_digits(hi) | (sobol_dim1_digits(lo) << np.uint64(b))
    for k, column in enumerate(epoch_columns(m)[:max(epochs - 1, 0).bit_length()]):
        y ^= np.where((e >> np.uint64(k)) & np.uint64(1), np.uint64(column), np.uint64(0))
    pts = []
    for d, top in zip((i, y), (a, b)):
        seeds = [rng.integers(0, 2 ** 32, (trials, 1), dtype=np.uint64) for _ in range(2)]
        d = block_scramble(d, top, m, seeds)
        pts.append((reverse_bits(d) >> np.uint64(8)).astype(np.float64) / 2 ** 24
                   + rng.random(d.shape) / 2 ** 24)
    return np.stack(pts, -1)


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
    ap.add_argument("--points", default="16,64,128,256,512,1024")
    ap.add_argument("--trials", type=int, default=40000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--epochs", type=int, default=1,
                    help="also the first 2, 4, ... of this many epochs of each count: drt's "
                         "sobol, Sobol's own sequence, CMJ's epochs drawn independently")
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
    names = ["jittered", "mj", "cmj", "sobol", "net", "owen", "xor"]
    print(("%6s" + " %11s" * len(names) + "   sobol/cmj net/cmj owen/cmj mj/cmj xor/cmj")
          % tuple(["points"] + names))
    for n in [int(x) for x in a.points.split(",")]:
        e = {"jittered": error(jittered(n, a.trials, rng)), "mj": error(mj(n, a.trials, rng)),
             "cmj": error(cmj(n, a.trials, rng)),
             "sobol": error(drt_sobol(n, a.trials, rng)),
             "net": error(net(n, a.trials, laine_karras, rng)),
             "owen": error(net(n, a.trials, owen_random, rng)),
             "xor": error(net(n, a.trials, digital_shift, rng))}
        print(("%6d" + " %11.4g" * len(names) + "   %9.3f %7.3f %8.3f %6.3f %7.3f") % tuple(
            [n] + [e[k] for k in names] + [e[k] / e["cmj"] for k in ("sobol", "net", "owen", "mj",
                                                                     "xor")]))
    if a.epochs > 1:
        print("\nover epochs of each count: the first E epochs together")
        print("%6s %6s %11s %11s %11s   sobol/cmj net/cmj sobol/net"
              % ("points", "E", "cmj", "sobol", "net"))
        for n in [int(x) for x in a.points.split(",")]:
            E = 2
            while E <= a.epochs:
                c = error(np.concatenate([cmj(n, a.trials, rng) for _ in range(E)], 1))
                so = error(drt_sobol(n, a.trials, rng, E))
                ne = error(net(n * E, a.trials, laine_karras, rng))
                print("%6d %6d %11.4g %11.4g %11.4g   %9.3f %7.3f %9.3f"
                      % (n, E, c, so, ne, so / c, ne / c, so / ne))
                E *= 2


if __name__ == "__main__":
    main()
