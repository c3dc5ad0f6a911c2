# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The points of a fix meso/ground, for pictures: the fix never stores them (it enumerates
them around each atom), so `dump image` cannot show a floor.  ground_points() lays out the
same lattice as the fix's arguments; write_xyz() writes it for OVITO, and matplotlib can
scatter it beside the atoms of a dump.

    points = ground_points("z", 8.0, 0.5, lo=(0, 0), hi=(10, 10),
                           keep=lambda p: (p[:, 0] - 5) ** 2 + (p[:, 1] - 5) ** 2 > 1.8 ** 2)
"""

import numpy as np

AXES = "xyz"


def ground_points(axis, position, spacing, lo, hi, lattice="square", origin=(0.0, 0.0),
                  keep=None):
    """(n, 3) coordinates of the ground points in [lo, hi) of the two in-plane directions (in
    the fix's order: the first of x, y, z that is not AXIS, then the next), as
    `fix ID group meso/ground AXIS POSITION SPACING ... lattice LATTICE origin A B`.  `keep`
    is the region: a function of the (n, 3) points that says which to keep."""
    normal = AXES.index(axis)
    plane_dirs = [d for d in range(3) if d != normal]
    row = spacing * np.sqrt(3.0) / 2.0 if lattice == "hex" else spacing
    rows = np.arange(np.floor((lo[1] - origin[1]) / row) - 1, np.ceil((hi[1] - origin[1]) / row) + 2)
    columns = np.arange(np.floor((lo[0] - origin[0]) / spacing) - 2,
                        np.ceil((hi[0] - origin[0]) / spacing) + 2)
    j, i = np.meshgrid(rows, columns, indexing="ij")
    shift = np.where((lattice == "hex") & (j.astype(int) % 2 != 0), 0.5 * spacing, 0.0)
    a = (origin[0] + shift + i * spacing).ravel()
    b = (origin[1] + j * row).ravel()
    inside = (a >= lo[0]) & (a < hi[0]) & (b >= lo[1]) & (b < hi[1])
    points = np.zeros((inside.sum(), 3))
    points[:, normal] = position
    points[:, plane_dirs[0]] = a[inside]
    points[:, plane_dirs[1]] = b[inside]
    if keep is not None:
        points = points[np.asarray(keep(points), dtype=bool)]
    return points


def write_xyz(path, points, name="G"):
    """An XYZ file of the points (element `name`), which OVITO opens beside a LAMMPS dump."""
    with open(path, "w") as out:
        out.write(f"{len(points)}\nground points of fix meso/ground\n")
        for p in points:
            out.write(f"{name} {p[0]:.6g} {p[1]:.6g} {p[2]:.6g}\n")
