# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The angle-of-repose study: what sets the angle of a poured pile in the mesoscopic model.

Piles of in.repose, poured with fix pour onto fix meso/ground and run until at rest (the
criterion of meso_luciani.repose), each point over SEEDS seeds with a 95% Student-t interval:
in 2d and in 3d against size dispersity, ground spacing, K at a fixed damping ratio, Rs and
ambient viscosity (3d with fewer values); beside LAMMPS's gran/hooke/history with
friction 0.5 on the same pour, and the frictionless literature value (Peyneau and Roux 2008:
macroscopic friction 0.1, about 5.7 degrees, for frictionless spheres).

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies repose            # run it all (~20 min)
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies repose --from-csv # redraw, no runs

Writes examples/repose/{repose.csv,repose.png,piles.png} and the repose section of
doc/gallery.md.  Two runs at a time (--jobs).
"""

import csv
import math

import numpy as np


from meso_luciani import repose
from meso_luciani.uncertainty import confidence_interval
from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.studies import scene_folder

from meso_luciani.studies.runner import Study

HERE = scene_folder("repose")

SEEDS = (4767, 5113, 6271, 7919, 8629)
BASE = {2: {"dim": 2, "style": "meso", "grains": 300, "dispersity": 0.2, "spacing": 0.5,
            "K": 3000, "zeta": 0.3, "Rs": 1.0, "ambient": 0.0, "floor": "ground"},
        3: {"dim": 3, "style": "meso", "grains": 800, "dispersity": 0.2, "spacing": 0.5,
            "K": 3000, "zeta": 0.3, "Rs": 1.0, "ambient": 0.0, "floor": "ground"}}
# (variable, values) swept one at a time from the base; "style" gran is the reference.
SWEEPS = {2: [("dispersity", [0.0, 0.1, 0.2, 0.3]), ("spacing", [0.25, 0.5, 0.75, 1.0]),
              ("K", [300, 3000, 30000]), ("Rs", [1.0, 1.1, 1.2, 1.3]),
              ("ambient", [0.0, 0.5, 2.0]), ("floor", ["ground", "grains"]),
              ("style", ["gran"])],
          3: [("dispersity", [0.0, 0.2]), ("spacing", [0.5, 1.0]), ("K", [300, 3000, 30000]),
              ("Rs", [1.0, 1.2]), ("ambient", [0.0, 2.0]), ("style", ["gran"])]}
FRICTIONLESS_LITERATURE = math.degrees(math.atan(0.1))
CSV = HERE / "repose.csv"
COLUMNS = ["dim", "style", "grains", "dispersity", "spacing", "K", "zeta", "Rs", "ambient",
           "floor", "seed", "angle", "slope_a", "slope_b", "apex", "at_rest", "ke_per_grain", "max_move",
           "settle_time", "grains_kept", "wall_s"]
PARAMS = COLUMNS[:11]
TEXT = ("style", "floor")
# The floor a pile stands on: fix meso/ground for meso unless -var floor grains; the frozen
# grains of diameter 1 for gran (in.repose), whatever the row says.


def floor_of(p):
    return p.get("floor", "ground") if p["style"] == "meso" else "grains"


def points(dims=(2, 3)):
    """Every distinct parameter set of the sweeps, each with the sweeps it belongs to."""
    found = {}
    for dim in dims:
        for variable, values in SWEEPS[dim]:
            for value in values:
                p = dict(BASE[dim], **{variable: value})
                found.setdefault(key(p), p)
    return list(found.values())


def one_run(params):
    result = repose.run_pile(params)
    slopes = result["slopes"] + [math.nan] * (2 - len(result["slopes"]))
    return {**params, "angle": result["angle"], "slope_a": slopes[0], "slope_b": slopes[1],
            "apex": result["apex"], "at_rest": int(result["at_rest"]),
            "ke_per_grain": result["ke_per_grain"], "max_move": result["max_move"],
            "settle_time": result["settle_time"], "grains_kept": result["grains"],
            "wall_s": result["wall_s"]}, (result["x"], result["radius"])


def key(row):
    return tuple(floor_of(row) if k == "floor" else row[k] if k in TEXT else float(row[k])
                 for k in PARAMS[:10])


def read_csv(path=CSV):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        row["floor"] = floor_of(row)    # rows from before the floor was a parameter
        for k in COLUMNS:
            if k not in TEXT:
                row[k] = float(row[k])
    return rows


def write_csv(rows, path=CSV):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row[k] for k in COLUMNS})


def summary(rows):
    """{point key: (mean angle, 95% half-width, seeds, seeds at rest, mean wall s)}."""
    groups = {}
    for row in rows:
        groups.setdefault(key(row), []).append(row)
    out = {}
    for k, members in groups.items():
        mean, half = confidence_interval([r["angle"] for r in members])
        out[k] = (mean, half, len(members), int(sum(r["at_rest"] for r in members)),
                  float(np.mean([r["wall_s"] for r in members])))
    return out


def sweep_points(stats, dim, variable, values):
    base = dict(BASE[dim])
    for value in values:
        k = key(dict(base, **{variable: value}))
        if k in stats:
            yield value, stats[k]


PICK_TITLES = ("2d meso, base", "2d gran/hooke/history", "3d meso, base (cut y = 0)",
               "3d gran/hooke/history (cut y = 0)")


def picked():
    """The piles piles.png shows."""
    return [BASE[2], dict(BASE[2], style="gran"), BASE[3], dict(BASE[3], style="gran")]


def draw(rows, shapes, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    stats = summary(rows)
    swept = [(d, v, vals) for d in (2, 3) for v, vals in SWEEPS[d] if v != "style"]
    fig, axes = plt.subplots(1, 5, figsize=(15, 3.4), sharey=True)
    for ax, variable in zip(axes, ("dispersity", "spacing", "K", "Rs", "ambient")):
        for dim, colour in ((2, "tab:red"), (3, "tab:blue")):
            for d, v, values in swept:
                if d != dim or v != variable:
                    continue
                pts = list(sweep_points(stats, dim, variable, values))
                xs = [p[0] for p in pts]
                ax.errorbar(xs, [p[1][0] for p in pts], yerr=[np.nan_to_num(p[1][1]) for p in pts], fmt="o-",
                            color=colour, capsize=3, label=f"meso {dim}d")
            gran = list(sweep_points(stats, dim, "style", ["gran"]))
            if gran:
                ax.axhline(gran[0][1][0], color=colour, ls=":", lw=1,
                           label=f"gran/hooke/history mu 0.5, {dim}d")
        ax.axhline(FRICTIONLESS_LITERATURE, color="0.4", ls="--", lw=1,
                   label="frictionless spheres (Peyneau & Roux 2008)")
        ax.set_xlabel({"dispersity": "size dispersity d (diameters 1 +- d)",
                       "spacing": "ground spacing / grain diameter",
                       "K": "K (damping ratio 0.3 fixed)", "Rs": "Rs = Dv/De",
                       "ambient": "ambient viscosity (fix viscous)"}[variable])
        if variable == "K":
            ax.set_xscale("log")
    axes[0].set_ylabel("angle of repose (degrees), mean +- 95%")
    axes[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "repose.png", dpi=90)
    plt.close(fig)

    picks = [(t, p) for t, p in zip(PICK_TITLES, picked()) if key(p) in shapes]
    if picks:
        fig, axes = plt.subplots(len(picks), 1, figsize=(12, 1.9 * len(picks)))
        for ax, (title, p) in zip(np.atleast_1d(axes), picks):
            x, r = shapes[key(p)]
            up = 1 if p["dim"] == 2 else 2
            keep = np.ones(len(x), bool) if p["dim"] == 2 else np.abs(x[:, 1]) < 0.5
            for (cx, cy), rr in zip(x[keep][:, [0, up]], r[keep]):
                ax.add_patch(plt.Circle((cx, cy), rr, fc="tan", ec="0.3", lw=0.3))
            ax.set_xlim(-45, 45)
            ax.set_ylim(-0.5, 12)
            ax.set_aspect("equal")
            ax.set_title(title, fontsize=8)
            ax.set_yticks([])
        fig.tight_layout()
        fig.savefig(out / "piles.png", dpi=90)
        plt.close(fig)


def shown(value):
    return value if isinstance(value, str) else f"{value:g}"


def gallery_lines(rows, elapsed=None):
    stats = summary(rows)
    table = ["| dim | varied | value | angle (deg, mean +- 95%) | seeds at rest | s per pile |",
             "|---|---|---|---|---|---|"]
    for dim in (2, 3):
        for variable, values in SWEEPS[dim]:
            for value, (mean, half, n, rest, wall) in sweep_points(stats, dim, variable, values):
                label = "gran/hooke/history mu 0.5" if variable == "style" else shown(value)
                table.append(f"| {dim}d | {variable} | {label} | {mean:.1f} +- {half:.1f} | "
                             f"{rest}/{n} | {wall:.0f} |")

    def at(dim, **change):
        return stats.get(key(dict(BASE[dim], **change)), (math.nan,) * 5)

    # Each variable's effect: the spread of its points' means, and whether the extremes' 95%
    # intervals are apart (a difference the seeds resolve).
    effects = []
    for dim in (2, 3):
        for variable, values in SWEEPS[dim]:
            pts = list(sweep_points(stats, dim, variable, values))
            if variable == "style" or len(pts) < 2:
                continue
            low = min(pts, key=lambda p: p[1][0])
            high = max(pts, key=lambda p: p[1][0])
            resolved = high[1][0] - high[1][1] > low[1][0] + low[1][1]
            effects.append((high[1][0] - low[1][0], dim, variable, low, high, resolved))
    effects.sort(reverse=True)
    findings = [f"* {dim}d, {variable}: {low[1][0]:.1f} +- {low[1][1]:.1f} deg at {shown(low[0])}, "
                f"{high[1][0]:.1f} +- {high[1][1]:.1f} deg at {shown(high[0])} "
                f"({'resolved' if resolved else 'within the intervals'})"
                for _, dim, variable, low, high, resolved in effects]
    headlines = []
    for dim in (2, 3):
        largest = next((e for e in effects if e[5] and e[1] == dim), None)
        headlines.append(f"{dim}d: {largest[2]}, {largest[3][1][0]:.1f} to "
                         f"{largest[4][1][0]:.1f} deg" if largest else
                         f"{dim}d: no variable beyond the seeds' intervals")
    headline = ("**What sets the angle (the largest effect the seeds resolve): " +
                "; ".join(headlines) + ".**  A pile that creeps slower than 0.001 d per time "
                "unit passes the rest criterion: under strong ambient damping (fix viscous 2) "
                "an arrested heap and a very slow creep look alike over 10 time units.")
    base2, base3 = at(2), at(3)
    gran2, gran3 = at(2, style="gran"), at(3, style="gran")
    findings += [
        f"* Base piles: {base2[0]:.1f} +- {base2[1]:.1f} deg in 2d, {base3[0]:.1f} +- "
        f"{base3[1]:.1f} deg in 3d; the frictionless literature value is "
        f"{FRICTIONLESS_LITERATURE:.1f} deg.",
        f"* LAMMPS's frictional reference: {gran2[0]:.1f} +- {gran2[1]:.1f} deg in 2d "
        f"({gran2[3]}/{gran2[2]} at rest), {gran3[0]:.1f} +- {gran3[1]:.1f} deg in 3d "
        f"({gran3[3]}/{gran3[2]} at rest)."]
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("repose", "python/meso_luciani/studies/repose.py", [
        "## repose: what sets the angle of a pile", "",
        "Piles poured with LAMMPS's `fix pour` (diameters uniform in 1 +- d, `pair_style "
        "meso/visco-elastic size radius`) from a narrow opening onto `fix meso/ground`, run "
        "until at rest: kinetic energy per grain below 1e-6 m g d and no grain moving more "
        "than 0.01 d over the last 10 time units (`meso_luciani.repose`).  The angle is fitted "
        "to the free surface between 20% and 80% of the apex height (both flanks in 2d, the "
        "radial profile in 3d).  Each point: 5 seeds, mean with its 95% Student-t interval.  "
        "Base: 2d 300 grains (3d 800), d = 0.2, ground spacing 0.5, K = 3000, damping ratio "
        "0.3, Rs = 1, no ambient viscosity.  Beside it: LAMMPS's `gran/hooke/history` "
        "(friction 0.5, same K and normal damping, `fix nve/sphere`) on the same pour, on a "
        "floor of frozen grains of diameter 1 side by side (not `fix wall/gran`: on it the "
        "spheres roll away); the floor row puts the meso piles on that same floor, which "
        "tells the floor's share of the gap from the friction's; and the frictionless "
        "literature value "
        f"{FRICTIONLESS_LITERATURE:.1f} deg (macroscopic friction 0.1 of frictionless spheres, "
        "Peyneau and Roux, Phys. Rev. E 78, 011307, 2008).", "",
        "![repose](../examples/repose/repose.png)", "",
        "![piles](../examples/repose/piles.png)", "",
        rerun_line("repose", took, CSV), "",
        *table, "",
        headline, "", "Each variable, from its lowest to its highest mean angle (largest effect "
        "first):", "", *findings, ""])


def committed(done):
    """The rows of `done`: [] without --missing, read()'s (rows, shapes) with it."""
    return done[0] if isinstance(done, tuple) else done


class Repose(Study):
    """Its rows are (the piles' rows, the shapes of the piles piles.png draws: none from the
    CSV)."""
    name, missing, seeds, processes = "repose", True, len(SEEDS), True

    def options(self, parser):
        parser.add_argument("--dims", default="2,3")

    def jobs(self, args, done):
        """Every point of the sweeps over the seeds, except the (point, seed) pairs in `done`
        (under --missing: what read() gives, the committed rows and no shapes)."""
        skip = {(key(r), int(r["seed"])) for r in committed(done)}
        dims = tuple(int(d) for d in args.dims.split(","))
        return [dict(p, seed=s) for p in points(dims) for s in SEEDS[:args.seeds]
                if (key(p), s) not in skip]

    def run(self, params):
        return one_run(params)

    def report(self, done, total, params, result):
        row = result[0]
        print(f"{done}/{total} {row['dim']}d {row['style']} disp {row['dispersity']} "
              f"spacing {row['spacing']} K {row['K']} Rs {row['Rs']} ambient {row['ambient']} "
              f"floor {floor_of(row)} "
              f"seed {row['seed']}: {row['angle']:.2f} deg, at rest {row['at_rest']}", flush=True)

    def rows(self, results, done, args):
        """The rows, and the drawn piles' shapes: their first seed's, run again where this
        run did not make them."""
        shapes = {key(row): shape for row, shape in results if row["seed"] == SEEDS[0]}
        for params in picked():
            if key(params) not in shapes:
                pile = repose.run_pile(dict(params, seed=SEEDS[0]))
                shapes[key(params)] = (pile["x"], pile["radius"])
        return list(committed(done)) + [row for row, _ in results], shapes

    def read(self):
        return read_csv(), {}

    def write(self, rows):
        write_csv(rows[0])

    def draw(self, rows):
        draw(*rows)   # piles.png only with the runs' shapes

    def section(self, rows, elapsed):
        return gallery_lines(rows[0], elapsed)


STUDY = Repose()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
