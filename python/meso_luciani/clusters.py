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
