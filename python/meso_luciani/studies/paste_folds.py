# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The paste-folds study: do the folds of an extruded paste regress once the feed stops (the
paper's section 5.1.6: "the folds regress slowly and the paste tends to sink, pack and spread
out onto the surface")?

examples/paste-on-ground (IP5, K 3000, Z 30, Rs = Dv/De 4) in 2d: 300 grains extruded one by
one from a nozzle 30 above fix meso/ground fall as a thread that folds back and forth where it
lands.  Each seed (of the nozzle's insertion positions) runs 1400 time units, a frame every
10000 steps; time 0 is the first frame with the most grains the run has (the feed's end; it takes
200 to 500).  The section counts the grains lost, if any: the ground is three times as stiff
as the paste, and at the paste's own K a few were pressed through it.

Measured per frame: the folds' span, the median horizontal distance between consecutive
turning points of the thread (its particles in extrusion order; a turn counts once the thread
has come back by more than 2, meso_luciani.granular.fold_span), the number of turns, the
pile's height (the highest grain) and width (its horizontal extent).  Per seed, each one's
change from the first 100 time units after the feed to 500 - 700 after it; over the seeds,
its mean with a 95% Student-t interval.  The criterion: a fold regresses when its span shrinks, over
the seeds, by more than the interval.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies paste-folds            # ~2 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies paste-folds --from-csv

Writes examples/paste-on-ground/{paste-folds.csv,paste-folds.png} and the paste-folds section
of doc/gallery.md.
"""

import math
import tempfile
import time

import numpy as np

from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.granular import fold_count, fold_span
from meso_luciani.scenes import lanes
from meso_luciani.studies import scene_folder
from meso_luciani.studies.runner import CsvStudy
from meso_luciani.uncertainty import confidence_interval

HERE = scene_folder("paste-on-ground")
CSV = HERE / "paste-folds.csv"
SEEDS = (4242, 5113, 6271, 7919, 8887, 9973)
RUN_TIME, DUMP_EVERY = 1400, 10000
EARLY, LATE = (0.0, 100.0), (500.0, 700.0)    # the time windows compared, after the feed
COLUMNS = ["seed", "time", "span", "turns", "height", "width", "grains", "wall_s"]
MEASURES = {"span": "fold span", "turns": "turns", "height": "pile height",
            "width": "pile width"}


def one_run(job):
    """A seed's frames after the feed stopped, one row each."""
    (seed,) = job
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        _, _, obs = lanes.run("paste-on-ground", f"{tmp}/paste", "-var", "seed", str(seed),
                              "-var", "time", str(RUN_TIME), "-var", "dump_every",
                              str(DUMP_EVERY), "-var", "image", "no")
    frames = obs["frames"]
    most = max(len(f["x"]) for f in frames.values())
    fed = min(t for t, f in frames.items() if len(f["x"]) == most)
    rows = [{"seed": seed, "time": t - fed, "span": fold_span(f["id"], f["x"]),
             "turns": fold_count(f["id"], f["x"]), "height": float(f["y"].max()),
             "width": float(f["x"].max() - f["x"].min()), "grains": len(f["x"])}
            for t, f in sorted(frames.items()) if t >= fed]
    took = time.time() - start
    return [dict(r, wall_s=took / len(rows)) for r in rows]


def within(row, window):
    return window[0] <= row["time"] <= window[1]


def changes(rows, measure):
    """Per seed, the measure's mean over the LATE window minus over the EARLY one."""
    out = []
    for seed in sorted({r["seed"] for r in rows}):
        mine = [r for r in rows if r["seed"] == seed and not math.isnan(r[measure])]
        early = [r[measure] for r in mine if within(r, EARLY)]
        late = [r[measure] for r in mine if within(r, LATE)]
        if not late:
            raise ValueError(f"paste-folds: seed {seed} has no frame {LATE[0]:g} - "
                             f"{LATE[1]:g} after its feed; run it longer than {RUN_TIME}")
        out.append(np.mean(late) - np.mean(early))
    return out


def early_mean(rows, measure):
    return float(np.nanmean([r[measure] for r in rows if within(r, EARLY)]))


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4, figsize=(13, 3.2))
    for ax, (measure, title) in zip(axes, MEASURES.items()):
        for seed in sorted({r["seed"] for r in rows}):
            mine = sorted((r for r in rows if r["seed"] == seed), key=lambda r: r["time"])
            ax.plot([r["time"] for r in mine], [r[measure] for r in mine], lw=1, alpha=0.7)
        ax.set_xlabel("time since the feed stopped")
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "paste-folds.png", dpi=90)
    plt.close(fig)


def span_words(values):
    low, high = round(min(values)), round(max(values))
    return f"{low}" if low == high else f"{low} to {high}"


def lost_words(lost):
    """What the runs lost, in words: the scene's ground is three times as stiff as the paste
    (ground_stiffness 3), and at the paste's own K a few grains went through it."""
    if max(lost) == 0:
        return ("no grain is lost (the ground is three times as stiff as the paste; at the "
                "paste's own K, 1 to 6 grains a run were pressed through it)")
    return (f"{span_words(lost)} grains a run, at the bottom of the heap, are pressed "
            "through the ground and lost (LAMMPS warns: the lanes run `lost warn`)")


def gallery_lines(rows, elapsed=None):
    seeds = sorted({r["seed"] for r in rows})
    table = [f"| measure | {EARLY[0]:g} - {EARLY[1]:g} after the feed (mean of seeds) | change "
             f"to {LATE[0]:g} - {LATE[1]:g} (mean +- 95%) | relative change |",
             "|---|---|---|---|"]
    found = {}
    for measure, title in MEASURES.items():
        mean, half = confidence_interval(changes(rows, measure))
        start = early_mean(rows, measure)
        found[measure] = (mean, half, start)
        table.append(f"| {title} | {start:.1f} | {mean:+.1f} +- {half:.1f} | "
                     f"{mean / start:+.0%} |")
    span, height, width, turns = (found[m] for m in ("span", "height", "width", "turns"))
    regress = span[0] + span[1] < 0
    verdict = (f"The folds regress: their span shrinks by {-span[0]:.1f} +- {span[1]:.1f} "
               f"({-span[0] / span[2]:.0%})" if regress else
               f"The folds' span does not shrink beyond its interval "
               f"({span[0]:+.1f} +- {span[1]:.1f})")
    feeds = [RUN_TIME - max(r["time"] for r in rows if r["seed"] == s) for s in seeds]
    lost = [max(r["grains"] for r in rows if r["seed"] == s) -
            min(r["grains"] for r in rows if r["seed"] == s) for s in seeds]
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("paste-folds", "python/meso_luciani/studies/paste_folds.py", [
        "## paste-folds: do the folds of an extruded paste regress?", "",
        "`examples/paste-on-ground` (IP5: K 3000, Z 30, Rs 4), 300 grains extruded one by one "
        f"fall as a thread that folds where it lands; the feed lasts {span_words(feeds)} "
        f"time units, and the run goes on for {RUN_TIME - max(feeds):.0f} or "
        f"more after it; {lost_words(lost)}.  The folds' span is the median "
        "horizontal distance between consecutive turning points of the thread in extrusion "
        "order (`meso_luciani.granular.fold_span`, a turn counted once the thread has come "
        f"back by 2).  Per seed: the mean {LATE[0]:g} - {LATE[1]:g} time units after the "
        f"feed minus {EARLY[0]:g} - {EARLY[1]:g}; {len(seeds)} seeds, mean with a 95% "
        "Student-t interval.", "",
        "![paste-folds](../examples/paste-on-ground/paste-folds.png)", "",
        rerun_line("paste-folds", took, CSV), "",
        *table, "",
        f"{verdict}, while the pile sinks by {-height[0]:.1f} +- {height[1]:.1f} and spreads "
        f"by {width[0]:.1f} +- {width[1]:.1f}, as section 5.1.6 says (\"the folds regress "
        "slowly and the paste tends to sink, pack and spread out\").  " +
        (f"The thread turns more often as it does ({turns[0]:+.1f} +- {turns[1]:.1f} turns): "
         "its large folds break into smaller ones, rather than smoothing away."
         if turns[0] - turns[1] > 0 else
         f"Its number of turns changes by {turns[0]:+.1f} +- {turns[1]:.1f}."), ""])


class PasteFolds(CsvStudy):
    name, missing = "paste-folds", True
    csv, columns, keys, seed_values, rows_per_run = CSV, COLUMNS, (), SEEDS, True
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return [()]

    def run(self, job):
        return one_run(job)

    def report(self, done, total, job, rows):
        print(f"{done}/{total} seed {job[0]}: span {rows[0]['span']:.1f} -> "
              f"{rows[-1]['span']:.1f}, height {rows[0]['height']:.1f} -> "
              f"{rows[-1]['height']:.1f}", flush=True)



STUDY = PasteFolds()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
