# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Avalanche statistics of a slowly fed heap: where the surface flows in bursts, where on.

Runs in.avalanches (a 2d heap poured, left to rest, then fed one grain every 10 time units
onto its apex) at each point of POINTS over SEEDS seeds, and measures its surface flux
(grains faster than 0.2 away from the apex, every 0.25 time units):
  * the quiet fraction: the part of the feed with no grain flowing;
  * avalanches: runs of samples with flow between quiet ones (scipy.ndimage.label), their
    count and sizes (flowing grains integrated over the run, grain-time units).
A surface that flows continuously has a quiet fraction near 0 and few, long events; one that
flows in bursts has a large quiet fraction and many events of many sizes (the paper's
Figure 5d: "growth by chaotic surface avalanches").

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies avalanches            # run it
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies avalanches --from-csv # redraw

Writes examples/avalanches/{avalanches.csv,events.csv,avalanches.png} and the avalanches
section of doc/gallery.md.
"""

import csv
import pathlib
import subprocess
import tempfile
import time

import numpy as np
from scipy import ndimage


from meso_luciani.clusters import frame_blocks, rigid_clusters
from meso_luciani.readers import read_dump
from meso_luciani.uncertainty import confidence_interval
from meso_luciani.docs import run_time, section
from meso_luciani.studies import examples, lammps, scene_folder

from meso_luciani.studies.runner import Study, run_jobs

HERE = scene_folder("avalanches")

SEEDS = (4767, 5113, 6271)
BASE = {"grains": 150, "pour_time": 150, "feed_time": 1500, "feed_every": 10,
        "dispersity": 0.2, "ambient": 0.0, "Rs": 1.0}
POINTS = [{"dispersity": 0.0}, {"dispersity": 0.2}, {"dispersity": 0.0, "ambient": 2.0},
          {"dispersity": 0.2, "ambient": 2.0}, {"dispersity": 0.2, "Rs": 1.2}]
SUMMARY = HERE / "avalanches.csv"
EVENTS = HERE / "events.csv"
SUBPILES = HERE / "subpiles.csv"
SUBPILE_FEED = 300      # the sub-pile runs: this much feed, a frame every SUBPILE_EVERY
SUBPILE_EVERY = 0.5
MOVING_FRAME = 10       # frames with at least this many moving grains are avalanches
FLUX_EVERY = 0.25


def run(point, seed, workdir, **extra):
    workdir.mkdir(parents=True, exist_ok=True)
    params = dict(BASE, **point, seed=seed, **extra)
    args = [a for k, v in params.items() for a in ("-var", k, str(v))]
    start = time.time()
    command, env = lammps()
    result = subprocess.run(command + ["-in", str(HERE / "in.avalanches"), "-var", "scenes",
                                       str(examples()), "-var", "out", str(workdir),
                                       "-log", str(workdir / "log.lammps"), "-screen", "none",
                                       "-nocite", *args],
                            capture_output=True, text=True, env=env)
    if result.returncode != 0:
        raise RuntimeError(f"in.avalanches {params}: {result.stdout[-2000:]}{result.stderr[-2000:]}")
    series = np.loadtxt(workdir / "avalanches.flux")
    return params, series, time.time() - start


def events(series, feed_start):
    """(quiet fraction, [event sizes], [event durations]) of the feed part of a flux series."""
    feed = series[series[:, 1] >= feed_start]
    flowing = feed[:, 2] > 0
    labels, count = ndimage.label(flowing)
    sizes = ndimage.sum_labels(feed[:, 2], labels, range(1, count + 1)) * FLUX_EVERY
    durations = ndimage.sum_labels(flowing, labels, range(1, count + 1)) * FLUX_EVERY
    return float(1.0 - flowing.mean()), list(map(float, sizes)), list(map(float, durations))


def subpiles(point, seed, workdir):
    """Blocks of grains moving as one (meso_luciani.clusters.rigid_clusters) in the frames of a fed heap,
    SUBPILE_EVERY apart, over the avalanche frames (MOVING_FRAME grains moving or more):
    (row of statistics, the frame pair with the largest block)."""
    params, _, wall = run(point, seed, workdir, feed_time=SUBPILE_FEED, dump_every=SUBPILE_EVERY)
    frames = read_dump(workdir / "avalanches.dump")
    largest_fraction, blocks, best = [], [], (0, None)
    for _, sizes, moving, grains in frame_blocks(frames, MOVING_FRAME):
        largest_fraction.append(sizes[0] / moving)
        blocks += [int(n) for n in sizes if n >= 2]
        if sizes[0] > best[0]:
            best = (int(sizes[0]), grains)
    row = {"point": point_label(params), "seed": seed, "frames": len(largest_fraction),
           "largest_fraction": float(np.mean(largest_fraction)) if largest_fraction else 0.0,
           "largest_block": best[0], "blocks": len(blocks),
           "mean_block": float(np.mean(blocks)) if blocks else 0.0, "wall_s": wall}
    return row, best[1]


def feed_start(params):
    # the pour, then the 150 time units of rest (in.avalanches: settle_time)
    return params["pour_time"] + 150.0


def point_label(params):
    return (f"d {params['dispersity']:g}, ambient {params['ambient']:g}, Rs {params['Rs']:g}")


def write(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        for k, v in row.items():
            if k != "point":
                row[k] = float(v)
    return rows


def draw_blocks(block_frames, out=HERE):
    """The avalanche frame with the largest block of each point: moving grains coloured by
    block (grey: still), arrows of their displacement."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    frames = {k: v for k, v in block_frames.items() if v is not None}
    if not frames:
        return
    fig, axes = plt.subplots(len(frames), 1, figsize=(11, 2.0 * len(frames)))
    for ax, (label, (before, after, radius)) in zip(np.atleast_1d(axes), frames.items()):
        move = np.linalg.norm(after - before, axis=1) > 0.05
        sizes, _ = rigid_clusters(before, after, radius)
        for (cx, cy), r, m in zip(before, radius, move):
            ax.add_patch(plt.Circle((cx, cy), r, fc="tab:red" if m else "0.85", ec="0.5", lw=0.2))
        d = after - before
        ax.quiver(before[move, 0], before[move, 1], d[move, 0], d[move, 1], angles="xy",
                  scale_units="xy", scale=0.1, width=0.002)
        ax.set_xlim(-30, 30)
        ax.set_ylim(-0.5, 10)
        ax.set_aspect("equal")
        ax.set_yticks([])
        ax.set_title(f"{label}: {int(move.sum())} grains moving (red), largest block "
                     f"{sizes[0]}; arrows: displacement x10 over {SUBPILE_EVERY}", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "subpiles.png", dpi=90)
    plt.close(fig)


def draw(rows, event_rows, series_by_point, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = list(dict.fromkeys(r["point"] for r in rows))
    fig, axes = plt.subplots(1, 2 if not series_by_point else 3, figsize=(14, 3.6))
    for label in labels:
        sizes = np.sort([e["size"] for e in event_rows if e["point"] == label])[::-1]
        if len(sizes):
            axes[0].loglog(sizes, np.arange(1, len(sizes) + 1) / len(sizes), ".-", label=label)
    axes[0].set_xlabel("avalanche size (flowing grains x time)")
    axes[0].set_ylabel("fraction of events at least this large")
    axes[0].legend(fontsize=6)
    means = [confidence_interval([r["quiet_fraction"] for r in rows if r["point"] == label])
             for label in labels]
    axes[1].bar(range(len(labels)), [m[0] for m in means],
                yerr=[np.nan_to_num(m[1]) for m in means], capsize=3)
    axes[1].set_xticks(range(len(labels)))
    axes[1].set_xticklabels(labels, rotation=20, fontsize=6)
    axes[1].set_ylabel("quiet fraction of the feed (mean +- 95%)")
    if series_by_point:
        for label in labels[:2]:
            s = series_by_point[label]
            axes[2].plot(s[:, 1], s[:, 2], lw=0.5, label=label)
        axes[2].set_xlabel("time")
        axes[2].set_ylabel("flowing grains")
        axes[2].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "avalanches.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, event_rows, block_rows=(), elapsed=None):
    labels = list(dict.fromkeys(r["point"] for r in rows))
    table = ["| point | seeds | quiet fraction (mean +- 95%) | events per seed | mean size | "
             "largest | s per run |", "|---|---|---|---|---|---|---|"]
    verdicts = []
    for label in labels:
        members = [r for r in rows if r["point"] == label]
        quiet = confidence_interval([r["quiet_fraction"] for r in members])
        count = confidence_interval([r["events"] for r in members])
        sizes = [e["size"] for e in event_rows if e["point"] == label]
        table.append(f"| {label} | {len(members)} | {quiet[0]:.3f} +- {quiet[1]:.3f} | "
                     f"{count[0]:.0f} +- {count[1]:.0f} | {np.mean(sizes) if sizes else 0:.1f} | "
                     f"{max(sizes, default=0):.1f} | {np.mean([r['wall_s'] for r in members]):.0f} |")
        # bursts: the surface is quiet most of the time and the events are many
        verdicts.append((label, "bursts" if quiet[0] > 0.5 else
                         "continuous" if quiet[0] < 0.2 else "mixed", quiet[0], len(sizes)))
    took = run_time(elapsed, sum(r["wall_s"] for r in rows) +
                    sum(r["wall_s"] for r in block_rows))
    return section("avalanches", "python/meso_luciani/studies/avalanches.py", [
        "## avalanches: bursts or continuous flow on a fed heap", "",
        f"A 2d heap of {BASE['grains']} grains (`examples/avalanches/in.avalanches`, on "
        f"in.repose's pour, size dispersity d) left at rest, then fed one grain (diameter 1, "
        f"`fix deposit`, dropped from rest 20 above the floor) every {BASE['feed_every']} time "
        f"units for {BASE['feed_time']} time units; ambient is `fix viscous`, Rs the reach of "
        "the viscous links.  "
        "The surface flux is the number of grains faster than 0.2 more than 3 from the apex, "
        "every 0.25.  An avalanche is a run of samples with flow between quiet ones; its size "
        "is the flux integrated over it.  The surface is said to flow in bursts when it is "
        "quiet more than half the time, continuously when less than a fifth.", "",
        "![avalanches](../examples/avalanches/avalanches.png)", "",
        "`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies avalanches` (" + took +
        "; `--from-csv` redraws from `examples/avalanches/avalanches.csv` and `events.csv`).",
        "", *table, "",
        *[f"* {label}: {verdict} (quiet {quiet:.2f}, {n} events over the seeds)"
          for label, verdict, quiet, n in verdicts], "",
        "Sub-piles: in runs of the first seed with a frame every "
        f"{SUBPILE_EVERY} time units over {SUBPILE_FEED} of feed, the frames where "
        f"{MOVING_FRAME} grains or more move are avalanches; in each, the moving grains "
        "(displaced more than 0.05) that keep their separations from touching neighbours to "
        "within 0.02 form blocks (`meso_luciani.clusters.rigid_clusters`, connected components "
        "of scipy.sparse.csgraph).", "",
        "![sub-piles](../examples/avalanches/subpiles.png)", "",
        "| point | avalanche frames | largest block / moving grains (mean) | largest block | "
        "blocks of 2 or more | mean block |", "|---|---|---|---|---|---|",
        *[f"| {r['point']} | {r['frames']:.0f} | {r['largest_fraction']:.2f} | "
          f"{r['largest_block']:.0f} | {r['blocks']:.0f} | {r['mean_block']:.1f} |"
          for r in block_rows], ""])


def heap_rows(params, series, wall):
    """A fed heap's summary row and event rows."""
    quiet, sizes, durations = events(series, feed_start(params))
    label = point_label(params)
    row = {"point": label, "seed": params["seed"], "quiet_fraction": quiet,
           "events": len(sizes), "mean_size": float(np.mean(sizes)) if sizes else 0,
           "largest": max(sizes, default=0.0), "wall_s": wall}
    return row, [{"point": label, "seed": params["seed"], "size": s, "duration": d}
                 for s, d in zip(sizes, durations)]


class Avalanches(Study):
    """Its rows: the fed heaps' summary and events, the sub-pile runs', and (from runs only)
    each point's first-seed flux series and largest block's frames, which the pictures draw."""
    name = "avalanches"

    def options(self, parser):
        parser.add_argument("--subpiles", action="store_true",
                            help="with --from-csv: run the sub-pile runs again (a minute)")

    def jobs(self, args, done):
        return ([("heap", n, p, s) for n, p in enumerate(POINTS) for s in SEEDS] +
                [("subpiles", n, p, SEEDS[0]) for n, p in enumerate(POINTS)])

    def run(self, job):
        kind, n, point, seed = job
        with tempfile.TemporaryDirectory() as tmp:
            if kind == "heap":
                return run(point, seed, pathlib.Path(tmp) / f"{n}-{seed}")
            return subpiles(point, seed, pathlib.Path(tmp) / f"sub{n}")

    def report(self, done, total, job, result):
        if job[0] == "heap":
            row, _ = heap_rows(*result)
            print(f"{done}/{total} {row['point']} seed {row['seed']}: quiet "
                  f"{row['quiet_fraction']:.3f}, {row['events']} events", flush=True)
        else:
            print(f"{done}/{total} {result[0]['point']}: sub-piles {result[0]}", flush=True)

    def rows(self, results, done, args):
        rows = {"summary": [], "events": [], "series": {}, "subpiles": [], "frames": {}}
        for job, result in zip(self.jobs(args, done), results):
            if job[0] == "heap":
                row, event_rows = heap_rows(*result)
                rows["summary"].append(row)
                rows["events"] += event_rows
                if row["seed"] == SEEDS[0]:
                    rows["series"][row["point"]] = result[1]
            else:
                rows["subpiles"].append(result[0])
                rows["frames"][result[0]["point"]] = result[1]
        return rows

    def read(self):
        return {"summary": read(SUMMARY), "events": read(EVENTS), "series": {},
                "subpiles": read(SUBPILES), "frames": {}}

    def write(self, rows):
        write(SUMMARY, rows["summary"])
        write(EVENTS, rows["events"])
        write(SUBPILES, rows["subpiles"])

    def redraw(self, rows, args):
        if not args.subpiles:
            return rows
        results = run_jobs(self.run, [("subpiles", n, p, SEEDS[0])   # the sub-pile runs alone
                                      for n, p in enumerate(POINTS)], args.jobs)
        rows = dict(rows, subpiles=[row for row, _ in results],
                    frames={row["point"]: frame for row, frame in results})
        write(SUBPILES, rows["subpiles"])
        return rows

    def draw(self, rows):
        if rows["frames"]:
            draw_blocks(rows["frames"])
        draw(rows["summary"], rows["events"], rows["series"])

    def section(self, rows, elapsed):
        return gallery_lines(rows["summary"], rows["events"], rows["subpiles"], elapsed)


STUDY = Avalanches()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
