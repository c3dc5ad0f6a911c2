# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Clusters of particles: grains moving as one rigid block (avalanches) and the fragments of a
bonded solid."""

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph
from scipy.spatial import cKDTree


def rigid_clusters(before, after, radius, moving=0.05, together=0.02, reach=1.05):
    """Sub-piles: groups of grains that move as one block between two frames.

    `before` and `after` are positions of the same grains (rows alike), `radius` their radii.
    A grain moves if it goes further than `moving`; two moving grains within reach x (R_i + R_j)
    of each other move together if their separation vector changes by less than `together`
    (both in grain diameters).  The blocks are the connected components of that graph
    (scipy.sparse.csgraph).  Returns the block sizes, largest first, and the moving count."""
    before, after = np.asarray(before, float), np.asarray(after, float)
    radius = np.asarray(radius, float)
    move = np.linalg.norm(after - before, axis=1) > moving
    index = np.flatnonzero(move)
    if len(index) == 0:
        return np.zeros(0, int), 0
    tree = cKDTree(before[index])
    pairs = tree.query_pairs(2.0 * reach * radius.max(), output_type="ndarray")
    a, b = index[pairs[:, 0]], index[pairs[:, 1]]
    near = np.linalg.norm(before[a] - before[b], axis=1) < reach * (radius[a] + radius[b])
    rigid = np.linalg.norm((after[a] - after[b]) - (before[a] - before[b]), axis=1) < together
    keep = near & rigid
    graph = sparse.coo_matrix((np.ones(keep.sum()), (pairs[keep, 0], pairs[keep, 1])),
                              shape=(len(index), len(index)))
    _, labels = csgraph.connected_components(graph, directed=False)
    return np.sort(np.bincount(labels))[::-1], int(len(index))


def frame_blocks(frames, moving_at_least):
    """The rigid blocks between each pair of consecutive frames of a 2d dump (read_dump's
    {step: frame}) in which `moving_at_least` grains or more move: for each, (step, block
    sizes largest first, moving count, (before, after, radius) of the grains in both)."""
    steps = sorted(frames)
    for a, b in zip(steps, steps[1:]):
        ids = np.intersect1d(frames[a]["id"], frames[b]["id"])
        pick = [np.isin(frames[s]["id"], ids) for s in (a, b)]
        before = np.column_stack([frames[a]["x"][pick[0]], frames[a]["y"][pick[0]]])
        after = np.column_stack([frames[b]["x"][pick[1]], frames[b]["y"][pick[1]]])
        radius = frames[a]["radius"][pick[0]]
        sizes, moving = rigid_clusters(before, after, radius)
        if moving >= moving_at_least:
            yield a, sizes, moving, (before, after, radius)


def fragments(ids, bonds):
    """The pieces a bonded solid is in: the connected components of the graph whose nodes are
    the atom IDs `ids` and whose edges are the ID pairs `bonds` (read_local_dump of a
    batom1 batom2 dump).  Returns {atom ID: fragment label} and the fragment sizes, largest
    first."""
    ids = np.asarray(ids, dtype=int)
    index = {int(i): k for k, i in enumerate(ids)}
    edges = np.array([(index[a], index[b]) for a, b in np.asarray(bonds, dtype=int).reshape(-1, 2)],
                     dtype=int).reshape(-1, 2)
    graph = sparse.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])),
                              shape=(len(ids), len(ids)))
    _, labels = csgraph.connected_components(graph, directed=False)
    _, sizes = np.unique(labels, return_counts=True)
    return {int(i): int(l) for i, l in zip(ids, labels)}, np.sort(sizes)[::-1]


def size_law(sizes, smallest=2):
    """Are cluster sizes self-similar?  Fits, by maximum likelihood, a discrete power law
    P(s) ~ s^-alpha (normalised by the Hurwitz zeta function, scipy.special.zeta) and a
    discrete exponential P(s) ~ q^s to the sizes >= `smallest`, and compares them by Vuong's
    likelihood-ratio test (Clauset, Shalizi and Newman, SIAM Review 51, 661, 2009): `ratio` > 0
    favours the power law, `p` is the chance of so large a |ratio| if neither fits better.
    scipy has no discrete power-law fit, hence this one.  Returns a dict with n, the decades
    the sizes span (log10 of largest over smallest), alpha, q, ratio and p."""
    from scipy import optimize, special
    s = np.asarray(sizes, float)
    s = s[s >= smallest]
    n = len(s)
    out = {"n": n, "decades": float(np.log10(s.max() / smallest)) if n else 0.0,
           "alpha": float("nan"), "q": float("nan"), "ratio": float("nan"), "p": float("nan")}
    if n < 10 or s.max() == smallest:
        return out
    log_s = np.log(s)
    fit = optimize.minimize_scalar(
        lambda a: a * log_s.sum() + n * np.log(special.zeta(a, smallest)),
        bounds=(1.0001, 10.0), method="bounded")
    alpha = fit.x
    excess = s - smallest
    q = excess.mean() / (1.0 + excess.mean())
    power = -alpha * log_s - np.log(special.zeta(alpha, smallest))
    geometric = np.log(1.0 - q) + excess * np.log(q)
    difference = power - geometric
    ratio = difference.sum()
    spread = difference.std()
    p = float(special.erfc(abs(ratio) / (spread * np.sqrt(2.0 * n)))) if spread > 0 else 1.0
    out.update(alpha=float(alpha), q=float(q), ratio=float(ratio), p=p)
    return out
