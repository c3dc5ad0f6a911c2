# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The behaviour map remeasured (issue 17): the (K, Rs) plane at a fixed damping ratio, each
cell a poured pile classified from what it does, over seeds.

Why a fixed damping ratio: the paper's map varies K as the "material" at a medium Z.  With Z
fixed, the damping ratio Z / (2 sqrt(K m/2)) falls from 0.4 to 0.01 across the K axis (the old
map, examples/behaviour-map), so the stiff cells are nearly undamped and bounce apart: the map
would show restitution, not stiffness.  Holding zeta = 0.3 (Z grows as sqrt(K)) keeps every
cell's contacts alike, and K then means what the paper says of it: how hard the grains are
against their weight (K d / m g, from 30 to 30000 here).

Each cell (examples/repose/in.repose, 2d, 120 grains, size dispersity 0.2, ground K 3000):
  * pour, then settle up to 150 time units: at rest by meso_luciani.repose's criterion or not,
    the angle, the creep rate (the apex's fall per time over the last 10) and the spreading rate
    (slope of the half-width against time over the settling);
  * the squeeze: 1 - median of D / (R_i + R_j) over touching grains (how far the weight presses
    soft grains into each other; the strain under the pile's own load, its compressibility);
  * tilt: gravity turned by 0.25 degree per time unit until the grains' mean speed along the
    ground exceeds 0.05: the yield tilt (NaN: holds to 45 degrees).
And per K (in.compression, 3 seeds): the bulk modulus B of a periodic packing of the same
grains compressed by 1%, against the weight the grains carry (B d / m g).
Zones (THRESHOLDS, the only thresholds; their sensitivity is reported):
  * granular (A3): at rest and yields only beyond YIELD_MIN;
  * creamy (B): not at rest, but creeps slower than CREEP and holds a tilt beyond YIELD_MIN;
  * fluid (A): the rest (yields at once, or flows);
  and compressible (A1, B1) when the squeeze is SQUEEZE or more, incompressible (A2, B2) below.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies material-map            # ~15 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies material-map --from-csv # redraw

Writes examples/material-map/{material-map.csv,material-map.png} and the material-map section of
doc/gallery.md.
"""

import csv
import math
import re
import subprocess
import tempfile

import numpy as np
from scipy import stats
from scipy.spatial import cKDTree


from meso_luciani import repose
from meso_luciani.uncertainty import confidence_interval
from meso_luciani.docs import run_time, section, write_rows
from meso_luciani.studies import lammps, scene_folder

from meso_luciani.studies.runner import Study, run_jobs

HERE = scene_folder("material-map")

K_VALUES = [float(f"{k:.4g}") for k in np.geomspace(30, 30000, 8)]
RS_VALUES = [float(f"{r:.3g}") for r in np.linspace(1.0, 1.7, 8)]
SEEDS = (4767, 5113, 6271)
CELL = {"dim": 2, "grains": 120, "pour_time": 60, "dispersity": 0.2, "spacing": 0.5,
        "zeta": 0.3, "ground_K": 3000, "top": 16}
MAX_SETTLE = 150.0
THRESHOLDS = {"YIELD_MIN": 2.0, "CREEP": 0.01, "SQUEEZE": 0.03,
              "REST_ENERGY": repose.REST_ENERGY, "REST_MOVE": repose.REST_MOVE}
CSV = HERE / "material-map.csv"
COMPRESSION_CSV = HERE / "compression.csv"
COMPRESSION_COLUMNS = ["K", "seed", "bulk_modulus"]
COLUMNS = ["K", "Rs", "seed", "at_rest", "ke_per_grain", "max_move", "angle", "creep_rate",
           "spread_rate", "squeeze", "yield_tilt", "grains", "wall_s"]
COLOURS = {"A1": "#9ecae1", "A2": "#3182bd", "A3": "#e6550d", "B1": "#c7e9c0", "B2": "#31a354"}


def squeeze(x, radius):
    pairs = cKDTree(x).query_pairs(2.0 * radius.max(), output_type="ndarray")
    if len(pairs) == 0:
        return 0.0
    ratio = (np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1) /
             (radius[pairs[:, 0]] + radius[pairs[:, 1]]))
    touching = ratio[ratio < 1.0]
    return float(1.0 - np.median(touching)) if len(touching) else 0.0


def one_cell(args, open_lammps=None):
    """One pile of the map at (K, Rs, seed); `open_lammps(args)` opens LAMMPS (tests: their lane's
    LAMMPS), else repose.run_pile's."""
    K, Rs, seed = args
    tilt = {}

    def probe(lmp, result):
        tilt["yield"] = repose.tilt_yield(lmp)

    pile = repose.run_pile(dict(CELL, K=K, Rs=Rs, seed=seed), max_settle=MAX_SETTLE, probe=probe,
                           open_lammps=open_lammps)
    return {"K": K, "Rs": Rs, "seed": seed, "at_rest": int(pile["at_rest"]),
            "ke_per_grain": pile["ke_per_grain"], "max_move": pile["max_move"],
            "angle": pile["angle"], "creep_rate": pile["creep_rate"],
            "spread_rate": pile["spread_rate"], "squeeze": squeeze(pile["x"], pile["radius"]),
            "yield_tilt": tilt["yield"], "grains": pile["grains"], "wall_s": pile["wall_s"]}


def bulk_modulus(K, seed):
    """B of in.compression at stiffness K."""
    command, env = lammps()
    with tempfile.TemporaryDirectory() as tmp:
        result = subprocess.run(command + ["-in", str(HERE / "in.compression"), "-var", "K",
                                           str(K), "-var", "seed", str(seed), "-log", "none",
                                           "-nocite"], cwd=tmp, capture_output=True, text=True,
                                env=env)
    modulus = parse_bulk_modulus(result.stdout)
    if result.returncode != 0 or modulus is None:
        raise RuntimeError(f"in.compression K {K}: {result.stdout[-1500:]}{result.stderr[-500:]}")
    return modulus


def parse_bulk_modulus(output):
    """The B that in.compression prints, or None."""
    found = re.search(r"^bulk modulus (\S+)", output, re.M)
    return float(found.group(1)) if found else None


def compression_rows(seeds, jobs):
    runs = [(K, s) for K in K_VALUES for s in seeds]
    moduli = run_jobs(lambda run: bulk_modulus(*run), runs, jobs)
    return [{"K": K, "seed": s, "bulk_modulus": B} for (K, s), B in zip(runs, moduli)]


def classify(row, t=THRESHOLDS):
    """The zone of one pile from its measurements (rules in the module docstring)."""
    at_rest = row["ke_per_grain"] < t["REST_ENERGY"] and row["max_move"] < t["REST_MOVE"]
    holds = not (row["yield_tilt"] < t["YIELD_MIN"])    # NaN: held to the largest tilt
    compressible = row["squeeze"] >= t["SQUEEZE"]
    if at_rest and holds:
        return "A3"
    if not at_rest and holds and abs(row["creep_rate"]) < t["CREEP"]:
        return "B1" if compressible else "B2"
    return "A1" if compressible else "A2"


def cell_zones(rows, t=THRESHOLDS):
    """{(K, Rs): zone} by majority over the seeds (ties: the first seed's)."""
    by_cell = {}
    for row in rows:
        by_cell.setdefault((row["K"], row["Rs"]), []).append(classify(row, t))
    return {cell: max(zones, key=lambda z: (zones.count(z), -zones.index(z)))
            for cell, zones in by_cell.items()}


def sensitivity(rows):
    """[(threshold, factor, cells whose zone changes, {(from, to): count})]."""
    base = cell_zones(rows)
    out = []
    for name in THRESHOLDS:
        for factor in (0.5, 2.0):
            changed = cell_zones(rows, dict(THRESHOLDS, **{name: THRESHOLDS[name] * factor}))
            moves = {}
            for cell, zone in changed.items():
                if zone != base[cell]:
                    moves[(base[cell], zone)] = moves.get((base[cell], zone), 0) + 1
            out.append((name, factor, sum(moves.values()), moves))
    return out


def read_csv(path=CSV):
    with open(path) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def write_csv(rows, path=CSV):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS)
        writer.writeheader()
        writer.writerows({k: row[k] for k in COLUMNS} for row in rows)


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    zones = cell_zones(rows)
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.8))
    for (K, Rs), zone in zones.items():
        axes[0].scatter(K, Rs, s=260, marker="s", color=COLOURS[zone])
        axes[0].annotate(zone, (K, Rs), ha="center", va="center", fontsize=6)
    axes[0].set_xscale("log")
    axes[0].set_xlabel("K (damping ratio 0.3)")
    axes[0].set_ylabel("Rs = Dv/De")
    axes[0].set_title("zone (majority of 3 seeds)", fontsize=8)
    for ax, name, label in ((axes[1], "angle", "angle at the end of settling (deg)"),
                            (axes[2], "yield_tilt", "yield tilt (deg; 45: held)"),
                            (axes[3], "squeeze", "squeeze 1 - median D/(R_i+R_j)")):
        for Rs in RS_VALUES[::2]:
            means = []
            for K in K_VALUES:
                values = [r[name] if math.isfinite(r[name]) else 45.0 for r in rows
                          if r["K"] == K and r["Rs"] == Rs]
                means.append(confidence_interval(values))
            ax.errorbar(K_VALUES, [m[0] for m in means], yerr=[np.nan_to_num(m[1]) for m in means],
                        fmt="o-", capsize=2, label=f"Rs {Rs:g}")
        ax.set_xscale("log")
        ax.set_xlabel("K")
        ax.set_ylabel(label, fontsize=8)
    axes[1].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "material-map.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, elapsed=None, moduli=()):
    zones = cell_zones(rows)
    header = "| Rs \\ K | " + " | ".join(f"{k:g}" for k in K_VALUES) + " |"
    grid = [header, "|---" * (len(K_VALUES) + 1) + "|"]
    for Rs in RS_VALUES[::-1]:
        grid.append(f"| {Rs:g} | " + " | ".join(zones[(K, Rs)] for K in K_VALUES) + " |")
    sens = ["| threshold | value | x0.5: cells changed | x2: cells changed | moves |",
            "|---|---|---|---|---|"]
    by_name = {}
    for name, factor, count, moves in sensitivity(rows):
        by_name.setdefault(name, {})[factor] = (count, moves)
    for name, both in by_name.items():
        moves = "; ".join(f"{a}->{b} {n}" for f in (0.5, 2.0) for (a, b), n in both[f][1].items())
        sens.append(f"| {name} | {THRESHOLDS[name]:g} | {both[0.5][0]} | {both[2.0][0]} | "
                    f"{moves or 'none'} |")
    granular = [c for c, z in zones.items() if z == "A3"]
    fluid = [c for c, z in zones.items() if z.startswith("A") and z != "A3"]
    creamy = [c for c, z in zones.items() if z.startswith("B")]
    compressible = [c for c, z in zones.items() if z in ("A1", "B1")]

    def span(cells, axis):
        values = sorted({c[axis] for c in cells})
        return f"{values[0]:g} to {values[-1]:g}" if values else "none"

    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    creamy_by_rs = [sum(1 for K in K_VALUES if zones[(K, Rs)].startswith("B")) for Rs in RS_VALUES]
    rises = stats.spearmanr(RS_VALUES, creamy_by_rs)[0] if len(set(creamy_by_rs)) > 1 else 0.0
    low_k = K_VALUES[:2]
    squeezed = [float(np.mean([r["squeeze"] for r in rows if r["K"] == K])) for K in K_VALUES]
    # B d / (m g): the bulk modulus against the weight of one grain per diameter (m = g = d = 1)
    by_k = {K: confidence_interval([m["bulk_modulus"] for m in moduli if m["K"] == K])
            for K in K_VALUES} if moduli else {}
    bulk = ("; the bulk modulus of a compressed packing (in.compression, 3 seeds) B d / m g = " +
            ", ".join(f"{by_k[K][0]:.3g} +- {by_k[K][1]:.2g}" for K in K_VALUES) +
            f" along K, B / K = {np.mean([by_k[K][0] / K for K in K_VALUES]):.2f}: linear springs, "
            "so the grains are compressible exactly where K is small against their weight"
            if by_k else "")
    claims = [
        ("granular at high K and low Rs", zones[(K_VALUES[-1], RS_VALUES[0])] == "A3",
         f"the cell K {K_VALUES[-1]:g}, Rs {RS_VALUES[0]:g} is {zones[(K_VALUES[-1], RS_VALUES[0])]}; "
         f"granular cells span K {span(granular, 0)} and Rs {span(granular, 1)}, so low K is "
         "granular too"),
        ("fluid at low K", any(zones[(K, Rs)] in ("A1", "A2") for K in low_k for Rs in RS_VALUES),
         f"fluid cells: {len(fluid)} (K {span(fluid, 0)}, Rs {span(fluid, 1)})"),
        ("creamy as Rs grows", rises > 0.5,
         f"creamy cells per Rs row, Rs {RS_VALUES[0]:g} to {RS_VALUES[-1]:g}: "
         f"{', '.join(map(str, creamy_by_rs))} (Spearman {rises:.2f}); creamy cells span K "
         f"{span(creamy, 0)}"),
        ("compressible at low K", squeezed[0] >= THRESHOLDS["SQUEEZE"] > squeezed[-1],
         "the squeeze under the pile's weight (all Rs), K " +
         ", ".join(f"{k:g}: {q:.3f}" for k, q in zip(K_VALUES, squeezed)) +
         f" (threshold {THRESHOLDS['SQUEEZE']:g}); the zones A1 and B1 need a fluid or creamy "
         f"cell too, and there are {len(compressible)}" + bulk)]
    verdict = [f"* The paper: {claim}.  Measured: {'holds' if holds else 'does not hold'}; "
               f"{detail}." for claim, holds, detail in claims]
    return section("material-map", "python/meso_luciani/studies/material_map.py", [
        "## material-map: the behaviour map remeasured at a fixed damping ratio", "",
        "The (K, Rs) plane of the paper's Figure 13 with the damping ratio held at 0.3 (Z grows "
        "as sqrt(K); at a fixed Z the stiff cells of `behaviour-map` are nearly undamped).  "
        f"{len(K_VALUES)} x {len(RS_VALUES)} cells, {len(SEEDS)} seeds each: a 2d pile of 120 "
        "grains (size dispersity 0.2, `size radius`) poured onto a stiff ground (K 3000), "
        "settled up to 150 time units, then tilted at 0.25 degree per time unit.  Each cell is "
        "classified from what its piles do: at rest or not (`meso_luciani.repose`'s criterion), "
        "the creep rate, the yield tilt and the squeeze under the pile's weight (rules: "
        "`python/meso_luciani/studies/material_map.py`).  The zone is the seeds' majority.", "",
        "![material map](../examples/material-map/material-map.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies material-map` ({took}; "
        "`--from-csv` redraws from `examples/material-map/material-map.csv`).", "",
        *grid, "", "Against the paper's Figure 13 as its text describes it (section 5.1.8), "
        "claim by claim:", "", *verdict, "",
        "How each zone boundary depends on each threshold (cells whose zone changes when the "
        "threshold is halved or doubled; the rest criterion's two thresholds are applied again "
        "to each pile's last stretch):", "", *sens, ""])


class MaterialMap(Study):
    """Its rows are (the cells' rows, the bulk moduli of in.compression)."""
    name, seeds, processes = "material-map", len(SEEDS), True

    def options(self, parser):
        parser.add_argument("--compression", action="store_true",
                            help="with --from-csv: measure the bulk moduli again (a minute)")

    def jobs(self, args, done):
        seeds = SEEDS[:args.seeds]
        return ([("cell", (K, Rs, s)) for K in K_VALUES for Rs in RS_VALUES for s in seeds] +
                [("compression", (K, s)) for K in K_VALUES for s in seeds])

    def run(self, job):
        kind, point = job
        return one_cell(point) if kind == "cell" else bulk_modulus(*point)

    def report(self, done, total, job, row):
        if job[0] == "cell":
            print(f"{done}/{total} K {row['K']:g} Rs {row['Rs']:g} seed {row['seed']}: "
                  f"{classify(row)} (rest {row['at_rest']}, angle {row['angle']:.1f}, yield "
                  f"{row['yield_tilt']:.1f}, squeeze {row['squeeze']:.3f})", flush=True)
        else:
            print(f"{done}/{total} K {job[1][0]:g} seed {job[1][1]}: bulk modulus {row:.3g}",
                  flush=True)

    def rows(self, results, done, args):
        jobs = self.jobs(args, done)
        cells = [r for (kind, _), r in zip(jobs, results) if kind == "cell"]
        moduli = [{"K": K, "seed": s, "bulk_modulus": B}
                  for (kind, (K, s)), B in zip(jobs, results) if kind == "compression"]
        return cells, moduli

    def read(self):
        return read_csv(), read_csv(COMPRESSION_CSV) if COMPRESSION_CSV.exists() else []

    def write(self, rows):
        write_csv(rows[0])
        write_rows(COMPRESSION_CSV, COMPRESSION_COLUMNS, rows[1])

    def redraw(self, rows, args):
        if not args.compression:
            return rows
        moduli = compression_rows(SEEDS[:args.seeds], args.jobs)   # the moduli alone again
        write_rows(COMPRESSION_CSV, COMPRESSION_COLUMNS, moduli)
        return rows[0], moduli

    def draw(self, rows):
        draw(rows[0])

    def section(self, rows, elapsed):
        return gallery_lines(rows[0], elapsed, rows[1])


STUDY = MaterialMap()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
