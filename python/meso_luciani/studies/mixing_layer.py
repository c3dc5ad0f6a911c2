# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The mixing-layer study: does a mixing layer form between fluid streams, and neither in
grains nor in gases (the paper's section 4.4: "the emergence of a molecular mixing layer
between fluid layers having different convection velocities.  This mixing layer occurs
neither in granular material nor in gases.  In gases, particles can be completely mixed")?

examples/kelvin-helmholtz/in.kelvin-helmholtz: two opposite streams (+1 / -1) in a periodic
160 x 80 box, both shear layers perturbed, for 160 time units; the particles that start in the
middle band carry a passive marker.  Three states of matter in the same box:
- fluid: IP4 as the scene has it (K 5, De 1.2, Z 0.3, Dv 0.8; density 1);
- gas: IP1 (K 5, De 1.2) at density 0.2, started at temperature 0.2 (dt 0.005);
- grains: stiff, damped contacts (IP3: K 3000, De = Dv = 1, Z 23, a damping ratio of 0.3)
  touching on the lattice (density 1), started cold (dt 0.002).

Measured every 10 time units: the marker mixing thickness (meso_luciani.flow.marker_mixing:
the integral of 4 c (1 - c) over y, c the marker fraction per slab, per shear layer), which is
Ly / 2 = 40 once the marker is spread evenly over the box (complete mixing).  The criterion at
the end: complete mixing above 0.8 of that; a mixing layer between 0.15 and 0.8 of it
(6 to 32); no mixing layer below 0.15 of it (under 6 particle spacings).  3 seeds a state,
a 95% Student-t interval.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies mixing-layer            # ~8 min
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies mixing-layer --from-csv

Writes examples/kelvin-helmholtz/{mixing-layer.csv,mixing-layer.png} and the mixing-layer
section of doc/gallery.md.
"""

import tempfile
import time


from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.flow import marker_mixing
from meso_luciani.scenes.common import run_example
from meso_luciani.readers import read_dump
from meso_luciani.studies import scene_folder
from meso_luciani.studies.runner import CsvStudy
from meso_luciani.uncertainty import confidence_interval

HERE = scene_folder("kelvin-helmholtz")
CSV = HERE / "mixing-layer.csv"
SEEDS = (2024, 3119, 4271)
LY, TIME = 80.0, 160.0
COMPLETE = LY / 2           # the thickness of an evenly spread marker
STATES = {
    "fluid": ("fluid: IP4, K 5, De 1.2, Z 0.3, Dv 0.8, density 1",
              ["-var", "law", "ip4"]),
    "gas": ("gas: IP1, K 5, De 1.2, density 0.2, T 0.2",
            ["-var", "law", "ip1", "-var", "density", "0.2", "-var", "temperature", "0.2",
             "-var", "dt", "0.005"]),
    "grains": ("grains: K 3000, De = Dv = 1, Z 23, touching, cold",
               ["-var", "law", "custom", "-var", "K", "3000", "-var", "De", "1.0", "-var", "Z",
                "23", "-var", "Dv", "1.0", "-var", "dt", "0.002"]),
}
COLUMNS = ["state", "seed", "time", "thickness", "wall_s"]


def one_run(job):
    state, seed = job
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        _, dt = run_example("kelvin-helmholtz", tmp, *STATES[state][1], "-var", "seed",
                            str(seed), "-var", "image", "no", "-var", "time", str(TIME),
                            "-var", "dump_count", str(int(TIME / 10)))
        frames = read_dump(f"{tmp}/kelvin-helmholtz.dump")
    took = time.time() - start
    return [{"state": state, "seed": seed, "time": step * dt,
             "thickness": marker_mixing(f["type"], f["y"], LY), "wall_s": took / len(frames)}
            for step, f in sorted(frames.items())]


def final(rows, state):
    """Each seed's thickness at the end of its run."""
    out = []
    for seed in sorted({r["seed"] for r in rows if r["state"] == state}):
        mine = [r for r in rows if r["state"] == state and r["seed"] == seed]
        out.append(max(mine, key=lambda r: r["time"])["thickness"])
    return out


def verdict(thickness):
    fraction = thickness / COMPLETE
    if fraction > 0.8:
        return "complete mixing"
    return "a mixing layer" if fraction >= 0.15 else "no mixing layer"


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for state, colour in zip(STATES, ("tab:blue", "tab:green", "tab:brown")):
        for k, seed in enumerate(sorted({r["seed"] for r in rows if r["state"] == state})):
            mine = sorted((r for r in rows if r["state"] == state and r["seed"] == seed),
                          key=lambda r: r["time"])
            ax.plot([r["time"] for r in mine], [r["thickness"] for r in mine], color=colour,
                    alpha=0.8, label=STATES[state][0] if k == 0 else None)
    ax.axhline(COMPLETE, color="0.5", ls=":", label="marker spread evenly")
    ax.set_xlabel("time")
    ax.set_ylabel("marker mixing thickness")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "mixing-layer.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    table = ["| state | seeds | thickness at t = 160 (mean +- 95%) | over complete mixing | "
             "verdict |", "|---|---|---|---|---|"]
    found = {}
    for state in STATES:
        values = final(rows, state)
        if not values:
            continue
        mean, half = confidence_interval(values)
        found[state] = verdict(mean)
        table.append(f"| {STATES[state][0]} | {len(values)} | {mean:.2f} +- {half:.2f} | "
                     f"{mean / COMPLETE:.2f} | {found[state]} |")
    holds = (found.get("fluid") == "a mixing layer" and found.get("gas") == "complete mixing"
             and found.get("grains") == "no mixing layer")
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("mixing-layer", "python/meso_luciani/studies/mixing_layer.py", [
        "## mixing-layer: fluids, gases and grains sheared alike", "",
        "Paper: section 4.4 (\"a molecular mixing layer between fluid layers ... occurs "
        "neither in granular material nor in gases.  In gases, particles can be completely "
        "mixed\").  `examples/kelvin-helmholtz/in.kelvin-helmholtz`: opposite streams at +-1 "
        "in a periodic 160 x 80 box for 160 time units, the middle band marked; three states "
        "in the same box: the scene's IP4 fluid, an IP1 gas at density 0.2 and temperature "
        "0.2, and touching stiff damped grains (K 3000, De = Dv = 1, Z 23) started cold.  The "
        "marker mixing thickness (`meso_luciani.flow.marker_mixing`) is 40 once the marker is "
        "spread evenly.  Criterion at the end: complete mixing above 0.8 of that, a mixing "
        "layer from 0.15 to 0.8, none below 0.15 (under 6 particle spacings).  3 seeds a "
        "state.", "",
        "![mixing layer](../examples/kelvin-helmholtz/mixing-layer.png)", "",
        rerun_line("mixing-layer", took, CSV), "",
        *table, "",
        "The paper's claim " + ("holds" if holds else "does not hold as a whole") +
        ": " + "; ".join(f"{s}, {v}" for s, v in found.items()) + ".", ""])


class MixingLayer(CsvStudy):
    name, missing = "mixing-layer", True
    csv, columns, text = CSV, COLUMNS, ("state",)
    keys, seed_values, rows_per_run = ("state",), SEEDS, True
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return [(state,) for state in STATES]

    def run(self, job):
        return one_run(job)

    def report(self, done, total, job, rows):
        print(f"{done}/{total} {job[0]} seed {job[1]}: thickness {rows[-1]['thickness']:.2f} "
              f"at t {rows[-1]['time']:.0f}", flush=True)


STUDY = MixingLayer()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
