# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The 3D silo and Beverloo's law: four models, three orifices, three seeds.

examples/silo-3d/in.silo-3d: about 6750 grains of two sizes (De 0.8 and 1.0, half each) settle
in a silo 16 wide onto a plate, whose round orifice then opens; a run stops when 40% of the
grains have drained.  Models: pair_style meso/visco-elastic (central forces, no friction) on a
fix meso/ground plate and on a plate of frozen grains; on that plate, LAMMPS's gran/hooke with
no friction (the meso model's normal force alone) and gran/hooke/history with friction 0.5.
Orifice diameters D = 5, 6.5 and 8 mean grain diameters d = 0.9.  So each pair of models
differs in one thing: the floor, the code (the same normal force), or friction.

Measured per run: the discharge rate Q, grain volume per unit time, a straight line fitted to
the drained volume between 10% drained and the end (the flow's start-up left out; the bed is
about 16 tall when the orifice opens and 10 at the end, in a silo 16 wide); the solid
fraction phi of the settled bed.  Per model, Beverloo's law Q = C phi sqrt(g) (D - k d)^(5/2)
fitted over all its runs (scipy.optimize.curve_fit) for C and k with 95% intervals; per
orifice, the ratio of one model's rate to another's, with Welch's 95% interval of the
difference.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies silo-3d            # ~25 min
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies silo-3d --from-csv # redraw

Writes examples/silo-3d/{silo.csv,discharge.png,silo.png} and the silo section of
doc/gallery.md.
"""

import math
import pathlib
import re
import tempfile
import time

import numpy as np
from scipy import optimize, stats

from meso_luciani.readers import read_dump
from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.ground import ground_points
from meso_luciani.scenes.common import run_example
from meso_luciani.studies import scene_folder
from meso_luciani.studies.runner import CsvStudy
from meso_luciani.uncertainty import confidence_interval, difference_interval

HERE = scene_folder("silo-3d")
CSV = HERE / "silo.csv"
SEEDS = (4767548, 4768548, 4769548)
MEAN_DIAMETER = 0.9                       # half 0.8, half 1.0 (set type/fraction 0.5)
ORIFICES = (5.0, 6.5, 8.0)                # in mean grain diameters
PICTURE_ORIFICE = 6.5
WIDTH, PLATE = 16.0, 8.0                  # in.silo-3d's defaults
START = 0.1                               # the rate's fit starts when this fraction drained
# model: (what it is, in.silo-3d's style and plate_kind)
MODELS = {"meso": ("pair_style meso/visco-elastic (no friction), fix meso/ground plate",
                   "meso", "ground"),
          "meso_grains": ("pair_style meso/visco-elastic (no friction), frozen-grain plate",
                          "meso", "grains"),
          "gran_normal": ("gran/hooke, no friction (the meso normal force alone), frozen-grain "
                          "plate", "gran_normal", "grains"),
          "gran": ("gran/hooke/history, friction 0.5, frozen-grain plate", "gran", "grains")}
COLUMNS = ["model", "orifice", "seed", "rate", "phi", "grains", "wall_s"]
GRAIN_VOLUME = np.pi / 6 * np.array([0.8, 1.0]) ** 3     # small, large (diameters De)
SILO_LINE = re.compile(r"^silo: (\d+) grains, orifice diameter (\S+), width (\S+)$", re.M)


def run(model, orifice, seed, workdir, extra=()):
    """One run: its discharge curve (time, small and large grains drained), its dump frames
    (the orifice opening, the end) and the grain count in.silo-3d printed."""
    _, style, plate = MODELS[model]
    log, _ = run_example("silo-3d", workdir, "-var", "style", style, "-var", "plate_kind", plate,
                         "-var", "orifice", f"{orifice * MEAN_DIAMETER:.6g}", "-var", "seed",
                         str(seed), *extra)
    workdir = pathlib.Path(workdir)
    grains = int(SILO_LINE.search(log).group(1))
    curve = np.loadtxt(workdir / f"discharge.{style}.txt")
    return curve, read_dump(workdir / f"silo.{style}.dump"), grains


def discharge_rate(curve, grains):
    """Grain volume per unit time: the slope of a line fitted to the drained volume from the
    moment START of the grains have drained (the flow's start-up left out) to the end."""
    t, volume = curve[:, 0], curve[:, 1:3] @ GRAIN_VOLUME
    steady = curve[:, 1:3].sum(axis=1) >= START * grains
    return float(np.polyfit(t[steady], volume[steady], 1)[0])


def solid_fraction(frame):
    """The settled bed's solid fraction: the grains' volume over the volume they fill above
    the plate (fix wall/reflect holds their centres in [0, W], so the bed is W + d wide; its
    top is the highest grain's top)."""
    above = frame["z"] > PLATE
    kind = frame["type"][above].astype(int) - 1
    d = np.array([0.8, 1.0])[kind]
    height = (frame["z"][above] + 0.5 * d).max() - PLATE
    return float(GRAIN_VOLUME[kind].sum() / ((WIDTH + d.mean()) ** 2 * height))


def points():
    return [(model, orifice) for model in MODELS for orifice in ORIFICES]


def one_run(job):
    model, orifice, seed = job
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        curve, frames, grains = run(model, orifice, seed, tmp)
    return {"model": model, "orifice": orifice, "seed": seed,
            "rate": discharge_rate(curve, grains), "phi": solid_fraction(frames[min(frames)]),
            "grains": grains, "wall_s": time.time() - start}


def beverloo(D, C, k, phi):
    """Beverloo et al. (1961): the volume rate C phi sqrt(g) (D - k d)^(5/2), g = 1."""
    return C * phi * np.clip(D - k * MEAN_DIAMETER, 0.0, None) ** 2.5


def beverloo_fit(rows, model):
    """(C, its 95% half-width, k, its half-width, phi) of one model's runs: a least-squares fit
    of Q over the orifice diameters D (in length units), every seed a point."""
    mine = [r for r in rows if r["model"] == model]
    D = np.array([r["orifice"] * MEAN_DIAMETER for r in mine])
    Q = np.array([r["rate"] for r in mine])
    phi = float(np.mean([r["phi"] for r in mine]))
    (C, k), cov = optimize.curve_fit(lambda d, C, k: beverloo(d, C, k, phi), D, Q, p0=(0.58, 1.5))
    t = stats.t.ppf(0.975, len(Q) - 2) if len(Q) > 2 else math.nan
    half = t * np.sqrt(np.diag(cov))
    return C, half[0], k, half[1], phi


def rates(rows, model, orifice):
    return [r["rate"] for r in rows if r["model"] == model and r["orifice"] == orifice]


def draw_silo(ax, frame, model, orifice, title):
    """A cut through the middle of the silo (|y - W/2| < 1.5): grains by size, and the floors."""
    cut = lambda y: np.abs(y - WIDTH / 2) < 1.5
    grains = (frame["type"] <= 2) & cut(frame["y"])
    colours = np.where(frame["type"][grains] == 1, "tab:orange", "tab:blue")
    sizes = np.where(frame["type"][grains] == 1, 0.8, 1.0)
    ax.scatter(frame["x"][grains], frame["z"][grains], c=colours, s=12 * sizes ** 2, lw=0)
    basin = PLATE - 20
    if MODELS[model][2] == "ground":  # the fixes' virtual points: drawn from their lattice
        hole = 0.5 * orifice * MEAN_DIAMETER
        outside = lambda p: np.hypot(p[:, 0] - WIDTH / 2, p[:, 1] - WIDTH / 2) > hole
        floor = np.vstack([ground_points("z", PLATE, 0.5, (0, 0), (WIDTH, WIDTH), keep=outside),
                           ground_points("z", basin, 0.5, (0, 0), (WIDTH, WIDTH))])
    else:                 # the frozen grains of the plate, and the floor's plane
        frozen = frame["type"] == 3
        floor = np.vstack([np.column_stack([frame["x"][frozen], frame["y"][frozen],
                                            frame["z"][frozen]]),
                           ground_points("z", basin, 0.5, (0, 0), (WIDTH, WIDTH))])
    floor = floor[cut(floor[:, 1])]
    ax.scatter(floor[:, 0], floor[:, 2], c="0.2", s=2, marker="s", lw=0)
    ax.set_title(title, fontsize=8)
    ax.set_xlim(0, WIDTH)
    ax.set_ylim(basin - 1, PLATE + 20)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


COLOURS = {"meso": "tab:red", "meso_grains": "tab:orange", "gran_normal": "tab:blue",
           "gran": "tab:green"}


def draw(rows, out=HERE):
    """discharge.png: each run's rate against the orifice, with its model's Beverloo fit, and
    Q^(2/5) against D, where Beverloo's law is a straight line crossing zero at D = k d."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
    D = np.linspace(min(ORIFICES) * 0.9, max(ORIFICES) * 1.05, 100) * MEAN_DIAMETER
    for style in MODELS:
        mine = [r for r in rows if r["model"] == style]
        if len({r["orifice"] for r in mine}) < 2:
            continue
        x = np.array([r["orifice"] * MEAN_DIAMETER for r in mine])
        q = np.array([r["rate"] for r in mine])
        C, _, k, _, phi = beverloo_fit(rows, style)
        for ax, f in ((left, lambda v: v), (right, lambda v: v ** 0.4)):
            ax.plot(x, f(q), "o", color=COLOURS[style], alpha=0.7,
                    label=f"{style}: C = {C:.2f}, k = {k:.2f}" if ax is left else None)
            ax.plot(D, f(beverloo(D, C, k, phi)), "-", color=COLOURS[style], lw=1)
    left.set_xlabel("orifice diameter D")
    left.set_ylabel("discharge rate Q (grain volume / time)")
    left.legend(fontsize=7)
    right.set_xlabel("orifice diameter D")
    right.set_ylabel("Q^(2/5): Beverloo's law is a line")
    fig.tight_layout()
    fig.savefig(out / "discharge.png", dpi=90)
    plt.close(fig)


def draw_silos(out=HERE):
    """silo.png: one run a model (the first seed, the middle orifice), when the orifice opens
    and when 40% of the grains have drained."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2 * len(MODELS), figsize=(14, 5))
    for n, style in enumerate(MODELS):
        with tempfile.TemporaryDirectory() as tmp:
            _, frames, _ = run(style, PICTURE_ORIFICE, SEEDS[0], tmp)
        for m, step in enumerate(sorted(frames)):
            draw_silo(axes[2 * n + m], frames[step], style, PICTURE_ORIFICE,
                      f"{style}: {'opens' if m == 0 else '40% drained'}")
    fig.tight_layout()
    fig.savefig(out / "silo.png", dpi=80)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    """The silo's section: the rates, the Beverloo fits, and the models against each other."""
    table = ["| model | D / d | seeds | discharge rate Q (mean +- 95%) | solid fraction |",
             "|---|---|---|---|---|"]
    for style, orifice in points():
        q = rates(rows, style, orifice)
        if not q:
            continue
        mean, half = confidence_interval(q)
        phi = np.mean([r["phi"] for r in rows if r["model"] == style and r["orifice"] == orifice])
        table.append(f"| {style} | {orifice:g} | {len(q)} | {mean:.2f} +- {half:.2f} | "
                     f"{phi:.3f} |")
    fits = ["| model | C | k | phi |", "|---|---|---|---|"]
    for style in MODELS:
        if len({r["orifice"] for r in rows if r["model"] == style}) >= 2:
            C, Ch, k, kh, phi = beverloo_fit(rows, style)
            fits.append(f"| {style}: {MODELS[style][0]} | {C:.2f} +- {Ch:.2f} | {k:.2f} +- {kh:.2f} | "
                        f"{phi:.3f} |")

    def against(style, base="meso"):
        parts = []
        for orifice in ORIFICES:
            a, b = rates(rows, style, orifice), rates(rows, base, orifice)
            if a and b:
                diff, half = difference_interval(a, b)
                parts.append(f"{np.mean(a) / np.mean(b):.2f} ({diff:+.2f} +- {half:.2f}) at "
                             f"D = {orifice:g} d")
        return ", ".join(parts)

    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("silo-3d", "python/meso_luciani/studies/silo_3d.py", [
        "## silo-3d: Beverloo's law, four models", "",
        f"`examples/silo-3d/in.silo-3d`: about {int(np.mean([r['grains'] for r in rows]))} "
        "grains of two sizes (De 0.8 and 1.0, half each, mean d = 0.9) settle from a loose "
        f"lattice in a silo {WIDTH:g} wide (`fix wall/reflect` sides) onto a plate with a round "
        "orifice, which then opens; a run stops (`fix halt`) when 40% of the grains have "
        "drained onto a floor 20 below.  Four models: meso on a `fix meso/ground` plate "
        "whose region cuts the orifice out (`meso`), meso on a plate of frozen grains 0.5 "
        "apart (`meso_grains`), and on that plate `gran/hooke` with no friction (the meso "
        "model's normal force alone: K (De - r) and a dashpot, `gran_normal`) and "
        "`gran/hooke/history` with friction 0.5 (`gran`).  Q: the slope of the drained volume "
        f"from {START:.0%} drained to the end; Beverloo's law Q = C phi sqrt(g) "
        "(D - k d)^(5/2) fitted per model (`scipy.optimize.curve_fit`, 95% "
        "intervals), beside the values fitted to real grains, C = 0.58 and k = 1.5 (Beverloo, "
        "Leniger and van de Velde 1961; Nedderman 1992).", "",
        "![silo](../examples/silo-3d/silo.png)", "",
        "![discharge](../examples/silo-3d/discharge.png)", "",
        rerun_line("silo-3d", took, CSV), "",
        *table, "", *fits, "",
        "Each ratio below is one model's rate over another's at each orifice, with the "
        "difference of the rates and its Welch 95% interval:", "",
        f"* The same normal force on the same plate, `gran_normal` over `meso_grains`: "
        f"{against('gran_normal', 'meso_grains')}.",
        f"* The floor alone, `meso` (ground points) over `meso_grains`: "
        f"{against('meso', 'meso_grains')}.",
        f"* Friction alone, `gran` over `gran_normal`: {against('gran', 'gran_normal')}.", ""])


class Silo(CsvStudy):
    name, missing = "silo-3d", True
    csv, columns, text = CSV, COLUMNS, ("model",)
    keys, seed_values = ("model", "orifice"), SEEDS
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return points()

    def run(self, job):
        return one_run(job)

    def report(self, done, total, job, row):
        print(f"{done}/{total} {row['model']} D {row['orifice']:g} d seed {row['seed']}: "
              f"Q {row['rate']:.2f}, phi {row['phi']:.3f}, {row['wall_s']:.0f} s", flush=True)

    def rows(self, results, done, args):
        draw_silos()
        return list(done) + list(results)


STUDY = Silo()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
