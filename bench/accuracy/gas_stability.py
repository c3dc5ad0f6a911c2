#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Where repeated undamped collisions stop keeping the energy: the many-collision limit.

dt_c (meso_law.h, critical_timestep) is the edge of stability of velocity Verlet for one
two-body contact.  A gas collides again and again, sometimes three atoms at once (a middle
atom squeezed by two has omega^2 = 3K/m against the pair's 2K/m: its own limit is
sqrt(2/3) = 0.82 dt_c), and each collision changes the energy by an error that depends on dt
and on where in a step the contact begins.  For a linear spring that error is a fraction of
the energy whatever the speed, so the energy drifts as exp(b N), N the collisions an atom has
had, and a gas that heats collides faster: a positive b runs away in finite time.

The scene: a 2d IP1 gas (K = 2000, De = 1, no viscosity), N atoms of mass 1 at area fraction
PHI (De the diameter), periodic, started on a square lattice at temperature 1 (seeded), every
contact seen (neigh_modify delay 0 every 1 check yes), run for TIME units.

Measured per run: b = ln(E_end / E_0) / N, N = <elastic contacts an atom has> x TIME / tau,
since every IP1 contact lasts half a period tau = pi sqrt(mu / K), whatever the speed
(compute meso/contacts, averaged over every step).  A run whose energy is no longer finite,
or that loses atoms, has blown up.

Criterion: dt is outside the many-collision limit when the energy doubles within 100
collisions an atom, b > ln 2 / 100, with the 95% interval over the seeds above it (a blown-up
seed counts as above).  The limit reported is the smallest such fraction of dt_c; the advice
of pair_style meso/visco-elastic quotes it (doc/accuracy.md).

Run:  PYTHONPATH=python /usr/bin/python3 bench/accuracy/gas_stability.py [OUTDIR]
      [--seeds ...] [--time 100] [--atoms 400] [--fractions ...]
Writes OUTDIR/gas_stability.csv and gas_stability.md (default build/bench/accuracy); about
2 minutes on 2 cores with the defaults.
"""

import argparse
import csv
import math
import pathlib
import subprocess

import numpy as np
from scipy import stats

ROOT = pathlib.Path(__file__).resolve().parents[2]
from meso_luciani.timestep import critical_timestep

FRACTIONS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
DOUBLING = math.log(2.0) / 100.0   # the criterion: energy doubled in 100 collisions an atom
K, DE, MASS, PHI = 2000.0, 1.0, 1.0, 0.3
DT_C = critical_timestep(K, 0.0, 0.5 * MASS)   # two-body, reduced mass m/2
CONTACT_TIME = math.pi * math.sqrt(0.5 * MASS / K)   # half a period of the pair


def gas_script(natoms, dt, time, seed):
    """The LAMMPS input of one run; it ends with a line 'RESULT E_end/E_0 atoms <contacts>'."""
    across = int(round(math.sqrt(natoms)))     # a square lattice of across^2 atoms
    spacing = math.sqrt(math.pi * (0.5 * DE) ** 2 / PHI)
    steps = int(round(time / dt))
    return f"""units lj
dimension 2
atom_style atomic
atom_modify map array
boundary p p p
comm_modify vel yes
lattice sq {1.0 / spacing ** 2!r}
region box block 0 {across} 0 {across} -0.5 0.5
create_box 1 box
create_atoms 1 box
mass 1 {MASS!r}
pair_style meso/visco-elastic dtcheck no
pair_coeff * * {K!r} {DE!r} 0 0
neigh_modify delay 0 every 1 check yes
velocity all create 1.0 {seed} dist gaussian mom yes
fix move all nve
fix flat all enforce2d
timestep {dt!r}
thermo_modify lost warn
compute contacts all meso/contacts
compute per_atom all reduce ave c_contacts[1]
fix mean all ave/time 1 {steps} {steps} c_per_atom
variable e equal etotal
run 0
variable e0 equal $e
thermo {max(1, steps // 20)}
run {steps}
print "RESULT $(v_e/v_e0:%.10g) $(atoms) $(f_mean:%.10g)"
"""


def one_run(lmp, natoms, fraction, time, seed, workdir):
    """(E_end / E_0, collisions an atom had, drift b per collision); inf where it blew up."""
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.gas").write_text(gas_script(natoms, fraction * DT_C, time, seed))
    subprocess.run([str(lmp), "-in", "in.gas", "-log", "log.lammps", "-screen", "none", "-nocite"],
                   cwd=workdir, capture_output=True, text=True, timeout=900)
    log = (workdir / "log.lammps").read_text() if (workdir / "log.lammps").exists() else ""
    for line in log.splitlines():
        words = line.split()
        if len(words) == 4 and words[0] == "RESULT":
            ratio, atoms, contacts = (float(w) for w in words[1:])
            collisions = contacts * time / CONTACT_TIME
            if np.isfinite(ratio) and ratio > 0.0 and atoms == natoms and collisions > 0.0:
                return ratio, collisions, math.log(ratio) / collisions
    return math.inf, math.nan, math.inf


def measure(lmp, fractions, seeds, time, natoms, workdir):
    rows = []
    for fraction in fractions:
        for seed in seeds:
            ratio, collisions, drift = one_run(lmp, natoms, fraction, time, seed,
                                               workdir / f"f{fraction}" / f"s{seed}")
            rows.append({"fraction": fraction, "seed": seed, "energy_ratio": ratio,
                         "collisions_per_atom": collisions, "drift_per_collision": drift})
    return rows


def summary(rows):
    """Per fraction: the mean drift b per collision with its 95% t-interval over the seeds
    (infinite above when a seed blew up), and whether the interval lies above the criterion;
    and the limit, the smallest fraction whose interval does."""
    table = []
    for fraction in sorted({r["fraction"] for r in rows}):
        drifts = np.array([r["drift_per_collision"] for r in rows if r["fraction"] == fraction])
        collisions = np.array([r["collisions_per_atom"] for r in rows if r["fraction"] == fraction])
        blown = int(np.sum(~np.isfinite(drifts)))
        finite = drifts[np.isfinite(drifts)]
        mean = float(finite.mean()) if len(finite) else math.inf
        if blown == 0 and len(finite) > 1:
            half = stats.t.ppf(0.975, len(finite) - 1) * finite.std(ddof=1) / math.sqrt(len(finite))
            low, high = mean - half, mean + half
        else:
            low, high = (float(finite.min()) if len(finite) else math.inf), math.inf
        outside = (low > DOUBLING) if blown == 0 else (len(finite) == 0 or finite.min() > DOUBLING)
        table.append({"fraction": fraction, "seeds": len(drifts), "blown_up": blown,
                      "collisions": float(np.nanmean(collisions)) if len(finite) else math.nan,
                      "drift": mean, "low": low, "high": high, "outside": outside})
    limit = next((t["fraction"] for t in table if t["outside"]), math.nan)
    return table, limit


def write(rows, outdir, args):
    outdir.mkdir(parents=True, exist_ok=True)
    with open(outdir / "gas_stability.csv", "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    table, limit = summary(rows)
    atoms = round(math.sqrt(args.atoms)) ** 2
    lines = [f"2d IP1 gas: {atoms} atoms, area fraction {PHI}, T = 1 at the start, {args.time:g} "
             f"time units, seeds {', '.join(map(str, args.seeds))}.  b: ln(E_end / E_0) per "
             "collision an atom had; the criterion, energy doubled in 100 collisions, is "
             f"b = {DOUBLING:.2e}.", "",
             "| dt / dt_c | collisions an atom | b per collision (mean) | 95% interval | blown up |",
             "|---|---|---|---|---|"]
    for t in table:
        interval = f"{t['low']:.2e} to {t['high']:.2e}" if np.isfinite(t["high"]) else \
            (f"above {t['low']:.2e}" if np.isfinite(t["low"]) else "-")
        drift = f"{t['drift']:.2e}" if np.isfinite(t["drift"]) else "-"
        lines.append(f"| {t['fraction']:g} | {t['collisions']:.0f} | {drift} | {interval} | "
                     f"{t['blown_up']} / {t['seeds']} |")
    lines += ["", f"Many-collision limit (first dt whose interval lies above the criterion): "
              f"{limit:g} dt_c."]
    (outdir / "gas_stability.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("outdir", nargs="?", default=str(ROOT / "build" / "bench" / "accuracy"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[11, 23, 37, 41, 59])
    parser.add_argument("--time", type=float, default=100.0)
    parser.add_argument("--atoms", type=int, default=400)
    parser.add_argument("--fractions", type=float, nargs="+", default=FRACTIONS)
    parser.add_argument("--lmp", default=str(ROOT / "build" / "lmp-meso"))
    args = parser.parse_args()
    outdir = pathlib.Path(args.outdir)
    rows = measure(args.lmp, args.fractions, args.seeds, args.time, args.atoms, outdir / "runs")
    write(rows, outdir, args)


if __name__ == "__main__":
    main()
