#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What accuracy costs in time: dt swept from near the critical step dt_c down to dt_c/64,
under LAMMPS's fix nve and under fix meso/nve, with thresholds crossed at the step
(`crossing off`) and resolved inside it (`crossing resolved`), for the canonical scenes.

For every run: the error of the scene's observable (against an analytic value, or a reference
run at dt_c/256) and the wall time per simulated time unit, measured in that same run.

The column collapse is chaotic: it runs as an ensemble of 8 seeds per dt, and reports means
with 95% intervals against the reference ensemble at dt_c/256.

Run:  PYTHONPATH=python /usr/bin/python3 bench/accuracy/run.py [OUTDIR]
Writes OUTDIR/accuracy.csv, ensembles.csv, accuracy.md and accuracy.png (default
build/bench/accuracy).
"""

import csv
import os
import sys
import time

import numpy as np
from lammps import lammps

import meso_luciani
from meso_luciani.granular import pile_slope
from meso_luciani.timestep import critical_timestep

FRACTIONS = [0.8, 0.5, 0.25, 0.125, 1 / 16, 1 / 32, 1 / 64]
REFERENCE = 1 / 256
INTEGRATORS = ["nve", "meso/nve"]
CROSSINGS = ["off", "resolved"]


def with_crossing(script, crossing):
    """The scene's input with `crossing` on the pair style and on every ground fix (resolved
    needs the velocities of ghost atoms)."""
    lines = []
    for line in script.splitlines():
        if line.startswith("pair_style meso/visco-elastic") or " meso/ground " in line:
            line += f" crossing {crossing}"
        lines.append(line)
    if crossing == "resolved":
        lines.append("comm_modify vel yes")
    return "\n".join(lines) + "\n"


def open_lammps():
    return meso_luciani.load(lammps(cmdargs=["-log", "none", "-screen", os.environ.get("MESO_LUCIANI_SCREEN", "none"), "-nocite"]))


def atoms(lmp, name):
    n = lmp.get_natoms()
    return np.array(lmp.gather_atoms(name, 1, 3)[: 3 * n]).reshape(n, 3)


COPIES = 20    # two-body scenes run COPIES^2 identical pairs, 6 apart, so that timing means something


def pair_copies(left, right):
    """create_atoms lines for COPIES^2 copies of a pair at x offsets left/right."""
    lines = []
    for a in range(COPIES):
        for b in range(COPIES):
            for x in (left, right):
                lines.append(f"create_atoms 1 single {x + 6 * a} {6 * b} 0 units box")
    return "\n".join(lines)


def set_pair_velocities(v_left, v_right):
    return f"""group left id {' '.join(str(2 * k + 1) for k in range(COPIES * COPIES))}
group right subtract all left
velocity left set {v_left} 0 0
velocity right set {v_right} 0 0"""


def pair_copies_scene(pair_coeff, integrator, velocities=""):
    """COPIES^2 copies of a two-atom system, 1.2 apart, with the given law."""
    return f"""units lj
atom_style atomic
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -5 {6 * COPIES + 5} -5 {6 * COPIES + 5} -5 5
create_box 1 box
{pair_copies(-0.6, 0.6)}
mass 1 1.0
pair_style meso/visco-elastic dtcheck no
pair_coeff 1 1 {pair_coeff}
{velocities}
fix move all {integrator}
"""


def timed_run(lmp, steps):
    start = time.perf_counter()
    lmp.command(f"run {steps}")
    return time.perf_counter() - start


class Scene:
    """A scene: its LAMMPS set-up, the simulated time, and what is measured at the end."""
    name, observable, time, dt_c = "", "", 1.0, 1.0
    analytic = None

    def setup(self, integrator):
        raise NotImplementedError

    def measure(self, lmp, dt):
        raise NotImplementedError

    def run(self, fraction, integrator, crossing="off"):
        dt = fraction * self.dt_c
        steps = int(round(self.time / dt))
        dt = self.time / steps    # land exactly on the scene's end time
        lmp = open_lammps()
        lmp.commands_string(with_crossing(self.setup(integrator), crossing))
        lmp.command("thermo_modify lost ignore")
        lmp.command(f"timestep {dt}")
        natoms = lmp.get_natoms()
        wall, value = self.measure(lmp, dt, steps)
        if lmp.get_natoms() != natoms or not np.isfinite(value):
            value = float("nan")    # blew up
        lmp.close()
        return value, wall / self.time


class GasIP1(Scene):
    name, observable, time = "IP1 gas", "max relative energy drift", 5.0
    dt_c = critical_timestep(2000.0, 0.0, 0.5)
    analytic = 0.0

    def setup(self, integrator):
        return f"""units lj
atom_style atomic
atom_modify map array
region box block 0 7.5 0 7.5 0 7.5
create_box 1 box
lattice sc 0.2963
create_atoms 1 box
mass 1 1.0
velocity all create 2.0 7 loop geom
pair_style meso/visco-elastic dtcheck no
pair_coeff 1 1 2000 1.0 0 0
neigh_modify delay 0 every 1 check yes
fix move all {integrator}
compute ke all ke
thermo_style custom step pe c_ke
"""

    def measure(self, lmp, dt, steps):
        lmp.command("run 0")
        e0 = lmp.get_thermo("pe") * lmp.get_natoms() + lmp.extract_compute("ke", 0, 0)
        chunks, wall, drift = 50, 0.0, 0.0
        for _ in range(chunks):
            wall += timed_run(lmp, steps // chunks)
            e = lmp.get_thermo("pe") * lmp.get_natoms() + lmp.extract_compute("ke", 0, 0)
            drift = max(drift, abs(e - e0) / abs(e0))
        return wall, drift


class CollisionIP3(Scene):
    """400 head-on collisions whose start gaps differ by 0.1/400: every phase of the crossing
    within a step occurs, and the error reported is the worst of them."""
    name, observable, time = "IP3 collision", "restitution coefficient, worst phase", 1.5
    K, mu, zeta = 2000.0, 0.5, 0.3
    Z = zeta * 2 * np.sqrt(K * mu)
    dt_c = critical_timestep(K, Z, mu)
    # Linear spring-dashpot contact: e = exp(-zeta pi / sqrt(1 - zeta^2)).
    analytic = float(np.exp(-zeta * np.pi / np.sqrt(1 - zeta ** 2)))

    def setup(self, integrator):
        scene = pair_copies_scene(f"{self.K} 1.0 {self.Z} 1.0", integrator,
                                  set_pair_velocities(0.5, -0.5))
        lines, k = [], 0
        for line in scene.splitlines():   # shift each left-hand atom (x = 6a - 0.6) by its own gap
            words = line.split()
            if line.startswith("create_atoms") and float(words[3]) % 6 > 3:
                words[3] = repr(float(words[3]) + 0.1 * k / COPIES ** 2)
                k += 1
                line = " ".join(words)
            lines.append(line)
        return "\n".join(lines) + "\n"

    def measure(self, lmp, dt, steps):
        wall = timed_run(lmp, steps)
        v = atoms(lmp, "v")
        e = v[1::2, 0] - v[0::2, 0]
        return wall, e[np.argmax(np.abs(e / self.analytic - 1.0))]


class OscillatorIP3(Scene):
    """Two permanently linked atoms (the pieces span [0, 3)): the smooth damped oscillator,
    where only the integrator's treatment of the dashpot matters."""
    name, observable, time = "IP3 linked pair", "displacement x(T) / amplitude", 0.3
    K, mu, zeta, amplitude = 2000.0, 0.5, 0.3, 0.2
    Z = zeta * 2 * np.sqrt(K * mu)
    dt_c = critical_timestep(K, Z, mu)

    def __init__(self):
        w = np.sqrt(self.K / self.mu)
        wd = w * np.sqrt(1 - self.zeta ** 2)
        T = self.time
        self.exact = self.amplitude * np.exp(-self.zeta * w * T) * (
            np.cos(wd * T) + self.zeta / np.sqrt(1 - self.zeta ** 2) * np.sin(wd * T))
        self.analytic = self.exact

    def setup(self, integrator):
        return pair_copies_scene(f"elastic {self.K} 1.0 0 3 viscous {self.Z} 0 3", integrator)

    def measure(self, lmp, dt, steps):
        wall = timed_run(lmp, steps)
        x = atoms(lmp, "x")
        # error relative to the amplitude, reported through the generic relative error
        return wall, self.exact + (x[1, 0] - x[0, 0] - 1.0 - self.exact) * abs(self.exact) / self.amplitude


def meso_nve_critical_fraction(zeta, lam=0.5):
    """Largest dt/dt_c for which fix meso/nve's map stays bounded on the linear oscillator
    (K = mu = 1), found by bisection on the iterated map."""
    K, mu = 1.0, 1.0
    Z = 2 * zeta
    def bounded(dt):
        x, v = 1.0, 1.0
        f = -K * x - Z * v
        for _ in range(4000):
            vh = v + 0.5 * dt * f / mu
            x += dt * vh
            f = -K * x - Z * (vh + lam * dt * f / mu)
            v = vh + 0.5 * dt * f / mu
            if abs(x) > 1e6:
                return False
        return True
    dtc = critical_timestep(K, Z, mu)
    lo, hi = 0.0, 2.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if bounded(mid * dtc) else (lo, mid)
    return lo


class PasteIP5(Scene):
    name, observable, time = "IP5 paste blob", "centre-of-mass height", 15.0
    dt_c = critical_timestep(200.0, 20.0, 0.5)

    def setup(self, integrator):
        return f"""units lj
dimension 2
atom_style atomic
atom_modify map array
boundary f f p
comm_modify vel yes
region box block 0 40 0 30 -0.5 0.5
create_box 1 box
lattice sq 2.0
region blob block 15 25 5 15 -0.1 0.1 units box
create_atoms 1 region blob
mass 1 1.0
pair_style meso/visco-elastic dtcheck no
pair_coeff 1 1 200 0.5 20 1.0
fix floor all meso/ground y 0.0 0.3 200 0.4 20 0.4 dtcheck no
fix fall all gravity 1.0 vector 0 -1 0
fix move all {integrator}
fix flat all enforce2d
neigh_modify delay 0 every 1 check yes
"""

    def measure(self, lmp, dt, steps):
        wall = timed_run(lmp, steps)
        return wall, float(atoms(lmp, "x")[:, 1].mean())


class ColumnCollapse(Scene):
    """The column-collapse scene of examples/demo, 10 x 20 grains on an IP1 ground.  It is
    chaotic: one run per dt cannot say what accuracy costs, so every dt runs an ensemble of
    SEEDS columns whose grains start from different random displacements, and each observable
    is the ensemble's mean with its 95% interval."""
    name, time = "2d column collapse", 30.0
    observables = ("heap slope", "run-out (base half-width)")
    dt_c = critical_timestep(2000.0, 0.0, 0.5)
    SEEDS = 8

    def run_one(self, fraction, integrator, crossing, seed):
        dt = fraction * self.dt_c
        steps = int(round(self.time / dt))
        dt = self.time / steps
        lmp = open_lammps()
        meso_luciani.run_scene(lmp, "column-collapse", columns=10, rows=20, width=100,
                               ground_De=0.5, integrator=integrator, dt=dt, steps=0, image="no",
                               crossing=crossing, seed=seed)
        lmp.command("thermo_modify lost ignore")
        natoms = lmp.get_natoms()
        wall = timed_run(lmp, steps)
        x = atoms(lmp, "x")
        slope, _, runout = pile_slope(x[:, 0], x[:, 1])
        values = (slope, runout) if lmp.get_natoms() == natoms else (float("nan"),) * 2
        lmp.close()
        return values, wall / self.time

    def run_ensemble(self, fraction, integrator, crossing):
        """((mean, 95% half-width) per observable, mean wall time per time unit)."""
        from scipy import stats
        runs = [self.run_one(fraction, integrator, crossing, 1000 + k) for k in range(self.SEEDS)]
        values = np.array([r[0] for r in runs])
        t = stats.t.ppf(0.975, self.SEEDS - 1)
        summary = [(values[:, k].mean(), t * values[:, k].std(ddof=1) / np.sqrt(self.SEEDS))
                   for k in range(len(self.observables))]
        return summary, float(np.mean([r[1] for r in runs]))


def main(outdir):
    os.makedirs(outdir, exist_ok=True)
    rows = []
    for scene in (GasIP1(), OscillatorIP3(), CollisionIP3(), PasteIP5()):
        for integrator in INTEGRATORS:
            for crossing in CROSSINGS:
                truth = scene.analytic
                if truth is None:
                    truth, _ = scene.run(REFERENCE, integrator, crossing)
                for fraction in FRACTIONS:
                    value, cost = scene.run(fraction, integrator, crossing)
                    if not np.isfinite(value):
                        error = float("inf")
                    elif scene.analytic == 0.0:
                        error = abs(value)
                    else:
                        error = abs(value - truth) / abs(truth)
                    rows.append(dict(scene=scene.name, observable=scene.observable,
                                     integrator=integrator, crossing=crossing,
                                     dt_fraction=fraction, dt=fraction * scene.dt_c, value=value,
                                     reference=truth, error=error, wall_per_time_unit=cost))
                    print(f"{scene.name:20s} {scene.observable:28s} {integrator:9s} "
                          f"crossing {crossing:8s} dt = dt_c/{1 / fraction:5.3g}: "
                          f"error {error:.2e}, {cost:.3g} s per time unit", flush=True)
    ensembles = ensemble_rows(ColumnCollapse())
    write(rows, outdir, ensembles)


def ensemble_rows(scene):
    """The chaotic scene: per dt, integrator and crossing, each observable's ensemble mean and
    95% interval, and the reference ensemble's (dt_c/256)."""
    rows = []
    for integrator in INTEGRATORS:
        for crossing in CROSSINGS:
            reference, _ = scene.run_ensemble(REFERENCE, integrator, crossing)
            for fraction in FRACTIONS:
                summary, cost = scene.run_ensemble(fraction, integrator, crossing)
                for k, observable in enumerate(scene.observables):
                    (mean, half), (ref, ref_half) = summary[k], reference[k]
                    rows.append(dict(scene=scene.name, observable=observable,
                                     integrator=integrator, crossing=crossing,
                                     dt_fraction=fraction, mean=mean, half_width=half,
                                     reference=ref, reference_half_width=ref_half,
                                     within=bool(abs(mean - ref) <= ref_half),
                                     consistent=bool(abs(mean - ref) <= np.hypot(half, ref_half)),
                                     wall_per_time_unit=cost))
                    print(f"{scene.name:20s} {observable:26s} {integrator:9s} crossing "
                          f"{crossing:8s} dt = dt_c/{1 / fraction:5.3g}: {mean:.4g} +- "
                          f"{half:.2g} (reference {ref:.4g} +- {ref_half:.2g}), {cost:.3g} s per "
                          f"time unit", flush=True)
    return rows


def write(rows, outdir, ensembles):
    with open(os.path.join(outdir, "accuracy.csv"), "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    with open(os.path.join(outdir, "ensembles.csv"), "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=list(ensembles[0]))
        writer.writeheader()
        writer.writerows(ensembles)

    def key(r):
        return (r["scene"], r["observable"])
    groups = {}
    for r in rows:
        groups.setdefault(key(r), []).append(r)
    lines = ["| scene | observable | integrator | crossing | " +
             " | ".join(f"dt_c/{1 / f:.3g}" for f in FRACTIONS) + " | 1% error needs dt <= |",
             "|---|---|---|---|" + "---|" * len(FRACTIONS) + "---|"]
    for (scene, observable), members in groups.items():
        for integrator, crossing in [(i, c) for i in INTEGRATORS for c in CROSSINGS]:
            mine = [r for r in members
                    if r["integrator"] == integrator and r["crossing"] == crossing]
            # the largest dt whose error, and that of every smaller dt tried, is <= 1%
            best = "none tried"
            for r in sorted(mine, key=lambda r: r["dt_fraction"]):
                if r["error"] > 0.01:
                    break
                best = f"dt_c/{1 / r['dt_fraction']:.3g}"
            lines.append(f"| {scene} | {observable} | {integrator} | {crossing} | " +
                         " | ".join(f"{r['error']:.1e}" for r in mine) + f" | {best} |")
    lines.append("")
    scene = ensembles[0]["scene"]
    lines.append(f"{scene}: ensemble mean +- 95% interval over {ColumnCollapse.SEEDS} seeds per "
                 "dt; the reference is the ensemble at dt_c/256.  What accuracy costs: *within "
                 "from* is the largest dt from which on, down to dt_c/64, every ensemble mean lies "
                 "within the reference's interval (a strict test: an ensemble mean has its own "
                 "scatter); *consistent from* asks only that the difference stay within the "
                 "combined 95% interval of the two means; each with its wall time per time unit:")
    lines.append("")
    lines.append("| observable | integrator | crossing | " +
                 " | ".join(f"dt_c/{1 / f:.3g}" for f in FRACTIONS) +
                 " | reference | within from | its cost (s) | consistent from | its cost (s) |")
    lines.append("|---|---|---|" + "---|" * len(FRACTIONS) + "---|---|---|---|---|")
    for observable in dict.fromkeys(r["observable"] for r in ensembles):
        for integrator, crossing in [(i, c) for i in INTEGRATORS for c in CROSSINGS]:
            mine = sorted((r for r in ensembles if r["observable"] == observable and
                           r["integrator"] == integrator and r["crossing"] == crossing),
                          key=lambda r: -r["dt_fraction"])
            def largest(test):
                best, cost = "none", ""
                for r in reversed(mine):    # from the smallest dt up, while it passes
                    if not r[test]:
                        break
                    best = f"dt_c/{1 / r['dt_fraction']:.3g}"
                    cost = f"{r['wall_per_time_unit']:.3g}"
                return f"{best} | {cost}"
            cells = [f"{r['mean']:.3f} +- {r['half_width']:.3f}" if np.isfinite(r["mean"])
                     else "lost atoms" for r in mine]
            lines.append(f"| {observable} | {integrator} | {crossing} | " + " | ".join(cells) +
                         f" | {mine[0]['reference']:.3f} +- {mine[0]['reference_half_width']:.3f}"
                         f" | {largest('within')} | {largest('consistent')} |")
    lines.append("")
    lines.append("Wall time per simulated time unit (s), fix nve, crossing off and resolved "
                 "(fix meso/nve costs the same within noise; see the CSV):")
    lines.append("")
    lines.append("| scene | crossing | " + " | ".join(f"dt_c/{1 / f:.3g}" for f in FRACTIONS) + " |")
    lines.append("|---|---|" + "---|" * len(FRACTIONS))
    for (scene, observable), members in groups.items():
        if observable.startswith("run-out"):
            continue
        for crossing in CROSSINGS:
            mine = [r for r in members if r["integrator"] == "nve" and r["crossing"] == crossing]
            lines.append(f"| {scene} | {crossing} | " +
                         " | ".join(f"{r['wall_per_time_unit']:.3g}" for r in mine) + " |")
    lines.append("")
    lines.append("Stability of fix meso/nve (lambda = 1/2) on the linear damped oscillator, as the "
                 "largest stable dt over the fix nve limit dt_c:")
    lines.append("")
    zetas = [0.0, 0.1, 0.3, 1.0, 3.0]
    lines.append("| damping ratio zeta | " + " | ".join(f"{z:g}" for z in zetas) + " |")
    lines.append("|---|" + "---|" * len(zetas))
    lines.append("| meso/nve limit / dt_c | " +
                 " | ".join(f"{meso_nve_critical_fraction(z):.3f}" for z in zetas) + " |")
    with open(os.path.join(outdir, "accuracy.md"), "w") as out:
        out.write("\n".join(lines) + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    observables = list(dict.fromkeys(r["observable"] for r in ensembles))
    fig, axes = plt.subplots(2, (len(groups) + len(observables) + 1) // 2, figsize=(13, 7.5))
    axes = axes.ravel()
    combos = [(i, c) for i in INTEGRATORS for c in CROSSINGS]
    # the chaotic scene: ensemble means with their 95% intervals, the reference as a band
    for ax, observable in zip(axes[len(groups):], observables):
        for (integrator, crossing), style in zip(combos, ("o-", "o:", "s--", "s-.")):
            mine = [r for r in ensembles if r["observable"] == observable and
                    r["integrator"] == integrator and r["crossing"] == crossing]
            ax.errorbar([r["wall_per_time_unit"] for r in mine], [r["mean"] for r in mine],
                        yerr=[r["half_width"] for r in mine], fmt=style, capsize=2,
                        label=f"fix {integrator}, crossing {crossing}")
        ref = [r for r in ensembles if r["observable"] == observable][0]
        ax.axhspan(ref["reference"] - ref["reference_half_width"],
                   ref["reference"] + ref["reference_half_width"], color="0.85", zorder=0)
        ax.set_xscale("log")
        ax.set_title(f"{ensembles[0]['scene']}\n{observable}, {ColumnCollapse.SEEDS} seeds "
                     "(band: reference at dt_c/256)", fontsize=9)
        ax.set_xlabel("wall s per time unit")
        ax.grid(alpha=0.3, which="both")
    for ax, ((scene, observable), members) in zip(axes, groups.items()):
        for (integrator, crossing), style in zip(combos, ("o-", "o:", "s--", "s-.")):
            mine = [r for r in members
                    if r["integrator"] == integrator and r["crossing"] == crossing]
            ax.loglog([r["wall_per_time_unit"] for r in mine],
                      [max(r["error"], 1e-16) for r in mine], style,
                      label=f"fix {integrator}, crossing {crossing}")
        ax.axhline(0.01, color="0.6", lw=0.8, ls=":")
        ax.set_title(f"{scene}\n{observable}", fontsize=9)
        ax.set_xlabel("wall s per time unit")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("error")
    axes[len(axes) // 2].set_ylabel("error")
    axes[0].legend(fontsize=8)
    fig.suptitle("accuracy against cost: dt from 0.8 dt_c (left of each curve) to dt_c/64")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "accuracy.png"), dpi=90)
    print(f"wrote {outdir}/accuracy.csv, ensembles.csv, accuracy.md, accuracy.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/bench/accuracy")
