# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The behaviour map of Luciani 2000, Figure 13: the (K, Rs) plane at medium Z, classified.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies behaviour-map [--short] [--out DIR] [--jobs N]
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies behaviour-map --from-csv   # redraw

Runs in.behaviour-map at six Rs from 1 to 4 (each run holds six K lanes, 30 to 30000), in
parallel over the cores, and writes behaviour-map.csv (every observable of every cell) and
behaviour-map.png (the classified map) to DIR (default: this folder).  The classification
and its thresholds are meso_luciani.granular.classify / THRESHOLDS.  --short runs the small,
short columns of the tests.
"""

import csv
import pathlib
import re
import subprocess
import tempfile

import numpy as np

from meso_luciani.granular import (classify, compression, hexatic_order, lane_observables,
                                   lane_of, ZONES)
from meso_luciani.readers import read_dump
from meso_luciani.studies import examples, lammps, scene_folder

from meso_luciani.docs import section
from meso_luciani.studies.runner import Study

HERE = scene_folder("behaviour-map")

RS = np.geomspace(1.0, 4.0, 6)
COLOURS = {"A1": "#9ecae1", "A2": "#3182bd", "A3": "#e6550d", "B1": "#c7e9c0", "B2": "#31a354"}
MEANING = {"A1": "fluid, compressible", "A2": "fluid, incompressible", "A3": "granular",
           "B1": "creamy, compressible (foam)", "B2": "creamy, incompressible (dough)"}


def run_row(Rs, short, workdir):
    workdir.mkdir(parents=True, exist_ok=True)
    command, env = lammps()
    cmd = [*command, "-in", str(HERE / "in.behaviour-map"), "-var", "row_Rs", repr(Rs),
           "-var", "scenes", str(examples()), "-var", "image", "no",
           "-var", "short", "1" if short else "0", "-log", "log.lammps", "-screen", "none",
           "-nocite"]
    subprocess.run(cmd, cwd=workdir, check=True, env=env)
    log = (workdir / "log.lammps").read_text()
    K = [float(k) for k in re.findall(r"^lane \d+: types \d+ \d+, K = (\S+)", log, re.M)]
    frames = read_dump(workdir / "behaviour-map.dump")
    last = frames[max(frames)]
    obs = lane_observables(last)
    lanes = lane_of(last["type"])
    rows = []
    for lane, k in zip(sorted(obs), K):
        o = obs[lane]
        members = lanes == lane
        squeeze = compression(last["x"][members], last["y"][members], 1.0)
        order = hexatic_order(last["x"][members], last["y"][members], 1.0)
        zone = classify(o["aspect"], o["slope"], o["elastic_contacts"], o["viscous_links"], squeeze,
                        order)
        rows.append(dict(K=k, Rs=Rs, aspect=o["aspect"], slope=o["slope"], width=o["width"],
                         contacts=o["elastic_contacts"], links=o["viscous_links"],
                         compression=squeeze, order=order, zone=zone))
    return rows


def draw(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    Ks = sorted({r["K"] for r in rows})
    Rss = sorted({r["Rs"] for r in rows})
    fig, ax = plt.subplots(figsize=(7, 5))
    for r in rows:
        i, j = Ks.index(r["K"]), Rss.index(r["Rs"])
        ax.add_patch(plt.Rectangle((i - 0.5, j - 0.5), 1, 1, color=COLOURS[r["zone"]]))
        ax.text(i, j, r["zone"], ha="center", va="center", fontsize=10)
    ax.set_xlim(-0.5, len(Ks) - 0.5)
    ax.set_ylim(-0.5, len(Rss) - 0.5)
    ax.set_xticks(range(len(Ks)), [f"{k:.0f}" for k in Ks])
    ax.set_yticks(range(len(Rss)), [f"{r:.2f}" for r in Rss])
    ax.set_xlabel("K (elasticity)")
    ax.set_ylabel("Rs = Dv / De")
    ax.set_title("Behaviour map at Z = 3 (collapsed IP3-IP5 columns)")
    ax.legend(handles=[Patch(color=COLOURS[z], label=f"{z}: {MEANING[z]}") for z in ZONES],
              loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def gallery_lines(cells):
    """The map's section of doc/gallery.md, from its cells."""
    Rs_values = sorted({float(c["Rs"]) for c in cells})
    K_values = sorted({float(c["K"]) for c in cells})
    zone = {(float(c["K"]), float(c["Rs"])): c["zone"] for c in cells}
    out = ["## behaviour-map", "",
           "Paper: section 5.1.8, Figure 13 (the plane (K, Rs) at medium viscosity).  Made by "
           "`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies behaviour-map` (see its "
           "README).", "",
           "![behaviour map](../examples/behaviour-map/behaviour-map.png)", "",
           "| Rs \\ K | " + " | ".join(f"{k:.0f}" for k in K_values) + " |",
           "|---" * (len(K_values) + 1) + "|"]
    for rs in reversed(Rs_values):
        out.append(f"| {rs:.2f} | " + " | ".join(zone[(k, rs)] for k in K_values) + " |")
    creamy = {rs: sum(zone[(k, rs)] in ("B1", "B2") for k in K_values) for rs in Rs_values}
    granular = [(k, rs) for (k, rs), z in zone.items() if z == "A3"]
    out += ["", f"Creamy cells per row, from Rs = 1 to 4: "
                f"{', '.join(str(creamy[rs]) for rs in Rs_values)} (the paper: creamy as Rs "
                f"rises).  Granular (A3) cells: {len(granular)}" +
            (f", at Rs {min(r for _, r in granular):.2f} to {max(r for _, r in granular):.2f}"
             if granular else "") +
            "; the paper puts granular behaviour at high K (and low Rs).  Compressible cells "
            "(A1, B1) have K up to " +
            f"{max([k for (k, rs), z in zone.items() if z in ('A1', 'B1')] or [0]):.0f}" +
            " (the paper: compressible at low elasticity)."]
    return section("behaviour-map", "python/meso_luciani/studies/behaviour_map.py", out)


class BehaviourMap(Study):
    """Its rows are the map's cells; --out puts the CSV and the picture elsewhere."""
    name = "behaviour-map"

    def options(self, parser):
        parser.add_argument("--short", action="store_true",
                            help="the small, short columns of the tests")
        parser.add_argument("--out", default=str(HERE),
                            help="the folder of behaviour-map.csv and behaviour-map.png")

    def folder(self):
        out = pathlib.Path(self.args.out) if self.args else HERE   # gallery_section(): HERE
        out.mkdir(parents=True, exist_ok=True)
        return out

    def jobs(self, args, done):
        return list(enumerate(RS))

    def run(self, job):
        with tempfile.TemporaryDirectory() as tmp:
            return run_row(job[1], self.args.short, pathlib.Path(tmp) / f"rs{job[0]}")

    def report(self, done, total, job, _):
        print(f"behaviour-map: {done}/{total} rows done (Rs = {job[1]:.2f})", flush=True)

    def rows(self, results, done, args):
        return sorted((row for lane_rows in results for row in lane_rows),
                      key=lambda r: (r["Rs"], r["K"]))

    def read(self):
        with open(self.folder() / "behaviour-map.csv") as f:
            return [{k: (v if k == "zone" else float(v)) for k, v in row.items()}
                    for row in csv.DictReader(f)]

    def write(self, rows):
        with open(self.folder() / "behaviour-map.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)

    def draw(self, rows):
        draw(rows, self.folder() / "behaviour-map.png")

    def section(self, rows, elapsed):
        return gallery_lines(rows)


STUDY = BehaviourMap()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
