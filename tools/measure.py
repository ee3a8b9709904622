"""measure.py — the error measure of docs/conventions.md ("Measuring"), in one place for the
Python tools (race, crosscheck, converge, minify)."""
import numpy as np


def relmse(x, ref):
    """Relative MSE: the mean over pixels and RGB of (x - ref)^2 / (ref^2 + 0.01), in float64;
    any channels past RGB are ignored."""
    x, ref = np.asarray(x)[..., :3].astype(np.float64), np.asarray(ref)[..., :3].astype(np.float64)
    return float(np.mean((x - ref) ** 2 / (ref ** 2 + 0.01)))
