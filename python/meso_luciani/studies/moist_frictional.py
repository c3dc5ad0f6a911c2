# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The moist-frictional study: do Luciani's viscous links make a frictional pile stand steeper?

2d piles of examples/repose/in.repose (300 grains, diameters 1 +- 0.2, poured with fix pour on
a floor of frozen grains), run until at rest by meso_luciani.repose.run_pile:
- dry frictional grains: LAMMPS's gran/hooke/history, friction 0.5 (style gran);
- moist frictional grains: the same with pair_style hybrid/overlay adding this package's
  viscous link beyond contact, Z from R_i + R_j to Rs (R_i + R_j), Rs = 1.1, 1.2, 1.3 (style
  overlay, examples/moist-frictional);
- beside them the model without friction (style meso) at Rs = 1 and 1.2, on its own ground.
Each point over 5 seeds, a 95% Student-t interval; moist minus dry with Welch's interval.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies moist-frictional            # ~3 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies moist-frictional --from-csv

Writes examples/moist-frictional/{moist-frictional.csv,moist-frictional.png} and the
moist-frictional section of doc/gallery.md.
"""


import numpy as np

from meso_luciani import repose
from meso_luciani.studies.repose import BASE, SEEDS
from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.studies import scene_folder
from meso_luciani.studies.runner import CsvStudy
from meso_luciani.uncertainty import confidence_interval, difference_interval

HERE = scene_folder("moist-frictional")
CSV = HERE / "moist-frictional.csv"
POINTS = (("gran", 1.0), ("overlay", 1.1), ("overlay", 1.2), ("overlay", 1.3), ("meso", 1.0),
          ("meso", 1.2))
COLUMNS = ["style", "Rs", "seed", "angle", "at_rest", "wall_s"]
LABELS = {"gran": "gran/hooke/history, friction 0.5 (dry)",
          "overlay": "the same + viscous links (hybrid/overlay)",
          "meso": "meso/visco-elastic, no friction"}


def one_run(job):
    style, Rs, seed = job
    result = repose.run_pile(dict(BASE[2], style=style, Rs=Rs, seed=seed))
    return {"style": style, "Rs": Rs, "seed": seed, "angle": result["angle"],
            "at_rest": int(result["at_rest"]), "wall_s": result["wall_s"]}


def angles(rows, style, Rs):
    return np.array([r["angle"] for r in rows if r["style"] == style and r["Rs"] == Rs])


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for styles, colour in ((("gran", "overlay"), "tab:blue"), (("meso",), "tab:red")):
        pts = [(Rs, confidence_interval(angles(rows, st, Rs))) for st, Rs in POINTS
               if st in styles and len(angles(rows, st, Rs))]
        ax.errorbar([p[0] for p in pts], [p[1][0] for p in pts],
                    yerr=[np.nan_to_num(p[1][1]) for p in pts], fmt="o-", capsize=3,
                    color=colour, label="friction 0.5 (gran/hooke/history; Rs > 1: + links)"
                    if "gran" in styles else LABELS["meso"])
    ax.set_xlabel("Rs = Dv / De (viscous links out to Rs (R_i + R_j); 1: none)")
    ax.set_ylabel("angle of repose (degrees), mean +- 95%")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "moist-frictional.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    table = ["| grains | Rs | angle (deg, mean +- 95%) | at rest | s per pile |",
             "|---|---|---|---|---|"]
    for style, Rs in POINTS:
        a = angles(rows, style, Rs)
        if not len(a):
            continue
        mean, half = confidence_interval(a)
        members = [r for r in rows if r["style"] == style and r["Rs"] == Rs]
        table.append(f"| {LABELS[style]} | {Rs:g} | {mean:.1f} +- {half:.1f} | "
                     f"{sum(int(r['at_rest']) for r in members)}/{len(members)} | "
                     f"{np.mean([r['wall_s'] for r in members]):.1f} |")
    dry = angles(rows, "gran", 1.0)
    moist = [(Rs, difference_interval(angles(rows, "overlay", Rs), dry)) for _, Rs in POINTS[1:4]]
    steeper = [Rs for Rs, (d, h) in moist if d - h > 0]
    meso = difference_interval(angles(rows, "meso", 1.2), angles(rows, "meso", 1.0))
    cost = (np.mean([r["wall_s"] for r in rows if r["style"] == "overlay"]) /
            np.mean([r["wall_s"] for r in rows if r["style"] == "gran"]))
    findings = [
        "* Moist minus dry frictional pile (Welch 95%): " +
        ", ".join(f"{d:+.1f} +- {h:.1f} deg at Rs {Rs:g}" for Rs, (d, h) in moist) + ".  " +
        (f"Steeper beyond the seeds' interval at Rs {', '.join(f'{r:g}' for r in steeper)}."
         if steeper else "No Rs swept makes the pile steeper beyond the seeds' interval."),
        f"* Without friction the same links change the angle by {meso[0]:+.1f} +- {meso[1]:.1f} "
        "deg (meso/visco-elastic, Rs 1.2 against 1).",
        "* Real moist sand stands steeper than dry because its liquid bridges hold grains "
        "together at rest (a cohesion).  These links are viscous: they dissipate while grains "
        "move apart or together, so a pour comes to rest sooner and steeper, but they hold "
        "nothing once it is at rest.  A cohesive spring beyond contact (an `elastic` piece "
        "from R_i + R_j outwards) would be the static analogue; it was not measured here.",
        f"* Cost: a moist pile's run took {cost:.2f} times a dry one's (the piles' own wall "
        "time, pour and settling together, until at rest: not a throughput comparison)."]
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("moist-frictional", "python/meso_luciani/studies/moist_frictional.py", [
        "## moist-frictional: frictional grains with Luciani's viscous links", "",
        "`examples/moist-frictional`: the 2d pour of `examples/repose` (300 grains, diameters "
        "1 +- 0.2, K = 3000, damping ratio 0.3, on frozen floor grains) in LAMMPS's "
        "`gran/hooke/history` with friction 0.5, and the same with `pair_style hybrid/overlay` "
        "adding this package's viscous link beyond contact (`meso/visco-elastic size radius`, "
        "`viscous Z 1.0 Rs`, Z the grains' own normal damping): frictional grains with "
        "Luciani's thresholds.  Beside them, the model without friction.  Each point: 5 seeds, "
        "mean with its 95% Student-t interval; piles run until at rest "
        "(`meso_luciani.repose`).", "",
        "![moist-frictional](../examples/moist-frictional/moist-frictional.png)", "",
        rerun_line("moist-frictional", took, CSV), "",
        *table, "", *findings, ""])


class MoistFrictional(CsvStudy):
    name, missing, processes = "moist-frictional", True, True
    csv, columns, text = CSV, COLUMNS, ("style",)
    keys, seed_values = ("style", "Rs"), SEEDS
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return POINTS

    def run(self, job):
        return one_run(job)

    def report(self, done, total, job, row):
        print(f"{done}/{total} {row['style']} Rs {row['Rs']:g} seed {row['seed']}: "
              f"{row['angle']:.2f} deg, at rest {row['at_rest']}", flush=True)


STUDY = MoistFrictional()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
