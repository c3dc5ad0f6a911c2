# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Named materials: gas, runny fluid, honey, dry sand, moist sand, toothpaste, dough.

Each is one LAMMPS file, examples/drop-a-blob/presets/NAME.in, that sets the law's four
numbers (K, De, Z, Dv), the ambient damping and a colour as index variables, after a comment
that says what the material does.  An input script takes one with

    include ${scenes}/drop-a-blob/presets/honey.in

before it uses ${K} ${De} ${Z} ${Dv} ${ambient} (any -var on the command line still wins);
the drop-a-blob scene does (`-var preset honey`), and the explorer loads one into whatever
scene it runs.  These files are the only place a preset's numbers live.

`shape(frame)` measures what a dropped blob became; unittest/python/test_presets.py holds each
preset to its name with it, on the scene's short run.
"""

import pathlib

import numpy as np

from . import examples_dir, scene_defaults

SCENE = "drop-a-blob"
# in the order of the explorer's menu and the gallery's table: from gas to dough
NAMES = ("gas", "runny_fluid", "honey", "dry_sand", "moist_sand", "toothpaste", "dough")
LAW = ("K", "De", "Z", "Dv", "ambient")


def folder():
    return pathlib.Path(examples_dir()) / SCENE / "presets"


def load(name):
    """{K, De, Z, Dv, ambient: float, colour: str, what: the file's comment} of a preset."""
    if name not in NAMES:
        raise KeyError(f"meso_luciani.presets: no preset '{name}'; the presets are "
                       f"{', '.join(NAMES)}")
    path = folder() / f"{name}.in"
    values = scene_defaults(str(path))
    missing = [key for key in (*LAW, "colour") if key not in values]
    if missing:
        raise ValueError(f"meso_luciani.presets: {path} sets no {', '.join(missing)}")
    preset = {key: float(values[key]) for key in LAW}
    preset["colour"] = values["colour"]
    comment = [line[1:].strip() for line in path.read_text().splitlines()
               if line.startswith("#")]
    preset["what"] = " ".join(comment)
    return preset


def shape(frame, period, De, floor=0.0):
    """What a blob is, from one frame of the drop-a-blob dump (`period`: the box's width,
    periodic across; `De`: the grains'): its height above the floor (the 95th percentile of the grains' heights,
    so that a few thrown grains do not count), its width (between the 2.5th and 97.5th
    percentiles across), the fraction of grains alone (none other within 1.5 De: a gas, or a
    splash; contacts would not do, as grains packed at contact touch or not by chance) and
    the kinetic energy per grain."""
    from scipy.spatial import cKDTree
    x, y = frame["x"], frame["y"] - floor
    z = frame.get("z", 0.0 * x)
    speed2 = frame["vx"] ** 2 + frame["vy"] ** 2 + frame.get("vz", 0.0 * x) ** 2
    # only x wraps: the other two are shifted into a box far larger than the scene
    points = np.column_stack([np.mod(x, period), y - y.min(), z - z.min()])
    tree = cKDTree(points, boxsize=[period, 1e9, 1e9])
    neighbours = tree.query_ball_point(points, 1.5 * De, return_length=True)
    return {"height": float(np.percentile(y, 95)),
            "width": float(np.percentile(x, 97.5) - np.percentile(x, 2.5)),
            "alone": float(np.mean(neighbours <= 1)),
            "ke": float(0.5 * np.mean(speed2)),
            "grains": int(len(x))}


FLOOR_STIFFNESS = 10     # the scene's floor_stiffness
FLOOR_POINT = 0.75       # a floor point's thresholds, of the grains' (the lanes' ground_ratio)


def floor_law(p):
    """(K, De, Z, Dv) of the floor drop-a-blob puts under a preset `p`: the grains' law
    FLOOR_STIFFNESS times stiffer at the same damping ratio (its reduced mass is the grain's,
    twice a pair's), with points FLOOR_POINT of a grain.  The explorer lays the same floor
    under a preset it loads."""
    return (FLOOR_STIFFNESS * p["K"], FLOOR_POINT * p["De"],
            p["Z"] * (2 * FLOOR_STIFFNESS) ** 0.5, FLOOR_POINT * p["Dv"])
