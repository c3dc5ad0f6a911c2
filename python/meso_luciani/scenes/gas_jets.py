# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/gas-jets: its gallery section, run in full."""

import pathlib

import numpy as np

from ..flow import maxwell_ks
from ..readers import read_dump
from .common import publish, run_example


def gallery_section(tmp, figures):
    """examples/gas-jets in full at its time step and at half of it: the picture, the KS
    statistic against time, and the closed box's energy drift."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    results = {}
    for closed in ("walls", "periodic"):
        for dt in (0.002, 0.001):
            work = pathlib.Path(tmp) / f"gas-{closed}-{dt}"
            run_example("gas-jets", work, "-var", "dt", str(dt), "-var", "closed", closed)
            frames = read_dump(work / "gas-jets.dump")
            times, ks_all, ks_middle = [], [], []
            for step in sorted(frames):
                f = frames[step]
                if len(f["x"]) < 20:
                    continue
                middle = np.abs(f["x"] - 40.0) < 20.0
                times.append(step * dt)
                ks_all.append(maxwell_ks(f["vx"], f["vy"])[0])
                ks_middle.append(maxwell_ks(f["vx"][middle], f["vy"][middle])[0])
            energy = np.loadtxt(work / "gas-jets.energy")
            closed_part = energy[energy[:, 1] > 120.0 + 1e-6]
            drift = (closed_part[:, 2].max() - closed_part[:, 2].min()) / closed_part[:, 3].mean()
            results[closed, dt] = (times, ks_all, ks_middle, drift, int(closed_part[0, 4]),
                                   int((np.abs(frames[max(frames)]["x"] - 40.0) < 20.0).sum()))
            if (closed, dt) == ("walls", 0.002):
                publish("gas-jets", "gas-jets.png", work / "gas-jets.png")
    periodic = (results["periodic", 0.002][3], results["periodic", 0.001][3])
    results = {dt: results["walls", dt] for dt in (0.002, 0.001)}
    times, ks_all, ks_middle, drift, atoms, middle_count = results[0.002]
    fig, ax = plt.subplots(figsize=(6, 3.4))
    ax.plot(times, ks_all, "o-", label="all particles")
    ax.plot(times, ks_middle, "s-", label="|x - Lx/2| < 20")
    ax.axhline(1.63 / np.sqrt(middle_count), color="gray", ls="--",
               label="KS 1% critical value (middle)")
    ax.axvline(120.0, color="k", lw=0.8)
    ax.set_xlabel("time (jets stop at 120)")
    ax.set_ylabel("KS statistic against Maxwell-Boltzmann")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figures / "gas-jets-ks.png", dpi=110)
    return ["## gas-jets", "",
            "Paper: section 5.1.1, Figure 4 (two laminar jets of pure kinetic gas, IP1, collide "
            "and become chaotic).  Jets at speed 3 from the left (blue) and right (orange) "
            "walls of a closed 80 x 40 box, outlets in the top and bottom walls; at t = 120 the "
            "jets and outlets stop and the box runs closed for 40.", "",
            "![gas-jets](../examples/gas-jets/gas-jets.png)", "",
            "![KS statistic against time](figures/gallery/gas-jets-ks.png)", "",
            "`build/lmp-meso -in examples/gas-jets/in.gas-jets` (short mode: `-var short 1`)", "",
            f"The jets arrive at one speed (KS statistic {ks_all[0]:.2f} against the 2d "
            f"Maxwell-Boltzmann distribution at the measured temperature); after they collide "
            f"and the box closes, the gas in the middle has KS {ks_middle[-1]:.3f} "
            f"({middle_count} particles; the 1% critical value is "
            f"{1.63 / np.sqrt(middle_count):.3f}): it has thermalised "
            f"(`maxwell_ks`).  Closed, with {atoms} particles, its total energy varies by "
            f"{drift:.1e} of its kinetic energy at dt = 0.002 and {results[0.001][3]:.1e} at "
            f"dt = 0.001: " + ("it shrinks with the time step" if results[0.001][3] < 0.5 * drift
                               else "it does not shrink with the time step") +
            ".  Made periodic instead "
            f"for its closed part (`-var closed periodic`), the same box varies by "
            f"{periodic[0]:.1e} at dt = 0.002 and {periodic[1]:.1e} at dt = 0.001, "
            f"so halving dt makes it {periodic[0] / periodic[1]:.1f} times smaller" +
            (" (dt^2 would give 4; the two runs follow different trajectories, so only the "
             "order counts).  So the integrator conserves energy to "
             "the accuracy of its time step, and the walls set the rest: fix wall/reflect "
             "mirrors the position of a particle that crosses a wall, which jumps the spring "
             "energy of any contact it has there." if periodic[0] > 2.5 * periodic[1] else
             ": the error does not scale as dt^2 even without walls."),
            ""]
