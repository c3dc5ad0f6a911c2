# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The silo-arches study: do arches form over a silo's orifice and stop the flow (the arches
of the paper's section 4.3)?

examples/silo-3d/in.silo-3d with a shallower bed (10 lattice layers, about 2250 grains) and
small orifices, D = 2, 2.5, 3 and 3.5 mean grain diameters d = 0.9.  Three models on the same
plate of frozen grains: pair_style meso/visco-elastic (no friction), gran/hooke with no
friction (the meso normal force alone) and gran/hooke/history with friction 0.5.  A run
drains for up to 150 time units, or until 40% of the grains are out.

The criterion: a run clogs when an arch (a dome of grains bearing on each other and on the
rim) spans the orifice and fewer than 3 grains pass it in the last 30 time units of the run
(a loose grain may still drop through a held arch), with less than 40% drained.  Measured per run: clogged or not, when the last grain passed, the
fraction drained, and the arch's grains (those over the orifice, their centres within its
radius plus half a grain and less than 1.5 d above the plate, at the end).  Per point, the
clogged fraction with its Wilson 95% interval (scipy.stats.binomtest).

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies silo-arches            # ~15 min
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies silo-arches --from-csv

Writes examples/silo-3d/{arches.csv,arches.png} and the silo-arches section of doc/gallery.md.
"""

import tempfile
import time

import numpy as np
from scipy import stats

from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.studies import silo_3d
from meso_luciani.studies.runner import CsvStudy

HERE = silo_3d.HERE
CSV = HERE / "arches.csv"
SEEDS = (4767548, 4768548, 4769548, 4770548)
MODELS = ("meso_grains", "gran_normal", "gran")
ORIFICES = (2.0, 2.5, 3.0, 3.5)            # in mean grain diameters
DRAIN_TIME, QUIET, TRICKLE = 150.0, 30.0, 3   # clogged: under TRICKLE grains in QUIET
BED = ["-var", "layers", "10", "-var", "settle", "6000",
       "-var", "drain", str(int(DRAIN_TIME / 0.002))]
COLUMNS = ["model", "orifice", "seed", "clogged", "late_passes", "last_pass", "drained", "arch",
           "wall_s"]


def one_run(job):
    model, orifice, seed = job
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        curve, frames, grains = silo_3d.run(model, orifice, seed, tmp, BED)
    passed = curve[:, 1:3].sum(axis=1)
    drained = passed[-1] / grains
    moved = np.flatnonzero(passed < passed[-1])
    last_pass = float(curve[moved[-1] + 1, 0]) if len(moved) else 0.0
    late_passes = int(passed[-1] - np.interp(curve[-1, 0] - QUIET, curve[:, 0], passed))
    clogged = drained < 0.4 and late_passes < TRICKLE
    end = frames[max(frames)]
    centre = 0.5 * silo_3d.WIDTH
    over = ((end["type"] <= 2) &
            (np.hypot(end["x"] - centre, end["y"] - centre) <
             0.5 * (orifice + 1) * silo_3d.MEAN_DIAMETER) &
            (end["z"] > silo_3d.PLATE) &
            (end["z"] < silo_3d.PLATE + 1.5 * silo_3d.MEAN_DIAMETER))
    return {"model": model, "orifice": orifice, "seed": seed, "clogged": int(clogged),
            "late_passes": late_passes, "last_pass": last_pass, "drained": float(drained),
            "arch": int(over.sum()) if clogged else 0, "wall_s": time.time() - start}


def clog_fraction(rows, model, orifice):
    """(clogged runs, runs, Wilson 95% interval low, high)."""
    mine = [r for r in rows if r["model"] == model and r["orifice"] == orifice]
    k, n = int(sum(r["clogged"] for r in mine)), len(mine)
    if not n:
        return 0, 0, np.nan, np.nan
    ci = stats.binomtest(k, n).proportion_ci(method="wilson")
    return k, n, ci.low, ci.high


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for model in MODELS:
        pts = [(o, clog_fraction(rows, model, o)) for o in ORIFICES]
        pts = [(o, c) for o, c in pts if c[1]]
        x = [o for o, _ in pts]
        y = [c[0] / c[1] for _, c in pts]
        err = [[f - c[2] for f, (_, c) in zip(y, pts)], [c[3] - f for f, (_, c) in zip(y, pts)]]
        ax.errorbar(x, y, yerr=err, fmt="o-", capsize=3, color=silo_3d.COLOURS[model],
                    label=silo_3d.MODELS[model][0])
    ax.set_xlabel("orifice diameter D / d")
    ax.set_ylabel("runs clogged by an arch (Wilson 95%)")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "arches.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    table = ["| model | D / d | clogged runs | Wilson 95% | drained (mean) | grains in the arch "
             "(clogged runs) |", "|---|---|---|---|---|---|"]
    largest_clogged = {}
    for model in MODELS:
        for orifice in ORIFICES:
            k, n, low, high = clog_fraction(rows, model, orifice)
            if not n:
                continue
            mine = [r for r in rows if r["model"] == model and r["orifice"] == orifice]
            arches = [r["arch"] for r in mine if r["clogged"]]
            table.append(f"| {model} | {orifice:g} | {k} of {n} | {low:.2f} - {high:.2f} | "
                         f"{np.mean([r['drained'] for r in mine]):.2f} | "
                         f"{', '.join(f'{a:g}' for a in arches) or '-'} |")
            if k:
                largest_clogged[model] = orifice
    findings = [f"* {model}: " + (f"arches clog orifices up to {largest_clogged[model]:g} d"
                                  if model in largest_clogged else
                                  f"no arch clogged any orifice from {min(ORIFICES):g} d up")
                for model in MODELS]
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("silo-arches", "python/meso_luciani/studies/silo_arches.py", [
        "## silo-arches: arches over a silo's orifice", "",
        "Paper: section 4.3 (the arrangements of internal constraints that hold sub-piles).  "
        "`examples/silo-3d/in.silo-3d` with about 2250 grains (10 lattice layers), small "
        "orifices, the plate of frozen grains for every model; up to "
        f"{DRAIN_TIME:g} time units of drain, or until 40% is out.  A run clogs when fewer than "
        f"{TRICKLE} grains pass the orifice in its last {QUIET:g} time units with less than 40% "
        "drained: an arch of grains bearing on each other and on the rim spans it (a loose "
        "grain may still drop through).  The arch's grains: "
        "those over the orifice (centres within its radius plus half a grain, less than 1.5 d "
        f"above the plate) at the end.  {len(SEEDS)} seeds a point; the clogged fraction with "
        "its Wilson 95% interval.", "",
        "![arches](../examples/silo-3d/arches.png)", "",
        rerun_line("silo-arches", took, CSV), "",
        *table, "", *findings, ""])


class SiloArches(CsvStudy):
    name, missing = "silo-arches", True
    csv, columns, text = CSV, COLUMNS, ("model",)
    keys, seed_values = ("model", "orifice"), SEEDS
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return [(model, orifice) for model in MODELS for orifice in ORIFICES]

    def run(self, job):
        return one_run(job)

    def report(self, done, total, job, row):
        print(f"{done}/{total} {row['model']} D {row['orifice']:g} d seed {row['seed']}: "
              f"{'clogged' if row['clogged'] else 'flows'}, {row['drained']:.2f} drained, "
              f"{row['wall_s']:.0f} s", flush=True)


STUDY = SiloArches()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
