# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/jet-into-medium: its gallery section, run in full."""

import pathlib

import numpy as np

from ..flow import jet_front, rotational_area, velocity_field, vorticity
from ..readers import read_dump
from ..studies import flow_numbers
from .common import flow_panel, publish, run_example


def gallery_section(tmp, figures):
    """examples/jet-into-medium with its jet and without (the control): the picture, the
    vorticity and streamlines, and how the turning region and the jet front grow."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    Lx, Ly, inlet, U, cell = 160.0, 80.0, 12.0, 3.0, 4.0
    fields = {}
    for key, extra in (("jet", ()), ("control", ("-var", "U", "0", "-var", "image", "no"))):
        work = pathlib.Path(tmp) / f"jim-{key}"
        _, dt = run_example("jet-into-medium", work, *extra)
        frames = read_dump(work / "jet-into-medium.dump")
        fields[key] = {}
        for step, f in sorted(frames.items()):
            u, v, _ = velocity_field(f["x"], f["y"] + 0.5, f["vx"], f["vy"], Lx, Ly, cell)
            x = (np.arange(u.shape[1]) + 0.5) * Lx / u.shape[1]
            inside = (x > inlet) & (x < Lx - inlet)
            ny = u.shape[0]
            fields[key][step * dt] = (vorticity(u, v, Lx, Ly)[1:-1][:, inside],
                                      u[ny // 2 - 1:ny // 2 + 1].mean(axis=0))
        if key == "jet":
            last = frames[max(frames)]
            publish("jet-into-medium", "jet-into-medium.png", work / "jet-into-medium.png")
    noise = np.sqrt(np.mean([(w ** 2).mean() for w, _ in fields["control"].values()]))
    times = np.array(sorted(fields["jet"]))
    area = np.array([rotational_area(fields["jet"][t][0], noise, cell * cell) for t in times])
    control_area = np.array([rotational_area(fields["control"][t][0], noise, cell * cell)
                             for t in times])
    front = np.array([jet_front(fields["jet"][t][1], Lx, inlet, U / 3) for t in times])
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4), gridspec_kw={"width_ratios": [1, 1.4]})
    axes[0].plot(times, area, "o-", label="with the jet")
    axes[0].plot(times, control_area, "s-", label="control (no jet)")
    axes[0].set_xlabel("time")
    axes[0].set_ylabel("area with |vorticity| > 3 x control rms")
    axes[0].legend(fontsize=8)
    flow_panel(axes[1], last, Lx, Ly, cell, f"t = {times[-1]:.0f}: vorticity (colour) and "
               "streamlines of the 4 x 4 cell velocity")
    fig.tight_layout()
    fig.savefig(figures / "jet-into-medium-flow.png", dpi=100)
    growing = area[-1] > 3 * area[1] and np.all(np.diff(area[1:]) > -0.25 * area[1:-1])
    _, (_, _, jet_re, jet_ma, _) = flow_numbers.of_scene("jet-into-medium")
    return ["## jet-into-medium", "",
            "Paper: section 5.1.4, Figure 7 bottom (\"turbulences and their propagation in an "
            "interacting jet-medium object\", IP4).  A jet 12 wide at U = 3 enters a resting, "
            "warm IP4 medium (K 5, De 1.2 > Dv 0.8, Z 0.05; temperature 0.1, settled for 20 "
            "time units under a thermostat before the jet starts) in a 160 x 80 channel; "
            "coloured by vx.", "",
            "![jet-into-medium](../examples/jet-into-medium/jet-into-medium.png)", "",
            "![turning area against time; vorticity and streamlines](figures/gallery/jet-into-medium-flow.png)",
            "", "`build/lmp-meso -in examples/jet-into-medium/in.jet-into-medium` (the control: "
            "`-var U 0`; short mode: `-var short 1`)", "",
            "| time | " + " | ".join(f"{t:.0f}" for t in times) + " |",
            "|---" * (len(times) + 1) + "|",
            "| area turning (|omega| > 3 x control rms) | " +
            " | ".join(f"{a:.0f}" for a in area) + " |",
            "| the same in the control | " + " | ".join(f"{a:.0f}" for a in control_area) + " |",
            "| jet front (centreline vx > U/3), beyond the inlet | " +
            " | ".join(f"{x:.0f}" for x in front) + " |", "",
            ("The region where the medium turns grows steadily as the jet goes in "
             if growing else "The turning region does not grow steadily ") +
            f"({area[1]:.0f} at t = {times[1]:.0f}, {area[-1]:.0f} at t = {times[-1]:.0f}, "
            f"against at most {control_area.max():.0f} in the control): eddies form beside the "
            f"jet, and the return flow makes a counter-rotating pair at its sides.  The jet "
            f"itself penetrates slowly: its front (where the centreline speed falls below U/3) "
            f"is {front[-1]:.0f} beyond the inlet at t = {times[-1]:.0f}, an average "
            f"{front[-1] / times[-1]:.2f} per unit time, a tenth of U.  It pushes the medium "
            f"ahead of it, which must flow aside.  A cold medium (temperature 0.01) is a "
            f"compressed crystal at this density and stops the jet within about 15 units.  "
            f"As shipped the jet is supersonic (Ma {jet_ma:.1f}, Re {jet_re:.0f}: the "
            "flow-numbers section); the jet-into-medium-spreading section measures a Ma 0.5 jet "
            "against the plane-jet similarity laws.", ""]
