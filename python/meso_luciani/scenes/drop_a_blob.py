# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/drop-a-blob: every preset dropped in 2d, three in 3d, measured and pictured."""

import pathlib
import re

from .. import presets
from ..readers import read_dump
from .common import publish, run_example

# 3d, a smaller ball over a shorter time: a paste's ball has ~380 viscous links a grain
IN_3D = ("runny_fluid", "moist_sand", "toothpaste")
VARIABLES_3D = ("-var", "dim", "3", "-var", "radius", "4", "-var", "time", "40")


def drop(preset, workdir, *variables):
    """Run the scene with `preset` in `workdir`; returns (log text, time step, its frames as
    [(time, presets.shape(frame))], in time order)."""
    log, dt = run_example("drop-a-blob", workdir, "-var", "preset", preset, *variables)
    De, width = map(float, re.search(r"^blob: De (\S+), box width (\S+)", log, re.M).groups())
    frames = read_dump(pathlib.Path(workdir) / "drop-a-blob.dump")
    return log, dt, [(step * dt, presets.shape(frames[step], width, De))
                     for step in sorted(frames)]


LANDED = 6.0    # time units: twice the fall's from the scene's gap of 4 (gravity 1)


def landing_and_end(shapes):
    """The blob's shape once it has landed (the first frame at LANDED or later) and at the
    end of the run."""
    return next(shape for t, shape in shapes if t >= LANDED), shapes[-1][1]


def montage(pictures, target, columns=4):
    """The pictures side by side, each with its preset's name under it (Pillow)."""
    from PIL import Image, ImageDraw
    tiles = [(name, Image.open(path).convert("RGB")) for name, path in pictures]
    width, height = tiles[0][1].size
    scale = 0.4
    w, h = int(width * scale), int(height * scale)
    rows = -(-len(tiles) // columns)
    sheet = Image.new("RGB", (columns * w, rows * (h + 24)), "white")
    draw = ImageDraw.Draw(sheet)
    for k, (name, tile) in enumerate(tiles):
        x, y = (k % columns) * w, (k // columns) * (h + 24)
        sheet.paste(tile.resize((w, h)), (x, y))
        draw.text((x + w // 2 - 4 * len(name), y + h + 4), name, fill="black")
    sheet.save(target)


def gallery_section(tmp, figures):
    rows, pictures = [], {2: [], 3: []}
    for dim, names, extra in ((2, presets.NAMES, ()), (3, IN_3D, VARIABLES_3D)):
        for name in names:
            work = pathlib.Path(tmp) / f"blob-{dim}d-{name}"
            _, dt, shapes = drop(name, work, *extra)
            landed, end = landing_and_end(shapes)
            landed_at = next(t for t, _ in shapes if t >= LANDED)
            rows.append((dim, name, presets.load(name), dt, landed_at, landed, shapes[-1][0],
                         end))
            pictures[dim].append((name, work / "drop-a-blob.png"))
    for dim in (2, 3):
        montage(pictures[dim], pathlib.Path(tmp) / f"drop-a-blob-{dim}d.png",
                columns=min(4, len(pictures[dim])))
        publish("drop-a-blob", f"drop-a-blob-{dim}d.png",
                pathlib.Path(tmp) / f"drop-a-blob-{dim}d.png")
    out = ["## drop-a-blob", "",
           "Not a figure of the paper: the animator's template.  A disk (2d, radius 8, 233 "
           "grains) or a ball (3d, radius 4, 386 grains) of one named material "
           "(`examples/drop-a-blob/presets`, `meso_luciani.presets`) falls from 4 above a floor "
           "ten times stiffer than its grains and lands as that material does.  The last "
           "frame of each, the floor drawn by `dump image ... fix floor`:", "",
           "![drop-a-blob in 2d](../examples/drop-a-blob/drop-a-blob-2d.png)", "",
           "![drop-a-blob in 3d](../examples/drop-a-blob/drop-a-blob-3d.png)", "",
           "`build/lmp-meso -in examples/drop-a-blob/in.drop-a-blob -var preset honey` "
           "(`-var dim 3`, `-var short 1`)", "",
           "Height: of the 95th percentile grain; width: between the 2.5th and 97.5th "
           "percentiles across; alone: the fraction of grains with no other within 1.5 De; "
           "KE: per grain (`presets.shape`).", "",
           "| dim | preset | K | Z | De | Dv | ambient | dt | landed at | height | width | "
           "alone | end at | height | width | alone | KE |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for dim, name, p, dt, t1, landed, t2, end in rows:
        out.append(f"| {dim} | {name} | {p['K']:g} | {p['Z']:g} | {p['De']:g} | {p['Dv']:g} | "
                   f"{p['ambient']:g} | {dt:.3g} | {t1:.0f} | {landed['height']:.1f} | "
                   f"{landed['width']:.1f} | {landed['alone']:.2f} | {t2:.0f} | "
                   f"{end['height']:.1f} | {end['width']:.1f} | {end['alone']:.2f} | "
                   f"{end['ke']:.2g} |")
    out += ["", "What each preset is held to, on the short run (radius 5, 40 time units), is "
                "in `unittest/python/test_presets.py`.  A runny fluid's puddle reaches across "
                "the periodic box (16 radii), so its width there is the box's.  From here to "
                "surfaces, a Blender render and a movie, with what each step costs: "
                "[doc/animation.md](animation.md).", ""]
    return out
