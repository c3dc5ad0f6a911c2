#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""A grain at rest in a dimple of fix meso/ground's square lattice, computed by the fix:
the grain falls under gravity onto the virtual ground and settles; the figure shows the lattice
(top view, with the reach of the law in the plane at the grain's height) and a side cut.

Run:  PYTHONPATH=python /usr/bin/python3 doc/figures/ground_dimple.py [OUTPUT.png]
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from lammps import lammps

import meso_luciani

SPACING, DE, ORIGIN = 0.6, 0.75, (0.1, 0.2)    # as in examples/ground-rest


def settle():
    lmp = meso_luciani.load(lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]))
    meso_luciani.run_scene(lmp, "ground-rest", spacing=SPACING, De=DE, steps=20000)
    x = np.array(lmp.gather_atoms("x", 1, 3)[:3])
    contacts = lmp.extract_fix("floor", 0, 1, 3)
    lmp.close()
    return x, contacts


def main(output):
    x, contacts = settle()
    reach = np.sqrt(DE ** 2 - x[2] ** 2)
    fig, (top, side) = plt.subplots(1, 2, figsize=(10, 4.4))
    i = np.arange(-3, 4)
    gx, gy = np.meshgrid(ORIGIN[0] + (np.round((x[0] - ORIGIN[0]) / SPACING) + i) * SPACING,
                         ORIGIN[1] + (np.round((x[1] - ORIGIN[1]) / SPACING) + i) * SPACING)
    near = np.hypot(gx - x[0], gy - x[1]) < reach
    top.plot(gx[~near], gy[~near], "o", color="0.6", ms=5, label="ground points")
    top.plot(gx[near], gy[near], "o", color="tab:red", ms=7, label=f"in contact ({contacts:.0f})")
    top.add_patch(plt.Circle(x[:2], reach, fill=False, color="tab:blue", ls="--",
                             label="reach of De at the grain's height"))
    top.plot(*x[:2], "*", color="tab:blue", ms=14, label="grain at rest")
    top.set_aspect("equal")
    top.set_xlim(x[0] - 2 * SPACING, x[0] + 2 * SPACING)
    top.set_ylim(x[1] - 2 * SPACING, x[1] + 2 * SPACING)
    top.set_title(f"top view: square lattice, SPACING {SPACING}")
    top.legend(fontsize=8, loc="upper right")
    side.plot(gx[0], np.zeros_like(gx[0]), "o", color="0.6", ms=6)
    side.add_patch(plt.Circle((x[0], x[2]), 0.5, color="orange", alpha=0.8))
    side.add_patch(plt.Circle((x[0], x[2]), DE, fill=False, color="tab:blue", ls="--"))
    side.axhline(0, color="0.3", lw=0.8)
    side.set_aspect("equal")
    side.set_xlim(x[0] - 2 * SPACING, x[0] + 2 * SPACING)
    side.set_ylim(-0.4, 1.6)
    side.set_title(f"side view: the grain rests at height {x[2]:.3f} in a dimple")
    fig.suptitle("fix meso/ground: a grain in a dimple (computed by the fix)")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(output)), exist_ok=True)
    fig.savefig(output, dpi=90)
    print(f"wrote {output}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/doc/ground_dimple.png")
