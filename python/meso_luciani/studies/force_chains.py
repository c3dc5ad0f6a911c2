# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Inner structure of piles at rest: force chains and the distribution of contact forces.

Pours the repose study's 2d base pile (size dispersity 0.2) and its monodisperse variant with
the study's first seed, lets them come to rest (meso_luciani.repose), takes every grain-grain
contact force from LAMMPS (compute pair/local through the pair style's single()), draws the
piles with each contact as a segment whose width and colour grow with its force, and measures
the distribution of f/<f> (meso_luciani.granular.contact_force_statistics: an exponential tail,
decay 1, is the signature of force chains).  About 20 s.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies force-chains

Writes examples/repose/force_chains.png and the repose-force-chains section of doc/gallery.md.
"""

import argparse
import pathlib
import sys
import time

import numpy as np


from meso_luciani import repose
from meso_luciani.granular import contact_force_statistics
from meso_luciani.docs import publish, section
from meso_luciani.studies import gallery_page, scene_folder

HERE = scene_folder("repose")

PILES = {"dispersity 0.2 (the study's base)": {"dim": 2, "dispersity": 0.2, "seed": 4767},
         "monodisperse": {"dim": 2, "dispersity": 0.0, "seed": 4767}}


def gallery_section():
    """The study's section of doc/gallery.md: the piles run again (about 20 s), in a process of
    its own (the LAMMPS Python module holds one LAMMPS a process)."""
    import os
    import subprocess
    import sys
    result = subprocess.run([sys.executable, "-m", "meso_luciani.studies", "force-chains",
                             "--gallery", ""], capture_output=True, text=True, check=True,
                            env=dict(os.environ, PYTHONPATH=os.pathsep.join(
                                [str(pathlib.Path(__file__).resolve().parents[2]),
                                 os.environ.get("PYTHONPATH", "")])))
    text = result.stdout
    start = text.index("<!-- repose-force-chains:")
    end = text.index("<!-- /repose-force-chains -->") + len("<!-- /repose-force-chains -->")
    return text[start:end].splitlines()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gallery", default=str(gallery_page()))
    args = parser.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    start = time.time()
    fig, axes = plt.subplots(len(PILES) + 1, 1, figsize=(12, 2.4 * len(PILES) + 3))
    rows = []
    for ax, (title, params) in zip(axes, PILES.items()):
        pile = repose.run_pile(params, contacts=True)
        x, radius, contacts = pile["x"], pile["radius"], pile["contacts"]
        index = {int(i): k for k, i in enumerate(pile["ids"])}
        ends = np.array([[x[index[a]][:2], x[index[b]][:2]] for a, b in contacts["ids"]])
        f = contacts["force"] / contacts["force"].mean()
        for (cx, cy), r in zip(x[:, :2], radius):
            ax.add_patch(plt.Circle((cx, cy), r, fc="0.93", ec="0.75", lw=0.3))
        order = np.argsort(f)
        lines = LineCollection(ends[order], linewidths=0.4 + 1.2 * f[order],
                               colors=plt.cm.inferno_r(np.clip(f[order] / 3.0, 0, 1)))
        ax.add_collection(lines)
        ax.set_xlim(-40, 40)
        ax.set_ylim(-0.5, 11)
        ax.set_aspect("equal")
        ax.set_yticks([])
        ax.set_title(f"{title}: at rest {pile['at_rest']}, angle {pile['angle']:.1f} deg; "
                     "segments = contact forces (width and colour ~ f/<f>)", fontsize=8)
        stats = contact_force_statistics(contacts["force"])
        rows.append((title, pile, stats))
        xs = np.sort(f)
        axes[-1].semilogy(xs, 1.0 - np.arange(len(xs)) / len(xs), label=title)
    xs = np.linspace(0, 6, 50)
    axes[-1].semilogy(xs, np.exp(-xs), "k--", lw=1, label="exp(-f/<f>)")
    axes[-1].set_xlabel("f / <f>")
    axes[-1].set_ylabel("P(force > f)")
    axes[-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "force_chains.png", dpi=90)
    plt.close(fig)
    table = ["| pile | contacts | width std(f/<f>) | tail decay (1: exponential) | tail r^2 |",
             "|---|---|---|---|---|"]
    table += [f"| {title} | {s['contacts']} | {s['width']:.2f} | {s['tail_decay']:.2f} | "
              f"{s['tail_r2']:.3f} |" for title, _, s in rows]
    lines = section("repose-force-chains", "python/meso_luciani/studies/force_chains.py", [
        "### Inside the piles at rest: force chains", "",
        "The study's 2d base pile and its monodisperse variant (first seed), at rest; every "
        "grain-grain contact force from LAMMPS's `compute pair/local` (the pair style's "
        "`single()`), drawn as segments between the centres.", "",
        "![force chains](../examples/repose/force_chains.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies force-chains` "
        f"({time.time() - start:.0f} s).", "", *table, "",
        *[f"* {title}: the forces above the mean fall off as exp(-{s['tail_decay']:.2f} f/<f>) "
          f"(r^2 {s['tail_r2']:.3f}); " +
          ("an exponential tail, the signature of force chains: the load goes down through "
           "chains of strong contacts that arch over weakly loaded grains, the paper's "
           "heterogeneous inner constraints." if abs(s["tail_decay"] - 1.0) < 0.3 else
           "not the exponential tail of force chains.") for title, _, s in rows], ""])
    publish(lines, args.gallery, "repose-force-chains")


if __name__ == "__main__":
    main()
