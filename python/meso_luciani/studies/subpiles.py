# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The sub-piles study: are the blocks that slide in a heap's avalanches self-similar (the
paper's section 4.3 and Figure 5c: "auto-similar sub-piles appear ... these sub-piles can
translate as solids (they can also rotate)")?

examples/avalanches/in.avalanches in 2d with 2000 grains (diameters 1 +- 0.2) poured from 35
to 39 above the floor over 1000 time units, left to rest, then fed one grain every 2 time units for 200, a frame every
0.5.  Two models on the same scene and seeds: pair_style meso/visco-elastic (no friction) and
LAMMPS's gran/hooke/history with friction 0.5 (in.repose's style gran).

The criterion of a block, per pair of consecutive frames in which 10 grains or more move
(an avalanche): the moving grains (displaced more than 0.05) whose separations from touching
moving neighbours change by less than 0.02 form one block (meso_luciani.clusters.
rigid_clusters); a block has 2 grains or more.  Self-similar means: the sizes span a decade
or more, and a discrete power law fits them better than an exponential by Vuong's
likelihood-ratio test at p < 0.05 (meso_luciani.clusters.size_law).

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies subpiles            # ~15 min
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies subpiles --from-csv

Writes examples/avalanches/{blocks.csv,blocks.png} and the subpiles section of doc/gallery.md.
"""

import pathlib
import tempfile
import time

import numpy as np

from meso_luciani.clusters import frame_blocks, size_law
from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.readers import read_dump
from meso_luciani.studies import avalanches, scene_folder
from meso_luciani.studies.runner import CsvStudy

HERE = scene_folder("avalanches")
CSV = HERE / "blocks.csv"
SEEDS = (4767, 5113, 6271)
MODELS = {"meso": "meso/visco-elastic (no friction)", "gran": "gran/hooke/history, friction 0.5"}
# the opening at 40, above the frictional heap (its top at 22, in.repose's, is below it)
HEAP = {"grains": 2000, "pour_time": 1000, "feed_time": 200, "feed_every": 2,
        "dump_every": 0.5, "top": 40}
MOVING_FRAME = 10           # an avalanche frame: this many grains moving or more
SMALLEST = 2                # the smallest block
COLUMNS = ["model", "seed", "size", "blocks", "frames", "wall_s"]    # blocks of that size


def blocks(model, seed, workdir):
    """The blocks of one fed heap, in the frames where grains avalanche: a row per block size,
    with how many blocks had it and how many avalanche frames the run had."""
    start = time.time()
    avalanches.run({"style": model}, seed, pathlib.Path(workdir), **HEAP)
    found, avalanching = [], 0
    for _, sizes, _, _ in frame_blocks(read_dump(pathlib.Path(workdir) / "avalanches.dump"),
                                       MOVING_FRAME):
        avalanching += 1
        found += [int(n) for n in sizes if n >= SMALLEST]
    took = time.time() - start
    counts = np.bincount(found, minlength=SMALLEST + 1)
    rows = [{"model": model, "seed": seed, "size": size, "blocks": int(counts[size]),
             "frames": avalanching} for size in np.flatnonzero(counts)]
    rows = rows or [{"model": model, "seed": seed, "size": 0, "blocks": 0,
                     "frames": avalanching}]
    return [dict(r, wall_s=took / len(rows)) for r in rows]


def sizes_of(rows, model):
    """Every block size of a model, once per block."""
    return np.repeat([int(r["size"]) for r in rows if r["model"] == model],
                     [int(r["blocks"]) for r in rows if r["model"] == model])


def lammps_command():
    from meso_luciani.studies import lammps
    return lammps()


def law(rows, model):
    return size_law(sizes_of(rows, model), SMALLEST)


def self_similar(fit):
    return fit["decades"] >= 1.0 and fit["ratio"] > 0 and fit["p"] < 0.05


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for model, colour in (("meso", "tab:red"), ("gran", "tab:blue")):
        sizes = np.sort(sizes_of(rows, model))
        if not len(sizes):
            continue
        survival = 1.0 - np.arange(len(sizes)) / len(sizes)
        ax.loglog(sizes, survival, "o", ms=3, color=colour, alpha=0.6,
                  label=f"{MODELS[model]} ({len(sizes)} blocks)")
    ax.set_xlabel("block size (grains)")
    ax.set_ylabel("fraction of blocks this large or larger")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "blocks.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    table = ["| model | avalanche frames | blocks | largest | mean | decades spanned | "
             "power law alpha | exponential q | log-likelihood ratio | p | self-similar |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    found = {}
    for model in MODELS:
        frames = sum({r["seed"]: int(r["frames"]) for r in rows
                      if r["model"] == model}.values())
        fit = law(rows, model)
        found[model] = fit
        sizes = sizes_of(rows, model)
        sizes = sizes if len(sizes) else [0]
        table.append(f"| {MODELS[model]} | {frames} | {len(sizes)} | {max(sizes)} | "
                     f"{np.mean(sizes):.1f} | {fit['decades']:.2f} | {fit['alpha']:.2f} | "
                     f"{fit['q']:.2f} | {fit['ratio']:+.1f} | {fit['p']:.2g} | "
                     f"{'yes' if self_similar(fit) else 'no'} |")
    verdicts = []
    for model, fit in found.items():
        if self_similar(fit):
            verdicts.append(f"{MODELS[model]}: self-similar (a power law, alpha "
                            f"{fit['alpha']:.2f}, over {fit['decades']:.1f} decades)")
        elif fit["ratio"] < 0 and fit["p"] < 0.05:
            verdicts.append(f"{MODELS[model]}: not self-similar; an exponential fits better "
                            f"(its blocks span {fit['decades']:.1f} decades)")
        else:
            verdicts.append(f"{MODELS[model]}: not shown self-similar (the sizes span "
                            f"{fit['decades']:.1f} decades; neither law is favoured, p "
                            f"{fit['p']:.2g})")
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("subpiles", "python/meso_luciani/studies/subpiles.py", [
        "## subpiles: are the blocks of an avalanche self-similar?", "",
        "Paper: section 4.3, Figure 5c (\"auto-similar sub-piles ... can translate as solids\").  "
        f"`examples/avalanches/in.avalanches` in 2d: {HEAP['grains']} grains of diameters "
        f"1 +- 0.2 poured over {HEAP['pour_time']} time units and left to rest, then fed one "
        f"grain every {HEAP['feed_every']} for {HEAP['feed_time']}, a frame every "
        f"{HEAP['dump_every']}; the same heap in `gran/hooke/history` (friction 0.5).  A block: "
        "in a pair of frames where 10 grains or more move, the moving grains (displaced more "
        "than 0.05) that keep their separations from touching moving neighbours to within "
        "0.02 (`meso_luciani.clusters.rigid_clusters`), 2 grains or more.  Self-similar: the "
        "sizes span a decade or more and a discrete power law beats an exponential by "
        "Vuong's likelihood-ratio test at p < 0.05 (`meso_luciani.clusters.size_law`; "
        f"Clauset, Shalizi and Newman 2009; against an exponential only: a log-normal was not "
        f"tried).  {len(SEEDS)} seeds a model, blocks pooled.", "",
        "![blocks](../examples/avalanches/blocks.png)", "",
        rerun_line("subpiles", took, CSV), "",
        *table, "", *(f"* {v}." for v in verdicts), ""])


class Subpiles(CsvStudy):
    name, missing = "subpiles", True
    csv, columns, text = CSV, COLUMNS, ("model",)
    keys, seed_values, rows_per_run = ("model",), SEEDS, True
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return [(model,) for model in MODELS]

    def run(self, job):
        model, seed = job
        with tempfile.TemporaryDirectory() as tmp:
            return blocks(model, seed, tmp)

    def report(self, done, total, job, rows):
        print(f"{done}/{total} {job[0]} seed {job[1]}: {sum(r['blocks'] for r in rows)} "
              f"blocks, largest {max(r['size'] for r in rows)}", flush=True)



STUDY = Subpiles()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
