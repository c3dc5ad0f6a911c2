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


import numpy as np


from meso_luciani import repose
from meso_luciani.granular import contact_force_statistics
from meso_luciani.docs import section
from meso_luciani.studies import scene_folder
from meso_luciani.studies.runner import Study

HERE = scene_folder("repose")

PILES = {"dispersity 0.2 (the study's base)": {"dim": 2, "dispersity": 0.2, "seed": 4767},
         "monodisperse": {"dim": 2, "dispersity": 0.0, "seed": 4767}}


def draw(rows):
    """Each pile's contact forces as segments, and their distributions."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    fig, axes = plt.subplots(len(rows) + 1, 1, figsize=(12, 2.4 * len(rows) + 3))
    for ax, (title, pile, _) in zip(axes, rows):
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


def gallery_lines(rows, elapsed):
    table = ["| pile | contacts | width std(f/<f>) | tail decay (1: exponential) | tail r^2 |",
             "|---|---|---|---|---|"]
    table += [f"| {title} | {s['contacts']} | {s['width']:.2f} | {s['tail_decay']:.2f} | "
              f"{s['tail_r2']:.3f} |" for title, _, s in rows]
    return section("repose-force-chains", "python/meso_luciani/studies/force_chains.py", [
        "### Inside the piles at rest: force chains", "",
        "The study's 2d base pile and its monodisperse variant (first seed), at rest; every "
        "grain-grain contact force from LAMMPS's `compute pair/local` (the pair style's "
        "`single()`), drawn as segments between the centres.", "",
        "![force chains](../examples/repose/force_chains.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies force-chains` "
        f"({elapsed:.0f} s).", "", *table, "",
        *[f"* {title}: the forces above the mean fall off as exp(-{s['tail_decay']:.2f} f/<f>) "
          f"(r^2 {s['tail_r2']:.3f}); " +
          ("an exponential tail, the signature of force chains: the load goes down through "
           "chains of strong contacts that arch over weakly loaded grains, the paper's "
           "heterogeneous inner constraints." if abs(s["tail_decay"] - 1.0) < 0.3 else
           "not the exponential tail of force chains.") for title, _, s in rows], ""])


def pile_with_contacts(params):
    """A pile at rest with its contacts (a job for the process pool: the LAMMPS Python module
    holds one LAMMPS a process)."""
    return repose.run_pile(params, contacts=True)


class ForceChains(Study):
    """Its rows are (title, pile, contact-force statistics) of each pile; it keeps no CSV, so
    its section comes from its runs (about 20 s)."""
    name, processes = "repose-force-chains", True

    def jobs(self, args, done):
        return list(PILES.values())

    def run(self, params):
        return pile_with_contacts(params)

    def rows(self, results, done, args):
        return [(title, pile, contact_force_statistics(pile["contacts"]["force"]))
                for title, pile in zip(PILES, results)]

    def read(self):
        raise SystemExit("force-chains keeps no CSV: its section comes from its runs")

    def write(self, rows):
        pass

    def draw(self, rows):
        draw(rows)

    def section(self, rows, elapsed):
        return gallery_lines(rows, elapsed)

    def gallery_section(self):
        return self.rerun_section()


STUDY = ForceChains()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
