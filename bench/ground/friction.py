#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Friction that emerges from a coarse fix meso/ground, side by side with LAMMPS's Coulomb wall.

1. A grain launched at speed 1 along the ground under gravity (g = 1): the distance it slides
   before it stops, against SPACING/De (ground law K De=0.75 Z, K and Z scaled with SPACING so
   that the ground's stiffness per unit length is fixed).
2. A 2d column of 10 x 20 IP1 grains collapsing with ambient viscosity: the slope of the heap,
   against SPACING/De (ground IP1, De = 0.5).
3. fix wall/gran hooke/history with the friction coefficient that matches the stopping distance
   of one ground (mu = v^2 / (2 g d)), in the same two scenes.

Run:  PYTHONPATH=python /usr/bin/python3 bench/ground/friction.py  (about a minute)
Prints Markdown tables; doc/fix_meso_ground.rst quotes them.
"""


import numpy as np
from lammps import lammps

import meso_luciani
from meso_luciani.granular import pile_slope


def open_lammps():
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    return meso_luciani.load(lmp)


def atoms(lmp, name):
    n = lmp.get_natoms()
    return np.array(lmp.gather_atoms(name, 1, 3)[: 3 * n]).reshape(n, 3)


def slide(ratio=None, wall_mu=None, speed=1.0, time=40.0):
    """examples/ground-slide on fix meso/ground at SPACING = ratio * De, or on a Coulomb wall:
    the distance travelled until the grain is caught (it moves less than 0.3 in 2 time units;
    a grain caught in a dimple still rocks in it)."""
    lmp = open_lammps()
    if wall_mu is None:
        meso_luciani.run_scene(lmp, "ground-slide", spacing=ratio * 0.75, De=0.75, speed=speed,
                               steps=0)
    else:
        lmp.commands_string(SPHERE_SLIDE.format(wall=wall(wall_mu), speed=speed))
    x0 = atoms(lmp, "x")[0, 0]
    history, t = [x0], 0.0
    while t < time:
        lmp.command("run 250")
        t += 0.25
        history.append(atoms(lmp, "x")[0, 0])
        if len(history) > 8 and abs(history[-1] - history[-9]) < 0.3:
            t -= 2.0
            break
    lmp.close()
    return history[-1] - x0, t


# The same slide on LAMMPS's frictional wall: a sphere of diameter 1 (fix nve: no rolling).
SPHERE_SLIDE = """
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary f f p
region box block -50 1000 -1 50 -0.5 0.5
create_box 1 box
create_atoms 1 single 1.0 0.7 0.0 units box
set type 1 diameter 1.0
set type 1 mass 1.0
pair_style meso/visco-elastic
pair_coeff 1 1 2000 1.0 0 0
{wall}
fix fall all gravity 1.0 vector 0 -1 0
fix move all nve
fix flat all enforce2d
timestep 0.001
run 3000
velocity all set {speed} 0 0
"""


def heap(ratio=None, wall_mu=None, steps=40000):
    """The column-collapse scene (examples/demo), 10 x 20 grains, on an IP1 ground at
    SPACING = ratio * De (De = 0.5), or on a Coulomb wall."""
    lmp = open_lammps()
    if wall_mu is None:
        spacing = ratio * 0.5
        meso_luciani.run_scene(lmp, "column-collapse", columns=10, rows=20, width=100,
                               ground_spacing=spacing, ground_K=2000 * spacing / 0.5,
                               ground_De=0.5, steps=steps, image="no")
    else:
        lmp.commands_string(SPHERE_HEAP.format(wall=wall(wall_mu), steps=steps))
    x = atoms(lmp, "x")
    lmp.close()
    return pile_slope(x[:, 0], x[:, 1])


# The column collapse on LAMMPS's frictional wall (same grains, as spheres of diameter 1).
SPHERE_HEAP = """
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary f f p
comm_modify vel yes
region box block 0 100 0 22 -0.5 0.5
create_box 1 box
lattice sq 1.0
region column block 45 54.5 1 20.5 -0.1 0.1 units box
create_atoms 1 region column
set type 1 diameter 1.0
set type 1 mass 1.0
pair_style meso/visco-elastic
pair_coeff 1 1 2000 1.0 0 0
displace_atoms all random 0.05 0.05 0 4242 units box
{wall}
fix fall all gravity 1.0 vector 0 -1 0
fix ambient all viscous 0.5
fix sides all wall/reflect xlo EDGE xhi EDGE
fix move all nve
fix flat all enforce2d
neigh_modify delay 0 every 1 check yes
timestep 0.002
run {steps}
"""


def wall(mu):
    return f"fix floor all wall/gran hooke/history 2000 NULL 50 NULL {mu} 1 yplane 0.0 NULL"


def main():
    ratios = [0.013, 0.27, 0.53, 0.8, 1.07, 1.2]
    print("Sliding grain, launched at speed 1 (g = 1), ground De = 0.75:\n")
    print("| SPACING/De | distance to stop | time to stop |")
    print("|---|---|---|")
    slides = {}
    for r in ratios:
        d, t = slide(ratio=r)
        slides[r] = d
        print(f"| {r:.3g} | {d:.2f} | {'> ' if t >= 40 else ''}{t:.1f} |")

    print("\nCollapsed 10 x 20 column, IP1 ground with De = 0.5:\n")
    print("| SPACING/De | heap slope | height | base half-width |")
    print("|---|---|---|---|")
    for r in (0.02, 0.5, 1.0, 1.6):
        s, h, w = heap(ratio=r)
        print(f"| {r:.3g} | {s:.3f} | {h:.1f} | {w:.1f} |")

    reference = 0.53
    mu = 1.0 / (2 * 1.0 * slides[reference])
    print(f"\nfix wall/gran hooke/history (kn 2000, gamma_n 50, fix nve: no rolling) with "
          f"mu = v^2/(2 g d) = {mu:.3f}, matched to the meso/ground stopping distance at "
          f"SPACING/De = {reference}:\n")
    d_wall, t_wall = slide(wall_mu=mu)
    s_wall, h_wall, w_wall = heap(wall_mu=mu)
    s_ours, h_ours, w_ours = heap(ratio=1.0)
    print("| floor | stopping distance | heap slope | heap height |")
    print("|---|---|---|---|")
    print(f"| fix meso/ground (slide: SPACING/De = {reference}; heap: SPACING/De = 1) | "
          f"{slides[reference]:.2f} | {s_ours:.3f} | {h_ours:.1f} |")
    print(f"| fix wall/gran hooke/history, mu = {mu:.3f} | {d_wall:.2f} | {s_wall:.3f} | "
          f"{h_wall:.1f} |")


if __name__ == "__main__":
    main()
