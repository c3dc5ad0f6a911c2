#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The force law of pair_style meso/visco-elastic for the paper's profiles IP1-IP5 and the
linearised Lennard-Jones example, computed by the pair style itself inside LAMMPS:
  - solid: the conservative force, from pair_write (that is, from single());
  - dashed: the whole force on a pair approaching at Ddot = -1, from a 'run 0' on many pairs.

Run:  PYTHONPATH=python /usr/bin/python3 doc/figures/force_law.py [OUTPUT.png]
"""

import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from lammps import lammps

import meso_luciani

PROFILES = [
    ("IP1: K=10 De=1, Z=0", "10 1.0 0 0"),
    ("IP2: K=0, Z=4 Dv=1", "0 1.0 4 1.0"),
    ("IP3: K=10 Z=4, De=Dv=1", "10 1.0 4 1.0"),
    ("IP4: K=3 De=1.5 > Dv=0.8, Z=4", "3 1.5 4 0.8"),
    ("IP5: K=10 De=0.8 < Dv=1.6, Z=4", "10 0.8 4 1.6"),
    ("Linearised LJ (Fig. 1b)", "elastic 10 1.0 0 1.5 elastic -10 2.0 1.5 2.0"),
]
D = np.linspace(0.01, 2.2, 220)


def open_lammps():
    lmp = lammps(cmdargs=["-log", "none", "-screen", os.environ.get("MESO_LUCIANI_SCREEN", "none"), "-nocite"])
    return meso_luciani.load(lmp)


def conservative(coeff, table):
    lmp = open_lammps()
    lmp.commands_string(f"""
        units lj
        region box block 0 1 0 1 0 1
        create_box 1 box
        mass 1 1.0
        pair_style meso/visco-elastic
        pair_coeff 1 1 {coeff}
        pair_write 1 1 {len(D)} r {D[0]} {D[-1]} {table} LAW
        """)
    lmp.close()
    rows = [line.split() for line in open(table)]
    rows = np.array([[float(w) for w in r] for r in rows if len(r) == 4 and r[0].isdigit()])
    return rows[:, 1], -rows[:, 3]    # pair_write's force is -F in the law's sign


def approaching(coeff, rate=-1.0):
    """One pair per distance, far apart, atom 2 moving towards atom 1 at `rate`."""
    lmp = open_lammps()
    spacing = 10.0
    lmp.commands_string(f"""
        units lj
        atom_style atomic
        atom_modify map array
        boundary f f f
        comm_modify vel yes
        region box block -1 {spacing * len(D) + 1} -1 4 -1 1
        create_box 1 box
        mass 1 1.0
        pair_style meso/visco-elastic
        pair_coeff 1 1 {coeff}
        """)
    for k, d in enumerate(D):
        lmp.command(f"create_atoms 1 single {k * spacing} 0 0 units box")
        lmp.command(f"create_atoms 1 single {k * spacing} {d} 0 units box")
        lmp.command(f"set atom {2 * k + 2} vy {rate}")
    lmp.command("run 0")
    natoms = lmp.get_natoms()
    f = np.array(lmp.gather_atoms("f", 1, 3)[: 3 * natoms]).reshape(-1, 3)
    lmp.close()
    # force on atom 2 is +F n with n = (x1 - x2)/D = -y
    return -f[1::2, 1]


def main(output):
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharex=True)
    with tempfile.TemporaryDirectory() as workdir:
        for k, (ax, (title, coeff)) in enumerate(zip(axes.ravel(), PROFILES)):
            r, F = conservative(coeff, os.path.join(workdir, f"table{k}.txt"))
            ax.axhline(0, color="0.6", lw=0.8)
            ax.plot(r, F, "-", color="tab:blue", lw=2, label="elastic F(D) (pair_write)")
            ax.plot(D, approaching(coeff), "--", color="tab:red", lw=1.5,
                    label="F at Ddot = -1 (run 0)")
            ax.set_title(title, fontsize=10)
            ax.set_ylim(-16, 8)
            ax.grid(alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("D")
        for ax in axes[:, 0]:
            ax.set_ylabel("F  (< 0 repulsive)")
        axes[0, 0].legend(fontsize=8, loc="lower right")
    fig.suptitle("pair_style meso/visco-elastic: force against distance, from the pair style itself")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(output)), exist_ok=True)
    fig.savefig(output, dpi=90)
    print(f"wrote {output}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/doc/force_law.png")
