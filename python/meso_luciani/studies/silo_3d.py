# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The 3D silo, meso against LAMMPS's gran/hooke/history: runs in.silo-3d for both styles and
several seeds, measures the discharge rate, and draws the discharge curves and the silo with
its floors.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies silo-3d [--short] [--seeds N]

Writes examples/silo-3d/{discharge.png,silo.png} and the silo section of doc/gallery.md (also
made by doc/figures/gallery.py).  Full: 3 seeds x 2 styles, about 2 minutes on 2 cores.
"""

import pathlib
import subprocess
import tempfile

import numpy as np

from meso_luciani.readers import read_dump
from meso_luciani.docs import section
from meso_luciani.ground import ground_points
from meso_luciani.studies import lammps, scene_folder
from meso_luciani.studies.runner import Study
from meso_luciani.uncertainty import confidence_interval

HERE = scene_folder("silo-3d")

WIDTH, PLATE, HOLE = 10.0, 8.0, 1.8          # in.silo-3d's defaults
SHORT = ["-var", "grains", "150", "-var", "fill", "6000", "-var", "drain", "4000"]
STYLES = {"meso": "pair_style meso/visco-elastic, fix meso/ground floors (no friction)",
          "gran": "pair_style gran/hooke/history (friction 0.5), frozen-grain floor"}


def run(style, seed, workdir, short=False):
    """One run: (time, grains drained) from its fix print file, and its dump frames."""
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    command, env = lammps()
    cmd = [*command, "-in", str(HERE / "in.silo-3d"), "-var", "style", style,
           "-var", "seed", str(seed), "-log", "log.lammps", "-screen", "none", "-nocite",
           *(SHORT if short else [])]
    subprocess.run(cmd, cwd=workdir, check=True, env=env)
    curve = np.loadtxt(workdir / f"discharge.{style}.txt")
    log = (workdir / "log.lammps").read_text()
    return curve, read_dump(workdir / f"silo.{style}.dump"), log


GRAIN_VOLUME = np.pi / 6 * np.array([0.8, 1.0]) ** 3     # small, large (diameters De)


def discharge_rate(curve):
    """Grain volume per unit time: the slope of a straight-line fit, over the last three
    quarters of the drain (the first quarter is the start-up of the flow), of the volume of the
    grains drained."""
    t, volume = curve[:, 0], curve[:, 1:3] @ GRAIN_VOLUME
    steady = t >= 0.25 * t[-1]
    return np.polyfit(t[steady], volume[steady], 1)[0]


def beverloo(frame):
    """Beverloo et al. (1961): a volume rate C phi sqrt(g) (D - k d)^(5/2), with C = 0.58,
    k = 1.5, the orifice diameter D, the grains' mean diameter d, and the solid fraction phi
    of the packing above the plate at the start of the drain (from the dump: the grains'
    volume over the volume they fill; fix wall/reflect holds their centres in [0, W], so the
    packing is W + d wide).  Returns (rate, phi)."""
    above = frame["z"] > PLATE
    kind = frame["type"][above].astype(int) - 1
    d = np.array([0.8, 1.0])[kind].mean()
    height = frame["z"][above].max() + 0.5 - (PLATE + 0.0)
    phi = GRAIN_VOLUME[kind].sum() / ((WIDTH + d) ** 2 * height)
    return 0.58 * phi * (2 * HOLE - 1.5 * d) ** 2.5, phi


def draw_silo(ax, frame, style, title):
    """A cut through the middle of the silo (|y - W/2| < 1.5): grains by size, and the floors."""
    cut = lambda y: np.abs(y - WIDTH / 2) < 1.5
    grains = (frame["type"] <= 2) & cut(frame["y"])
    colours = np.where(frame["type"][grains] == 1, "tab:orange", "tab:blue")
    sizes = np.where(frame["type"][grains] == 1, 0.8, 1.0)
    ax.scatter(frame["x"][grains], frame["z"][grains], c=colours, s=30 * sizes ** 2, lw=0)
    if style == "meso":   # the floors are the fixes' virtual points: drawn from their lattice
        outside = lambda p: np.hypot(p[:, 0] - WIDTH / 2, p[:, 1] - WIDTH / 2) > HOLE
        floor = np.vstack([ground_points("z", PLATE, 0.5, (0, 0), (WIDTH, WIDTH), keep=outside),
                           ground_points("z", 0.0, 0.5, (0, 0), (WIDTH, WIDTH))])
    else:                 # the frozen grains of the plate, and fix wall/gran's plane z = 0
        frozen = frame["type"] == 3
        floor = np.vstack([np.column_stack([frame["x"][frozen], frame["y"][frozen],
                                            frame["z"][frozen]]),
                           ground_points("z", 0.0, 0.5, (0, 0), (WIDTH, WIDTH))])
    floor = floor[cut(floor[:, 1])]
    ax.scatter(floor[:, 0], floor[:, 2], c="0.2", s=3, marker="s", lw=0)
    ax.set_title(title, fontsize=9)
    ax.set_xlim(0, WIDTH)
    ax.set_ylim(-1, 26)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def draw(results, out):
    """The discharge curves of every run, and each style's first run at the orifice's opening
    and at the end of the drain."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for style, colour in (("meso", "tab:red"), ("gran", "tab:green")):
        for k, (curve, _) in enumerate(results[style]):
            ax.plot(curve[:, 0], curve[:, 1:3] @ GRAIN_VOLUME, color=colour, alpha=0.8,
                    label=STYLES[style] if k == 0 else None)
    ax.set_xlabel("time since the orifice opened (lj time)")
    ax.set_ylabel("volume of grains drained below the plate")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "discharge.png", dpi=100)
    plt.close(fig)
    fig, axes = plt.subplots(1, 4, figsize=(9, 6))
    for n, style in enumerate(STYLES):
        frames = results[style][0][1]
        for m, step in enumerate(sorted(frames)):
            draw_silo(axes[2 * n + m], frames[step], style,
                      f"{style}: {'orifice opens' if m == 0 else 'end of drain'}")
    fig.tight_layout()
    fig.savefig(out / "silo.png", dpi=100)
    plt.close(fig)


def gallery_lines(results, short=False):
    """The silo's section: each style's discharge rate over its seeds, beside Beverloo's."""
    rows, measured, expected = [], {}, {}
    for style in STYLES:
        rates = [discharge_rate(curve) for curve, _ in results[style]]
        predicted = [beverloo(frames[min(frames)]) for _, frames in results[style]]
        mean, half = confidence_interval(rates)
        measured[style] = mean
        expected[style] = np.mean([p[0] for p in predicted])
        rows.append(f"| {style} | {STYLES[style]} | {len(rates)} | {mean:.2f} +- {half:.2f} | "
                    f"{np.mean([p[1] for p in predicted]):.3f} | {expected[style]:.2f} |")
    against = "; ".join(f"{style} {measured[style] / expected[style]:.2f}" for style in STYLES)
    mode = " (short mode)" if short else ""
    return section("silo-3d", "python/meso_luciani/studies/silo_3d.py", [
            "## silo-3d", "",
            "A 3D silo of two grain sizes (De 0.8 and 1.0 in the meso model) poured with "
            "`fix pour` onto a plate with a round orifice (radius 1.8, a `fix meso/ground ... "
            "region`), drained onto a second floor; beside it the same scene in LAMMPS's "
            "`gran/hooke/history` with friction 0.5.  The floors are drawn from their lattice "
            "(`meso_luciani.ground.ground_points`): `dump image` cannot show the virtual points.",
            "", "![silo](../examples/silo-3d/silo.png)", "",
            "![discharge](../examples/silo-3d/discharge.png)", "",
            f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies silo-3d`{mode}; "
            "the scene alone: `build/lmp-meso -in examples/silo-3d/in.silo-3d [-var style gran]`.",
            "",
            "| style | model | seeds | discharge rate (grain volume / time, mean +- 95%) | "
            "solid fraction phi | Beverloo C phi sqrt(g) (D - 1.5 d)^2.5 |",
            "|---|---|---|---|---|---|", *rows, "",
            f"The frictionless meso grains drain {measured['meso'] / measured['gran']:.2f} times "
            "as fast as the frictional gran grains.  Measured over Beverloo's rate (C = 0.58, "
            f"k = 1.5, fitted to real frictional grains): {against}.", ""])


class Silo(Study):
    """Its rows are each style's runs, (discharge curve, dump frames) a seed; it keeps no CSV,
    so its section comes from its runs (a few minutes)."""
    name = "silo-3d"

    def options(self, parser):
        parser.add_argument("--short", action="store_true",
                            help="150 grains of each size, short runs")
        parser.add_argument("--seeds", type=int, default=None,
                            help="seeds per style (3; short: 1)")
        parser.add_argument("--out", default=str(HERE), help="where the pictures go")

    def jobs(self, args, done):
        seeds = args.seeds or (1 if args.short else 3)
        return [(style, 4767548 + 1000 * k) for style in STYLES for k in range(seeds)]

    def run(self, job):
        style, seed = job
        with tempfile.TemporaryDirectory() as tmp:
            curve, frames, _ = run(style, seed, pathlib.Path(tmp) / f"{style}{seed}",
                                   self.args.short)
        return curve, frames

    def rows(self, results, done, args):
        by_style = {style: [] for style in STYLES}
        for (style, _), result in zip(self.jobs(args, done), results):
            by_style[style].append(result)
        return by_style

    def read(self):
        raise SystemExit("silo-3d keeps no CSV: its section comes from its runs")

    def write(self, rows):
        pass

    def draw(self, rows):
        draw(rows, pathlib.Path(self.args.out))

    def section(self, rows, elapsed):
        return gallery_lines(rows, self.args.short)

    def gallery_section(self):
        return self.rerun_section()


STUDY = Silo()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
