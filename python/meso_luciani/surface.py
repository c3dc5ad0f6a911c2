# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Surfaces from particles: one closed triangle mesh per frame of a 3d dump, and the floor.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.surface DUMP OUTDIR [--format obj|ply]
        [--voxel H] [--smoothing S] [--level L] [--floor Y | --no-floor] [--every N]

writes OUTDIR/surface.<step>.obj (or .ply) for every frame of DUMP (a `dump custom` text file
with x y z, as drop-a-blob writes) and OUTDIR/floor.obj: the plane y = Y across the dump's box,
two triangles.  Blender, Houdini and most tools import either format
(python/meso_luciani/blender/render.py renders them).

The method is the usual one, with well-kept libraries for both steps: the particles' number
density on a grid of voxels H (De/4 by default) fixed in space, so that a still particle gives
the same surface in every frame, smoothed by a Gaussian of S (0.6 De) (scipy.ndimage), then
the iso-surface at L (half the close-packed density, sqrt(2)/De^3) by marching cubes
(scikit-image).  The grid reaches beyond the particles by 4 S, where the density has fallen to
nothing, so every surface is closed; at half the bulk density it encloses about the particles'
own volume, N De^3 / sqrt(2) (unittest/python/test_surface.py measures it).
"""

import argparse
import pathlib

import numpy as np

from .readers import read_dump

CLOSE_PACKED = np.sqrt(2.0)      # fcc number density at spacing 1 (De = 1)


def density_grid(points, voxel, smoothing):
    """(field, origin): the smoothed number density of `points` (N x 3) on a grid of `voxel`
    anchored at multiples of `voxel`, in particles per unit volume."""
    from scipy.ndimage import gaussian_filter
    margin = 4.0 * smoothing + 2.0 * voxel
    lo = np.floor((points.min(axis=0) - margin) / voxel) * voxel
    hi = np.ceil((points.max(axis=0) + margin) / voxel) * voxel
    shape = np.round((hi - lo) / voxel).astype(int)
    counts, _ = np.histogramdd(points, bins=shape, range=list(zip(lo, lo + shape * voxel)))
    field = gaussian_filter(counts / voxel ** 3, sigma=smoothing / voxel, mode="constant")
    return field, lo


def mesh(points, De=1.0, voxel=None, smoothing=None, level=None):
    """(vertices, faces) of the closed surface around `points`: marching cubes on
    density_grid at `level` (default half the close-packed density)."""
    from skimage.measure import marching_cubes
    voxel = voxel or 0.25 * De
    smoothing = smoothing or 0.6 * De
    level = level or 0.5 * CLOSE_PACKED / De ** 3
    field, origin = density_grid(np.asarray(points, float), voxel, smoothing)
    if field.max() <= level:
        raise ValueError(f"meso_luciani.surface: no density reaches the level {level:g} "
                         f"(the densest voxel has {field.max():.3g}): too few particles, or "
                         "a smoothing too wide for them")
    vertices, faces, _, _ = marching_cubes(field, level, spacing=(voxel,) * 3)
    return vertices + origin, faces


def enclosed_volume(vertices, faces):
    """The volume a closed, consistently wound mesh encloses (the divergence theorem)."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return float(abs(np.einsum("ij,ij->i", a, np.cross(b, c)).sum()) / 6.0)


def open_edges(faces):
    """How many edges do not have exactly two faces: 0 for a watertight mesh."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]),
                    axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return int(np.count_nonzero(counts != 2))


def floor_mesh(box, y=0.0):
    """Two triangles covering the plane y = `y` across the box's x and z ranges."""
    (xlo, xhi), _, (zlo, zhi) = box
    vertices = np.array([[xlo, y, zlo], [xhi, y, zlo], [xhi, y, zhi], [xlo, y, zhi]])
    return vertices, np.array([[0, 2, 1], [0, 3, 2]])     # the normal points up (+y)


def write_mesh(path, vertices, faces, name="surface"):
    """An .obj or .ply (ASCII) file, by the name's suffix."""
    path = pathlib.Path(path)
    if path.suffix == ".obj":
        lines = [f"o {name}"] + [f"v {x:.6g} {y:.6g} {z:.6g}" for x, y, z in vertices]
        lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    elif path.suffix == ".ply":
        lines = ["ply", "format ascii 1.0", f"comment {name}",
                 f"element vertex {len(vertices)}", "property float x", "property float y",
                 "property float z", f"element face {len(faces)}",
                 "property list uchar int vertex_indices", "end_header"]
        lines += [f"{x:.6g} {y:.6g} {z:.6g}" for x, y, z in vertices]
        lines += [f"3 {a} {b} {c}" for a, b, c in faces]
    else:
        raise ValueError(f"meso_luciani.surface: {path.name}: expected .obj or .ply")
    path.write_text("\n".join(lines) + "\n")


def dump_box(path):
    """((xlo, xhi), (ylo, yhi), (zlo, zhi)) of a text dump's first frame."""
    with open(path) as handle:
        for line in handle:
            if line.startswith("ITEM: BOX BOUNDS"):
                return tuple(tuple(float(w) for w in next(handle).split()[:2]) for _ in range(3))
    raise ValueError(f"meso_luciani.surface: {path}: not a LAMMPS text dump (no BOX BOUNDS)")


def surfaces(dump, outdir, fmt="obj", every=1, floor=0.0, De=1.0, **options):
    """Write a mesh for every `every`-th frame of `dump` into `outdir`, and the floor (None:
    none); returns [(step, vertices, faces, path)]."""
    frames = read_dump(dump)
    if not frames:
        raise ValueError(f"meso_luciani.surface: {dump}: no frames")
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    box = dump_box(dump)
    if box[2][1] - box[2][0] <= 1.01 * De:
        raise ValueError(f"meso_luciani.surface: {dump}: a 2d dump (one layer in z); "
                         "surfaces need a 3d scene (drop-a-blob: -var dim 3)")
    written = []
    for step in sorted(frames)[::every]:
        f = frames[step]
        vertices, faces = mesh(np.column_stack([f["x"], f["y"], f["z"]]), De, **options)
        path = outdir / f"surface.{step}.{fmt}"
        write_mesh(path, vertices, faces)
        written.append((step, vertices, faces, path))
    if floor is not None:
        write_mesh(outdir / f"floor.{fmt}", *floor_mesh(box, floor), name="floor")
    return written


def main():
    parser = argparse.ArgumentParser(description="a 3d dump's particles -> one closed mesh "
                                                 "per frame, and the floor")
    parser.add_argument("dump")
    parser.add_argument("outdir")
    parser.add_argument("--format", choices=("obj", "ply"), default="obj")
    parser.add_argument("--every", type=int, default=1, help="every N-th frame")
    parser.add_argument("--De", type=float, default=1.0, help="the particles' size")
    parser.add_argument("--voxel", type=float, help="grid spacing (default De/4)")
    parser.add_argument("--smoothing", type=float, help="Gaussian width (default 0.6 De)")
    parser.add_argument("--level", type=float, help="iso-density (default half close-packed)")
    parser.add_argument("--floor", type=float, default=0.0, help="the floor's height (y)")
    parser.add_argument("--no-floor", action="store_true")
    args = parser.parse_args()
    if args.every < 1:
        parser.error("--every takes a whole number from 1")
    try:
        written = surfaces(args.dump, args.outdir, args.format, args.every,
                           None if args.no_floor else args.floor, args.De, voxel=args.voxel,
                           smoothing=args.smoothing, level=args.level)
    except (OSError, ValueError) as error:
        parser.exit(1, f"{error}\n")
    print(f"meso_luciani.surface: {len(written)} meshes in {args.outdir}")


if __name__ == "__main__":
    main()
