# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/melting: its gallery section, run in full."""

import pathlib

import numpy as np

from ..granular import heap_shape
from ..readers import read_dump
from .common import publish, run_example, trend


def gallery_section(tmp, figures):
    """examples/melting in full: the order parameters through the four phases."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    work = pathlib.Path(tmp) / "melting"
    _, dt = run_example("melting", work)
    order = np.loadtxt(work / "melting.order")
    frames = read_dump(work / "melting.dump")
    times = np.array(sorted(step * dt for step in frames))
    aspect = np.array([heap_shape(frames[s]["x"], frames[s]["y"])["aspect"]
                       for s in sorted(frames)])
    phase = 15.0
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
    axes[0].plot(order[:, 1], order[:, 2], label="bonded fraction")
    axes[0].plot(times, aspect, "o-", label="heap aspect ratio")
    axes[1].plot(order[:, 1], order[:, 3], label="elastic contacts per particle")
    axes[1].plot(order[:, 1], order[:, 4], label="viscous links per particle")
    for ax in axes:
        for k, label in enumerate(("solid", "melt", "fluid", "paste")):
            ax.axvline(k * phase, color="gray", lw=0.6)
            ax.text(k * phase + 1, ax.get_ylim()[1] * 0.92, label, fontsize=8)
        ax.set_xlabel("time")
        ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    publish("melting", "melting-order.png", fig=fig)
    publish("melting", "melting.png", work / "melting.png")

    def aspect_at(t):
        return aspect[np.argmin(np.abs(times - t))]

    def last_in(column, t):
        return order[order[:, 1] <= t + 1e-9][-1, column]

    widths = np.array([heap_shape(frames[s]["x"], frames[s]["y"])["width"] for s in sorted(frames)])
    rates = [np.polyfit(times[(times > a + 1e-9) & (times <= a + phase + 1e-9)],
                        widths[(times > a + 1e-9) & (times <= a + phase + 1e-9)], 1)[0]
             for a in (2 * phase, 3 * phase)]
    ends = np.array([aspect_at(k * phase) for k in range(5)])

    return ["## melting", "",
            "Paper: the programme's \"matter state changes\" (solid, granular collapse, fluid, "
            "paste) in one continuous run.  A bonded block (20 x 14 rows, half of its particles "
            "smaller) stands on the ground; then its links fade (`fix adapt` on the bond K, with "
            "`break 1.15`), then the pair K falls from granular (2000) to fluid (20), then the "
            "viscous reach grows from Rs = 1 to 2.5 (IP5).  Coloured by elastic contacts.", "",
            "![melting](../examples/melting/melting.png)", "",
            "![order parameters](../examples/melting/melting-order.png)", "",
            "`build/lmp-meso -in examples/melting/in.melting` (short mode: `-var short 1`)", "",
            "| end of phase | bonded fraction | heap aspect ratio | elastic contacts | viscous links |",
            "|---|---|---|---|---|"] + [
            f"| {label} (t = {k * phase:.0f}) | {last_in(2, k * phase):.2f} | "
            f"{aspect_at(k * phase):.3f} | {last_in(3, k * phase):.2f} | {last_in(4, k * phase):.2f} |"
            for k, label in ((1, "solid"), (2, "melt"), (3, "fluid"), (4, "paste"))] + [
            "", f"Aspect ratio falling phase by phase: {trend(ends, False)}.  Viscous links per "
                f"particle, end of fluid to end of paste: {last_in(4, 3 * phase):.2f} to "
                f"{last_in(4, 4 * phase):.2f}.  Spreading (growth of the base width per unit "
                f"time): {rates[0]:.3f} in the fluid phase, {rates[1]:.3f} in the paste phase" +
                (" (the paste spreads slower)." if rates[1] < rates[0] else "."), ""]
