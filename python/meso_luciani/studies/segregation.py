# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The segregation study: does a large intruder rise in shaken grains (the paper's section 4.4)?

examples/segregation/in.segregation in 2d: an intruder of diameter 4 on the floor of a
container of frozen grains (floor and side walls) shaken up and down by fix move wiggle
(period 4, peak acceleration gamma g), under about 300 poured grains of diameters 0.8 - 1.2.
Two models on the same scene and seeds: pair_style meso/visco-elastic (no friction, by design)
and LAMMPS's gran/hooke/history with the same K and normal damping and friction 0.5.  Swept:
gamma = 1, 1.5, 2.25, 3 and 4; 3 seeds each; 150 cycles (600 time units) a run.  (At gamma 4.5 a grain
leaves the container now and then, through its walls or over them.)

Measured per run, from the intruder's height and the bed's top every quarter period: the rise,
the intruder's mean height over the last 20% of the shaking minus over its first 10%, in grain
diameters; and where it ends in the bed, that last height over the bed's top then (1: at the
surface).  Each point: the seeds' mean with a 95% Student-t interval; gran minus meso with
Welch's interval.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies segregation            # ~2 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies segregation --from-csv

Writes examples/segregation/{segregation.csv,segregation.png} and the segregation section of
doc/gallery.md.
"""

import tempfile
import time

import numpy as np

from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.scenes.common import run_example
from meso_luciani.studies import scene_folder
from meso_luciani.studies.runner import CsvStudy
from meso_luciani.uncertainty import confidence_interval, difference_interval

HERE = scene_folder("segregation")
CSV = HERE / "segregation.csv"
SEEDS = (4767, 5113, 6271)
GAMMAS = (1.0, 1.5, 2.25, 3.0, 4.0)
STYLES = {"meso": "meso/visco-elastic (no friction)",
          "gran": "gran/hooke/history, friction 0.5"}
COLUMNS = ["style", "gamma", "seed", "start", "rise", "depth", "wall_s"]


def one_run(job, command, env):
    style, gamma, seed = job
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        run_example("segregation", tmp, "-var", "style", style, "-var", "gamma", str(gamma),
                    "-var", "seed", str(seed), "-var", "image", "no", launcher=(command, env))
        record = np.loadtxt(f"{tmp}/segregation.height")
    # in.segregation starts the record with the shaking: its first row is the shaking's start
    t, y, top = record[:, 0], record[:, 1], record[:, 2]
    span = t[-1] - t[0]
    early = t < t[0] + 0.1 * span
    late = t >= t[0] + 0.8 * span
    return {"style": style, "gamma": gamma, "seed": seed, "start": float(y[early].mean()),
            "rise": float(y[late].mean() - y[early].mean()),
            "depth": float(y[late].mean() / top[late].mean()), "wall_s": time.time() - start}


def values(rows, style, gamma, key):
    return [r[key] for r in rows if r["style"] == style and r["gamma"] == gamma]


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    for style, colour in (("meso", "tab:red"), ("gran", "tab:blue")):
        for ax, key in ((left, "rise"), (right, "depth")):
            pts = [(g, confidence_interval(values(rows, style, g, key))) for g in GAMMAS]
            ax.errorbar([p[0] for p in pts], [p[1][0] for p in pts],
                        yerr=[np.nan_to_num(p[1][1]) for p in pts], fmt="o-", capsize=3,
                        color=colour, label=STYLES[style])
    left.set_ylabel("intruder's rise in 150 cycles (grain diameters)")
    right.set_ylabel("intruder's height / bed's top, at the end")
    for ax in (left, right):
        ax.set_xlabel("peak acceleration of the shaking / g")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "segregation.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    table = ["| model | gamma | rise (d, mean +- 95%) | height / bed top at the end | seeds |",
             "|---|---|---|---|---|"]
    for style in STYLES:
        for g in GAMMAS:
            rise, depth = (confidence_interval(values(rows, style, g, k)) for k in
                           ("rise", "depth"))
            table.append(f"| {STYLES[style]} | {g:g} | {rise[0]:.2f} +- {rise[1]:.2f} | "
                         f"{depth[0]:.2f} +- {depth[1]:.2f} | "
                         f"{len(values(rows, style, g, 'rise'))} |")
    apart = [(g, difference_interval(values(rows, "gran", g, "rise"),
                                     values(rows, "meso", g, "rise"))) for g in GAMMAS]
    meso_rises = [g for g in GAMMAS if
                  confidence_interval(values(rows, "meso", g, "rise"))[0] -
                  confidence_interval(values(rows, "meso", g, "rise"))[1] > 0]
    gran_rises = [g for g in GAMMAS if
                  confidence_interval(values(rows, "gran", g, "rise"))[0] -
                  confidence_interval(values(rows, "gran", g, "rise"))[1] > 0]
    gran_means = [confidence_interval(values(rows, "gran", g, "rise"))[0] for g in GAMMAS]
    peak = GAMMAS[int(np.argmax(gran_means))]
    findings = [
        "* The intruder rises beyond the seeds' interval: meso/visco-elastic at gamma " +
        (", ".join(f"{g:g}" for g in meso_rises) or "none") + "; gran/hooke/history at gamma "
        + (", ".join(f"{g:g}" for g in gran_rises) or "none") + ".",
        "* Frictional minus frictionless rise (Welch 95%): " +
        ", ".join(f"{d:+.2f} +- {h:.2f} d at gamma {g:g}" for g, (d, h) in apart) + ".",
        "* The literature's trend: in shaken beds of real grains a large intruder rises, "
        "carried by the convection rolls that the walls' friction drives, faster the harder "
        "the shaking above gamma of about 1 (Knight, Jaeger and Nagel, Phys. Rev. Lett. 70, "
        "3728, 1993).  Frictionless grains have no wall friction to drive those rolls; what "
        "rises here rises by the reorganisation of the grains under it alone.",
        "* Here the frictional rise over a fixed 150 cycles is " +
        ", ".join(f"{m:.2f}" for m in gran_means) + " d at gamma " +
        ", ".join(f"{g:g}" for g in GAMMAS) + ": " +
        (f"it grows from gamma {GAMMAS[0]:g} to its largest at gamma {peak:g} and falls beyond, "
         "where the literature's rate keeps growing (measured over many more cycles, in "
         "deeper 3d beds)." if GAMMAS[0] < peak < GAMMAS[-1] else
         "it grows with gamma, as the literature's." if peak == GAMMAS[-1] else
         "it falls with gamma, against the literature's rate (measured over many more "
         "cycles, in deeper 3d beds).")]
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("segregation", "python/meso_luciani/studies/segregation.py", [
        "## segregation: does a large intruder rise in shaken grains?", "",
        "Paper: section 4.4 (\"shaken grains segregate\").  `examples/segregation/"
        "in.segregation`: the Brazil-nut set-up in 2d, an intruder of diameter 4 on the floor "
        "of a container of frozen grains (floor and side walls) that `fix move wiggle` shakes "
        "with period 4 at a peak acceleration gamma g, under about 300 poured grains of "
        "diameters 0.8 - 1.2; 150 cycles a run.  The same scene in LAMMPS's "
        "`gran/hooke/history` (the same K and normal damping, friction 0.5).  Rise: the "
        "intruder's mean height over the last 20% of the shaking minus over its first 10%; "
        "its end height over the bed's top (1: at the surface).  Each point: 3 seeds, mean "
        "with its 95% Student-t interval.", "",
        "![segregation](../examples/segregation/segregation.png)", "",
        rerun_line("segregation", took, CSV), "",
        *table, "", *findings, ""])


class Segregation(CsvStudy):
    name, missing = "segregation", True
    csv, columns, text = CSV, COLUMNS, ("style",)
    keys, seed_values = ("style", "gamma"), SEEDS
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return [(style, g) for style in STYLES for g in GAMMAS]

    def run(self, job):
        return one_run(job, self.command, self.env)

    def report(self, done, total, job, row):
        print(f"{done}/{total} {row['style']} gamma {row['gamma']:g} seed {row['seed']}: "
              f"rise {row['rise']:.2f}, height / top {row['depth']:.2f}", flush=True)


STUDY = Segregation()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
