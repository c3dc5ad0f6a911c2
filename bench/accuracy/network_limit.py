#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The contact network's dt_c against the largest stable dt of a dense polydisperse bed that flows.

The lattices of unittest/python/test_network_timestep.py keep their contacts; a flowing bed
makes and breaks them, and its fastest mode moves from cluster to cluster.  The scene: a 2d
bed of about N grains of diameters 0.8 - 1.2 (`size radius`, one type, masses from the diameters),
K = 2000, De = 1 (contact at R_i + R_j), dashpots Z = 10 to Dv (1: in proportion to the
springs; 1.2: viscous links beyond contact, not in proportion), on a floor of frozen grains
0.5 apart, periodic along the slope.  Dropped from a jittered lattice and settled at dt = 0.1 two-body dt_c,
then tilted: gravity at 15 degrees to the floor, where these frictionless grains flow.

Measured per seed and Dv:
- the advice: the network dt_c that the pair style prints at the start of the flow, and how
  often it moved by more than 10% during it (checked every 500 steps, dtcheck warn every 500:
  a line is printed again only then);
- the limit: the largest dt (bisected, 8 halvings between 0.2 and 3 times the first advice)
  at which the flow stays stable over the same time: no atom lost, and the bed's kinetic
  energy and the largest kinetic energy of one grain finite and at most 10 times the largest
  they reach at dt = 0.1 two-body dt_c.  (The bed's energy alone would pass a grain that
  rattles in a floor dimple with a growing amplitude until it jumps out.)

Run:  PYTHONPATH=python /usr/bin/python3 bench/accuracy/network_limit.py [OUTDIR]
      [--seeds 1 2 3] [--grains 600] [--time 20]
Writes OUTDIR/network_limit.csv and network_limit.md (default build/bench/accuracy); about
3 minutes on 2 cores with the defaults.  The table is the one of doc/pair_meso_visco_elastic.rst.
"""

import argparse
import csv
import math
import pathlib
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy import stats

from meso_luciani.studies import lammps
from meso_luciani.timestep import critical_timestep

ROOT = pathlib.Path(__file__).resolve().parents[2]
K, Z, DE = 2000.0, 10.0, 1.0
LIGHTEST = math.pi / 6 * 0.8 ** 3   # set diameter: a sphere of diameter 0.8, density 1
TWO_BODY = critical_timestep(K, Z, 0.5 * LIGHTEST)
SETTLE_DT = 0.1 * TWO_BODY


# Both inputs': a 2d bed of spheres, periodic along the slope, every contact seen.
PREAMBLE = """units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p f p
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
"""


def bed(seed, grains, dv, workdir):
    """Pour and settle one bed; writes bed.data.  Returns the log."""
    width = int(math.sqrt(grains) * 1.6)
    rows = int(math.ceil(grains / (width / 1.3)))   # a jittered square lattice 1.3 apart
    script = PREAMBLE + f"""region box block 0 {width} -1 {rows * 1.3 + 20} -0.5 0.5 units box
create_box 2 box
lattice sq 4.0
region floor block 0 {width} -0.1 0.1 -0.5 0.5 units box
create_atoms 2 region floor
set type 2 diameter 0.5
lattice sq {1 / 1.3 ** 2}
region fill block 0.3 {width - 0.9} 1 {rows * 1.3 + 1} -0.5 0.5 units box
create_atoms 1 region fill
group grains type 1
displace_atoms grains random 0.03 0.03 0 {seed} units box
variable d atom 0.8+0.4*random(0,1,{seed + 17})
set type 1 diameter v_d
set type 1 density 1.0
pair_style meso/visco-elastic size radius dtcheck no
pair_coeff * * {K} {DE} {Z} {dv}
fix fall grains nve
fix down grains gravity 1 vector 0 -1 0
fix flat all enforce2d
timestep {SETTLE_DT}
run {int(30.0 / SETTLE_DT)}
write_data bed.data nocoeff
"""
    return run(script, workdir)


def flow(dt, steps, dv, workdir, every=500):
    """STEPS steps of flow from bed.data at dt; returns (log, thermo rows [step atoms ke])."""
    script = PREAMBLE + f"""read_data ../bed.data
pair_style meso/visco-elastic size radius dtcheck warn every {every}
pair_coeff * * {K} {DE} {Z} {dv}
group grains type 1
fix fall grains nve
fix down grains gravity 1 vector {math.sin(math.radians(15)):.6f} {-math.cos(math.radians(15)):.6f} 0
fix flat all enforce2d
compute ke grains ke
compute grain_ke grains ke/atom
compute fastest grains reduce max c_grain_ke
thermo_style custom step atoms c_ke c_fastest
thermo_modify lost ignore norm no
thermo {max(steps // 50, 1)}
timestep {dt}
run {steps}
"""
    log = run(script, workdir)
    rows = np.array([[float(v) for v in m] for m in re.findall(
        r"^\s*(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s*$", log, re.M)
        if _finite_or_nan(m[2]) and _finite_or_nan(m[3])])
    return log, rows


def _finite_or_nan(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


LAMMPS = []    # (command, environment): the one LAMMPS every run of this invocation uses


def run(script, workdir):
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.run").write_text(script)
    if not LAMMPS:
        LAMMPS.append(lammps())
    command, env = LAMMPS[0]
    subprocess.run(command + ["-in", "in.run", "-log", "log.lammps", "-screen", "none",
                              "-nocite"], cwd=workdir, env=env, timeout=1800,
                   capture_output=True)
    log = workdir / "log.lammps"
    return log.read_text() if log.exists() else ""


def advice(log):
    return [float(v) for v in re.findall(r"contact network's critical time step dt_c = (\S+)",
                                         log)]


def stable(rows, atoms, ceilings):
    """No atom lost; the bed's kinetic energy and the largest of one grain finite and within
    the ceilings (10 times the reference run's largest)."""
    if len(rows) < 3:
        return False
    return bool(np.all(rows[:, 1] == atoms) and np.all(np.isfinite(rows[:, 2:])) and
                rows[:, 2].max() <= ceilings[0] and rows[:, 3].max() <= ceilings[1])


def measure_seed(seed, dv, grains, time, outdir):
    work = outdir / f"seed{seed}-dv{dv:g}"
    bed(seed, grains, dv, work)
    if not (work / "bed.data").exists():
        raise RuntimeError(f"network_limit: the bed of seed {seed} was not made ({work})")
    steps_ref = int(time / SETTLE_DT)
    log, ref = flow(SETTLE_DT, steps_ref, dv, work / "reference")
    atoms = ref[0, 1]
    ceiling = (10.0 * ref[:, 2].max(), 10.0 * ref[:, 3].max())
    printed = advice(log)
    first, moves = printed[0], len(printed) - 1

    def stable_at(dt):
        steps = int(time / dt)
        _, rows = flow(dt, steps, dv, work / f"dt{dt:.6g}", every=10 ** 9)
        return stable(rows, atoms, ceiling)

    lo, hi = 0.2 * first, 3.0 * first
    if not stable_at(lo):
        raise RuntimeError(f"network_limit: seed {seed} is unstable at 0.2 of the advice")
    if stable_at(hi):
        return dict(seed=seed, Dv=dv, advice=first, advice_moves=moves, limit_lo=hi,
                    limit_hi=math.inf)
    for _ in range(8):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable_at(mid) else (lo, mid)
    return dict(seed=seed, Dv=dv, advice=first, advice_moves=moves, limit_lo=lo, limit_hi=hi)


def interval(values):
    values = np.asarray(values, float)
    if len(values) < 2:
        return values.mean(), math.nan
    half = stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / math.sqrt(len(values))
    return values.mean(), half


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("outdir", nargs="?", default=str(ROOT / "build/bench/accuracy"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--grains", type=int, default=600)
    parser.add_argument("--time", type=float, default=20.0,
                        help="time units of flow each stability run covers")
    args = parser.parse_args()
    outdir = pathlib.Path(args.outdir) / "network_limit"
    jobs = [(seed, dv) for dv in (1.0, 1.2) for seed in args.seeds]
    with ThreadPoolExecutor(2) as pool:
        rows = list(pool.map(lambda job: measure_seed(job[0], job[1], args.grains, args.time,
                                                      outdir), jobs))
    with open(outdir.parent / "network_limit.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| Dv | seeds | advice dt_c | measured limit | limit / advice | advice moved > 10% "
             "during the flow |", "|---|---|---|---|---|---|"]
    for dv in (1.0, 1.2):
        group = [r for r in rows if r["Dv"] == dv]
        first = interval([r["advice"] for r in group])
        limit = interval([r["limit_lo"] for r in group])
        ratio = interval([r["limit_lo"] / r["advice"] for r in group])
        lines.append(f"| {dv:g} | {len(group)} | {first[0]:.4g} +- {first[1]:.2g} | "
                     f"{limit[0]:.4g} +- {limit[1]:.2g} | {ratio[0]:.2f} +- {ratio[1]:.2f} | "
                     f"{sum(r['advice_moves'] for r in group)} times |")
    text = "\n".join(lines) + "\n"
    (outdir.parent / "network_limit.md").write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()
