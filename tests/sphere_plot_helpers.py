"""Shared helpers of the tests of ftjam.plotting.sphere: the paper's cases and artist lookups."""

import numpy as np

import ftjam

#: The two failure cases of the paper's example (Section 4): (B, d) with B/|B| the printed axes.
PAPER_B = np.array([[0.0, -0.428, 0.0], [0.409, 0.0, -0.098]])
PAPER_D = np.array([0.331, 0.2443])


def by_gid(artists, gid):
    return [a for a in artists if a.get_gid() == gid]


def offsets3d(collection):
    """The 3-D positions of a 3-D scatter, shape (n, 3)."""
    return np.column_stack([np.asarray(c, float) for c in collection._offsets3d])


def line_end(line):
    return np.array(line.get_data_3d())[:, -1]


def non_degenerate_result(seed=7, K=6):
    rng = np.random.default_rng(seed)
    B = np.array([1.0, 0.3, 0.2]) + 0.4 * rng.normal(size=(K, 3))
    B[::2] *= -1  # mixed senses, so that the realignment has work to do
    return ftjam.combine(B, rng.uniform(0.5, 1.5, size=K))
