# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/solid-impact: its gallery section, run in full."""

import pathlib

import numpy as np

from ..clusters import fragments
from ..readers import read_dump, read_local_frames
from .common import publish, run_example


def gallery_section(tmp, figures):
    """examples/solid-impact in full: the picture, the fall and bounce of both blocks, the
    bonds broken, and the fragment sizes of the brittle block."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    work = pathlib.Path(tmp) / "solid-impact"
    run_example("solid-impact", work)
    frames = read_dump(work / "solid-impact.dump")
    bonds = read_local_frames(work / "solid-impact.bonds")
    last_step = max(frames)
    last, links = frames[last_step], bonds[last_step]
    sizes = {}
    for kind in (1, 2):
        ids = last["id"][last["type"] == kind]
        sizes[kind] = fragments(ids, links[np.isin(links[:, 0], ids)])[1]
    _, time, left, broken, elastic_y, brittle_y = np.loadtxt(work / "solid-impact.thermo").T
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    axes[0].plot(time, elastic_y, label="elastic block")
    axes[0].plot(time, brittle_y, label="brittle block")
    axes[0].set_xlabel("time")
    axes[0].set_ylabel("centre of mass height")
    axes[0].legend(fontsize=8)
    axes[1].plot(time, broken)
    axes[1].set_xlabel("time")
    axes[1].set_ylabel("bonds broken (f_MESO_BOND_STATE)")
    axes[2].bar(np.arange(len(sizes[2])), sizes[2])
    axes[2].set_yscale("log")
    axes[2].set_xlabel("brittle fragments, largest first")
    axes[2].set_ylabel("particles")
    fig.tight_layout()
    publish("solid-impact", "solid-impact-order.png", fig=fig)
    publish("solid-impact", "solid-impact.png", work / "solid-impact.png")
    lowest = int(np.argmin(elastic_y))
    small = sizes[2][sizes[2] < 10]
    return ["## solid-impact", "",
            "Paper: section 4.1 (solids from permanent visco-elastic links) and its predecessors' "
            "fractures.  Two bonded blocks (triangular lattices, 16 x 10 rows, a "
            "`bond_style meso/visco-elastic` link to each nearest neighbour) fall at speed 8 on "
            "a rough `fix meso/ground`.  Left (blue): links that hold; right (orange): the same "
            "links with `break 1.15`.", "",
            "![solid-impact](../examples/solid-impact/solid-impact.png)", "",
            "![heights, broken bonds, fragment sizes](../examples/solid-impact/solid-impact-order.png)", "",
            "`build/lmp-meso -in examples/solid-impact/in.solid-impact` (short mode: `-var short 1`)",
            "",
            f"The elastic block stays in {len(sizes[1])} piece and bounces: its centre of mass "
            f"falls to {elastic_y[lowest]:.1f} and rises again to "
            f"{elastic_y[lowest:].max():.1f}.  The brittle block breaks {broken[-1]:.0f} of its "
            f"{(left[0] + broken[0]) / 2:.0f} links (the blocks are alike and had "
            f"{left[0] + broken[0]:.0f} in all) and ends in {len(sizes[2])} fragments (`fragments`, from the bonds left): the "
            f"largest {', '.join(str(v) for v in sizes[2][:4])} particles, {len(small)} smaller "
            f"than 10 of which {int((sizes[2] == 1).sum())} single particles.", ""]
