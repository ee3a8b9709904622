#!/usr/bin/python3
"""tools/sobol_epochs.py — writes host/render/sobol_epochs.h, the generator columns that carry
drt's `sobol` sampler from one epoch of 2^m samples to the next (the host hands the render's
to the kernel in SceneGlobals::sobol_epoch_columns).

The sampler's points (shaders/sampling.glsl, sobol_2d) are a digital sequence in base 2: the
sample index i, as a vector of bits, times a generator matrix per coordinate gives the point's
binary digits (row 0 the most significant). x is van der Corput's (the identity matrix, Sobol'
dimension 0). y's first m columns, those of the index within an epoch, are two small Sobol'
nets in Kensler's correlated arrangement:

    i = hi * 2^a + lo  (a = floor(m / 2), b = m - a),
    x = (lo's a bits, reversed | hi's b bits, reversed)      van der Corput
    y = (Sobol'_b(hi)          | Sobol'_a(lo))               Sobol' dimension 1 of each half

so x's top a digits (its 2^a columns) come from lo and its next b digits (the sub-column within
a cell) from hi, which also gives y's top b digits (the row): every cell of a row takes the same
sub-column, every cell of a column the same sub-row, as in correlated multi-jittered sampling
(Kensler 2013), and the 2^m points are still a (0,m,2)-net (each half is a (0,2)-net of its
own). tools/edge_samplers.py measures what that is worth on edges.

The epoch columns, y's columns m to 31 (the epoch number's bits), are what this tool finds:
columns such that for every k >= m the first 2^k points are a (0,k,2)-net, so that epochs
accumulate as a Sobol' sequence's do. In terms of the matrix C (x's is the identity), that
holds when every square block C[0:d2, d1:d1+d2] with d1 + d2 = k is nonsingular over GF(2)
(Niederreiter's condition with one matrix the identity). Column k - 1 enters the k conditions
for d1 = 0..k - 1 linearly (a determinant is linear in one column), so the tool solves that
GF(2) system for it, choosing row k - 1 of the earlier epoch columns at random until the
system is consistent. Every solution is checked again before it is written. The epoch's own
columns keep zeros below row m, so within the first epoch y's lower digits come from the
scramble alone.

    tools/sobol_epochs.py [--out host/render/sobol_epochs.h] [--max-m 20]
"""
import argparse
import os
import random
from math import comb

BITS = 32


def rank(columns):
    """Rank over GF(2) of bit vectors."""
    basis = []
    for v in columns:
        for b in basis:
            v = min(v, v ^ b)
        if v:
            basis.append(v)
    return len(basis)


def block_nonsingular(C, d1, d2):
    """Whether rows 0..d2-1 of columns d1..d1+d2-1 of C are independent."""
    mask = (1 << d2) - 1
    return rank([C[c] & mask for c in range(d1, d1 + d2)]) == d2


def is_net(C, k):
    """Whether the first 2^k points of (identity, C) are a (0,k,2)-net in base 2."""
    return all(block_nonsingular(C, d1, k - d1) for d1 in range(k + 1))


def epoch_block(m):
    """y's columns 0..m-1: Sobol' dimension 1 of hi in rows 0..b-1, of lo in rows b..m-1."""
    a = m // 2
    b = m - a
    C = [0] * BITS
    for c in range(a):          # lo's bit c
        C[c] = sum(1 << (b + r) for r in range(a) if comb(c, r) % 2)
    for c in range(a, m):       # hi's bit c - a
        C[c] = sum(1 << r for r in range(b) if comb(c - a, r) % 2)
    return C


def solve_gf2(equations, n):
    """A solution x of the equations (mask, rhs): parity(mask & x) = rhs, or None."""
    rows = [mask | (rhs << n) for mask, rhs in equations]
    pivots = []
    for bit in range(n):
        p = next((r for r in rows if (r >> bit) & 1), None)
        if p is None:
            continue
        rows.remove(p)
        rows = [r ^ p if (r >> bit) & 1 else r for r in rows]
        pivots = [(q ^ p if (q >> bit) & 1 else q, b) for q, b in pivots]
        pivots.append((p, bit))
    if any(r >> n for r in rows):
        return None
    return sum(1 << bit for p, bit in pivots if (p >> n) & 1)


def epoch_columns(m, seed=1):
    rng = random.Random(seed * 1000 + m)
    C = epoch_block(m)
    for k in range(m + 1, BITS + 1):
        for _ in range(1000):
            D = list(C)
            for c in range(m, k - 1):
                if rng.random() < 0.5:
                    D[c] ^= 1 << (k - 1)
            equations = []
            for d1 in range(k):
                d2 = k - d1
                mask = 0
                for r in range(d2):   # det([D[d1:k-1] | e_r]) is the coefficient of row r
                    mask |= (rank([D[c] & ((1 << d2) - 1) for c in range(d1, k - 1)] + [1 << r])
                             == d2) << r
                equations.append((mask, 1))
            column = solve_gf2(equations, k)
            if column is not None:
                D[k - 1] = column
                C = D
                break
        else:
            raise SystemExit("sobol_epochs: no column %d for m = %d" % (k - 1, m))
    for k in range(m, BITS + 1):
        assert is_net(C, k), (m, k)
    return C


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "host", "render", "sobol_epochs.h"))
    ap.add_argument("--max-m", type=int, default=20)   # MAX_SPP = 2^20
    a = ap.parse_args()
    rows = []
    for m in range(a.max_m + 1):
        cols = ["0x%08xu" % c for c in epoch_columns(m)[m:]] + ["0"] * m
        rows.append("    // m = %d: columns %d to 31\n    {" % (m, m)
                    + ",\n     ".join(", ".join(cols[i:i + 6]) for i in range(0, 32, 6)) + "},\n")
    text = ("// sobol_epochs.h — generated by tools/sobol_epochs.py; do not edit.\n"
            "// For an epoch of 2^m samples, the generator columns of the `sobol` sampler's y for the\n"
            "// epoch number's bits (y's columns m to 31, then zeros): with them the first 2^k points\n"
            "// are a (0,k,2)-net for every k >= m (tools/sobol_epochs.py says how they are found).\n"
            "#pragma once\n\n#include <cstdint>\n\nnamespace drt {\n\n"
            "inline constexpr uint32_t SOBOL_EPOCH_COLUMNS[%d][32] = {\n" % (a.max_m + 1)
            + "".join(rows) + "};\n\n} // namespace drt\n")
    with open(a.out, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
