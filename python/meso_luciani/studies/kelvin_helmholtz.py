# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Kelvin-Helmholtz measured against linear theory, and the IP2 question (issue 18, part 3).

1. Growth against theory (in.kelvin-helmholtz-linear): tanh shear layers U tanh(y / delta) of
   the warm fluid laws IP1 (T 0.2) and IP4 (T 0.1; U 0.45 so that U / c_T is 0.3), the base flow
   held against viscous spreading by a body force built from the viscosity that
   examples/fluid-properties measured.  Each run is kicked at the wavenumber that
   meso_luciani.stability finds fastest at the law's Reynolds number U delta / nu, in
   antithetic pairs (the same seed kicked at +-KICK U: half their difference cancels the
   thermal long waves, which the instability amplifies too).  The growth rate: the slope of
   ln |Y|, Y the mode of the particles' vertical displacement since the kick, from where k |Y|
   passes EARLY (past the kick's transient) to where it passes LINEAR; both layers of
   GROWTH_SEEDS seeds, 95% intervals; and the rate of the seeds' mean complex mode (the
   thermal waves' random phases average out), with a bootstrap interval over seeds.  Theory:
   the viscous
   Orr-Sommerfeld rate at the run's Re and k, and the inviscid 0.19 U / delta of Michalke
   (1964).  The control: the same runs with the base flow off (`-var shear 0`), where no
   instability grows, fitted the same way: what the fit finds without one.
2. The IP2 question (in.kelvin-helmholtz, the periodic layer of the gallery, U 1): IP2 swept in
   density, starting temperature, Z and Dv, beside IP1 at each density.  For each: the marker
   mixing and the interface wave at the end, the thermal temperature the layer has then (the
   velocity about the local mean flow), the Mach number U / sqrt(T) of its streams (IP2's only
   pressure is rho T), and how clumped it is (the variance of the particle count in 2 x 2 cells
   over its mean: 1 for an ideal gas).

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies kelvin-helmholtz            # ~60 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies kelvin-helmholtz --growth-only  # ~40 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies kelvin-helmholtz --controls-only  # ~20 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies kelvin-helmholtz --from-csv # redraw

Writes examples/kelvin-helmholtz/{kh-growth.csv,kh-ip2.csv,kh-growth.png} and the
kelvin-helmholtz-theory section of doc/gallery.md.
"""

import math
import pathlib
import subprocess
import tempfile
import time

import numpy as np
from scipy import stats


from meso_luciani.flow import (interface_height, marker_mixing, mode_amplitude,
                               thermal_temperature)
from meso_luciani.readers import blocks, read_chunk_profile, read_dump
from meso_luciani.uncertainty import confidence_interval
from meso_luciani.docs import read_rows, run_time, section, write_rows
from meso_luciani.stability import fastest_mode, growth_rate
from meso_luciani.studies import scene_folder
from meso_luciani.studies import fluid_properties  # its measured nu(T)

from meso_luciani.studies.runner import Study

HERE = scene_folder("kelvin-helmholtz")

SEEDS = (2024, 2025)
GROWTH_LAWS = ("ip1", "ip4")
GROWTH_SEEDS = tuple(range(2024, 2029))
U, DELTA, T, RHO = 0.45, 10, 0.1, 1.0
# IP1 runs hot, where its viscosity is lowest (Re ~20 instead of ~11) and depends less on T;
# IP4's dashpots cool it, and a Langevin thermostat holds it only near 0.1
GROWTH_T = {"ip1": 0.2, "ip4": 0.1}
GROWTH_DT = 0.04   # von-karman-strouhal: St at dt 0.02 and 0.04 agree within the resolution
BOOTSTRAP = 400
GROWTH_TIME = 700
LINEAR = 0.3                 # k |displacement| up to which a mode counts as linear
EARLY = 0.03                 # and from which it has left the kick's transient
# the transverse velocity of the kick, relative to U: large enough that the kicked mode is
# several times the thermal waves the instability amplifies in each run (at 0.02 it was
# comparable, and the layer thickened by their mixing before the kicked mode was measured)
KICK = 0.1
TRANSIENT = 3 * DELTA / U    # a fit starts no earlier: the kick is not the eigenmode
MICHALKE = 0.1897            # the inviscid tanh layer's largest growth rate, in U / delta
# the IP2 sweep: (density, starting temperature, Z, Dv)
IP2_SWEEP = [(rho, t0, Z, Dv) for rho in (1.0, 2.0) for t0 in (0.01, 10.0) for Z in (0.1, 0.3)
             for Dv in (1.5, 2.5)]
KH_U, KH_SIZE = 1.0, (160, 80)     # in.kelvin-helmholtz's stream speed and box
GROWTH_CSV, IP2_CSV = HERE / "kh-growth.csv", HERE / "kh-ip2.csv"
MODES = HERE / "kh-growth-modes"          # each growth run's mode series, for the figure


def kinematic_viscosity(law, temperature=T):
    eta_at, _ = fluid_properties.viscosity_fit(fluid_properties.read_csv(), law)
    return eta_at(temperature) / RHO


def plan(law, delta=DELTA):
    """(nu, Re, k delta) of a growth run: the fastest wavenumber at the law's Re."""
    nu = kinematic_viscosity(law, GROWTH_T[law])
    reynolds = U * delta / nu
    k, _ = fastest_mode(reynolds)
    return nu, reynolds, k


def run_scene(script, variables, command, env, keep=None):
    """Run examples/kelvin-helmholtz/<script> with -var settings in a scratch folder; return
    (stdout, the folder's files as {name: path}) inside the callback `keep(folder, out)`."""
    args = []
    for key, value in variables.items():
        args += ["-var", key, str(value)]
    with tempfile.TemporaryDirectory() as tmp:
        result = subprocess.run(command + ["-in", str(HERE / script), "-var", "out", ".", *args,
                                           "-log", "log.lammps", "-nocite"],
                                cwd=tmp, env=env, capture_output=True, text=True)
        if result.returncode != 0:
            raise RuntimeError(f"{script} {variables}: {result.stdout[-2000:]}"
                               f"{result.stderr[-500:]}")
        return keep(pathlib.Path(tmp), result.stdout)


def measured_growth(modes_path, k, transient=TRANSIENT):
    """Per layer: (growth rate, its standard error, the end of the fit) from a .modes file
    (time, then the sin and cos parts of the displacement's mode at each layer; k in inverse
    length): the slope of ln |Y| from where k |Y| first exceeds EARLY after TRANSIENT, past the
    kick's transient (the displacement starts at 0 and a kick is not the eigenmode), to where it
    first exceeds LINEAR."""
    rows = modes_path if isinstance(modes_path, np.ndarray) else np.loadtxt(modes_path, ndmin=2)
    t = rows[:, 0]
    out = []
    for column in (1, 3):
        kY = k * np.hypot(rows[:, column], rows[:, column + 1])
        past = np.nonzero((kY > EARLY) & (t >= transient))[0]
        begin = past[0] if len(past) else len(t)
        beyond = np.nonzero(kY[begin:] > LINEAR)[0]
        end = begin + (beyond[0] if len(beyond) else len(t) - begin)
        if end - begin < 6:
            out.append((math.nan, math.nan, math.nan, math.nan))
            continue
        fit = stats.linregress(t[begin:end], np.log(kY[begin:end]))
        out.append((float(fit.slope), float(fit.stderr), float(t[begin]), float(t[end - 1])))
    return out


def modes_name(law, seed, shear=1):
    """A run's mode series in MODES; the at-rest control's (shear 0) beside it."""
    return f"{law}-{int(seed)}{'' if shear else '-rest'}"


def refit(growth_rows):
    """The rates of the CSV's rows from the mode series in MODES, by measured_growth."""
    for row in growth_rows:
        path = MODES / f"{modes_name(row['law'], row['seed'], row['shear'])}.modes"
        rate, err, t0, t1 = measured_growth(path, row["k_delta"] / DELTA)[int(row["layer"])]
        row.update(rate=rate, stderr=err, t_from=t0, t_to=t1)
    return [with_fit_thickness(row) for row in growth_rows]


def growth_run(law, seed, command, env, time_=GROWTH_TIME, delta=DELTA, folder=MODES, shear=1,
               **extra):
    """Rows (one per layer) of one antithetic pair of growth runs: the same seed, so the same
    thermal start, kicked at +KICK and -KICK.  Half the difference of their displacement modes
    is the kick's response alone: the long waves of the thermal motion, which live for
    1 / (nu k^2), about 2000 time units, and which the instability amplifies like the kick,
    are common to both and cancel (to linear order, until the two runs' molecular chaos
    decorrelates their new fluctuations).  The mode series and thickness history go to
    `folder` (the study's MODES; a test's scratch folder), and `delta` sizes the layer and the
    box.  With shear 0 the fluid is at rest and gets the same kick: the control, in which the
    tanh layer's instability cannot grow."""
    nu, reynolds, k = plan(law, delta)
    variables = {"law": law, "U": U, "delta": delta, "T": GROWTH_T[law], "k": k, "nu": nu,
                 "seed": seed, "time": time_, "dt": GROWTH_DT, "shear": shear, **extra}
    start = time.time()

    def keep(scratch, out):
        temperature = float(out.split("kh-linear T ")[1].split()[0])
        k_run = float(out.split("k_delta ")[1].split()[0])
        history = thickness_history(scratch / "kelvin-helmholtz-linear.profile", GROWTH_DT, delta)
        return np.loadtxt(scratch / "kelvin-helmholtz-linear.modes"), temperature, k_run, history

    plus, minus = (run_scene("in.kelvin-helmholtz-linear", dict(variables, amplitude=sign * KICK),
                             command, env, keep) for sign in (1, -1))
    folder.mkdir(exist_ok=True)
    series = np.column_stack([plus[0][:, 0], (plus[0][:, 1:] - minus[0][:, 1:]) / 2])
    path = folder / f"{modes_name(law, seed, shear)}.modes"
    np.savetxt(path, series, header="time, (kicked + minus kicked - ) / 2 of: sin_lower "
               "cos_lower sin_upper cos_upper of the displacement mode")
    temperature = (plus[1] + minus[1]) / 2
    k_run, history = plus[2], (plus[3] + minus[3]) / 2
    np.savetxt(folder / f"{modes_name(law, seed, shear)}.thickness", history,
               header="time at the end of each tenth of the run, lower layer thickness / delta")
    layers = measured_growth(path, k_run / delta, 3 * delta / U)
    # the run's own Re: nu at the temperature it ran at
    reynolds_run = U * delta / kinematic_viscosity(law, temperature)
    theory = growth_rate(k_run, reynolds_run, points=160) * U / delta
    rows = [{"law": law, "seed": seed, "shear": shear, "layer": n, "nu": nu, "Re": reynolds_run,
             "k_delta": k_run, "T": temperature, "rate": rate, "stderr": err, "t_from": t0,
             "t_to": t1, "theory": theory, "michalke": MICHALKE * U / delta,
             "delta_end": float(history[-1, 1]), "wall_s": time.time() - start}
            for n, (rate, err, t0, t1) in enumerate(layers)]
    return [with_fit_thickness(row, folder, delta) for row in rows]


def with_fit_thickness(row, folder=MODES, delta=DELTA):
    """The row with the layer's thickness during its fit and the theory at that thickness."""
    path = folder / f"{modes_name(row['law'], row['seed'], row['shear'])}.thickness"
    scale = fit_thickness(np.loadtxt(path, ndmin=2), row["t_from"], row["t_to"]) \
        if row["shear"] and path.exists() and math.isfinite(row["t_from"]) else math.nan
    theory = (theory_at(row["k_delta"], row["Re"], scale, delta) if math.isfinite(scale)
              else math.nan)
    return dict(row, delta_fit=scale, theory_fit=theory)


def thickness(y, u, delta=DELTA):
    """The thickness of the lower layer of a mean-vx profile, in units of delta:
    int (1 - (u/U)^2) dy / 2 over the lower half, which is delta for U tanh(y/delta)."""
    lower = y < y.max() / 2
    return float(np.trapz(1 - np.clip(u[lower] / U, -1, 1) ** 2, y[lower]) / 2 / delta)


def read_profile(path, delta=DELTA):
    """The lower layer's thickness / delta in the last block of the mean-vx profile."""
    y, _, u = read_chunk_profile(path)
    return thickness(y, u, delta)


def thickness_history(path, dt, delta=DELTA):
    """(time at each block's end, thickness / delta over the block) of the whole profile."""
    out = [(step * dt, thickness(rows[:, 1], rows[:, 3], delta))
           for step, rows in blocks(path, 3)]
    return np.array(out)


def theory_at(k_delta, reynolds, scale, delta=DELTA):
    """The Orr-Sommerfeld rate of the tanh layer when it has thickened to `scale` delta: k and
    Re grow with it, and the rate is in U over the layer's thickness."""
    return growth_rate(k_delta * scale, reynolds * scale, points=160) * U / (delta * scale)


def fit_thickness(history, t_from, t_to):
    """The layer's mean thickness / delta over the blocks that end within the fit's window."""
    block = np.diff(history[:, 0]).min() if len(history) > 1 else 0.1 * GROWTH_TIME
    inside = (history[:, 0] >= t_from) & (history[:, 0] <= t_to + block)
    return float(history[inside, 1].mean()) if inside.any() else math.nan


def clumping(x, y, Lx, Ly, cell=2.0):
    """Variance over mean of the particle count in cells `cell` wide: 1 for an ideal gas."""
    nx, ny = int(round(Lx / cell)), int(round(Ly / cell))
    counts, _, _ = np.histogram2d(np.mod(x, Lx), np.mod(y, Ly), bins=(nx, ny),
                                  range=((0, Lx), (0, Ly)))
    return float(counts.var() / counts.mean())


def layer_run(law, rho, t0, Z, Dv, command, env, seed=SEEDS[0]):
    """One run of the periodic layer: what the IP2 question needs."""
    Lx, Ly = KH_SIZE
    variables = {"law": "custom" if law == "ip2" else law, "K": 0, "De": 0, "Z": Z, "Dv": Dv,
                 "density": rho, "temperature": t0, "seed": seed, "image": "no",
                 "dt": 0.005 if rho > 1 or Dv > 2 else 0.01}
    start = time.time()

    def keep(folder, out):
        frames = read_dump(folder / "kelvin-helmholtz.dump")
        steps = sorted(frames)
        times = np.array(steps, float) * variables["dt"]
        amp = np.array([mode_amplitude(interface_height(frames[s]["type"], frames[s]["x"],
                                                        frames[s]["y"], Lx, Ly, 32), 2)
                        for s in steps])
        early = (times > 0) & (times <= 0.5 * times[-1])
        rate = float(np.polyfit(times[early], np.log(np.maximum(amp[early], 1e-9)), 1)[0])
        last = frames[steps[-1]]
        return {"mixing": marker_mixing(last["type"], last["y"], Ly), "wave": float(amp[-1]),
                "wave_rate": rate,
                "T_end": thermal_temperature(last["x"], last["y"], last["vx"], last["vy"], Lx, Ly),
                "clumping": clumping(last["x"], last["y"], Lx, Ly)}

    row = run_scene("in.kelvin-helmholtz", variables, command, env, keep)
    row.update(law=law, rho=rho, T0=t0, Z=Z if law == "ip2" else 0.0,
               Dv=Dv if law == "ip2" else 0.0, seed=seed, wall_s=time.time() - start)
    # IP2's pressure is rho T only: its isothermal sound speed is sqrt(T)
    row["Ma"] = KH_U / math.sqrt(row["T_end"]) if law == "ip2" else math.nan
    return row


GROWTH_COLUMNS = ["law", "seed", "shear", "layer", "nu", "Re", "k_delta", "T", "rate", "stderr", "t_from",
                  "t_to", "theory", "michalke", "delta_end", "delta_fit", "theory_fit", "wall_s"]
IP2_COLUMNS = ["law", "rho", "T0", "Z", "Dv", "seed", "mixing", "wave", "wave_rate", "T_end",
               "Ma", "clumping", "wall_s"]


def write(path, columns, rows):
    write_rows(path, columns, rows)


def read(path):
    return read_rows(path, text=("law",))


def coherent_growth(law, k_delta, seeds=GROWTH_SEEDS, rng=None, folder=MODES, shear=1):
    """Per layer, the growth rate of the seeds' mean complex mode (sin + i cos parts of the
    antithetic half-differences): the kick has one phase in every run and so has its response,
    while the thermal waves that the instability amplifies have random phases and average out
    as 1 / sqrt(seeds).  With `rng`, the seeds are resampled with replacement (a bootstrap)."""
    series = [np.loadtxt(folder / f"{modes_name(law, seed, shear)}.modes") for seed in seeds]
    length = min(len(s) for s in series)
    pick = rng.integers(len(series), size=len(series)) if rng is not None else range(len(series))
    mean = np.mean([series[i][:length] for i in pick], axis=0)
    return [rate for rate, _, _, _ in measured_growth(mean, k_delta / DELTA)]


def coherent_summary(law, k_delta, seeds=GROWTH_SEEDS, shear=1):
    """The coherent rate (mean of both layers) and its bootstrap 95% interval over seeds."""
    rate = float(np.nanmean(coherent_growth(law, k_delta, seeds, shear=shear)))
    rng = np.random.default_rng(1)
    samples = [np.nanmean(coherent_growth(law, k_delta, seeds, rng, shear=shear))
               for _ in range(BOOTSTRAP)]
    lo, hi = np.nanpercentile(samples, [2.5, 97.5])
    return rate, (float(lo), float(hi))


def growth_summary(rows):
    """Per law: the sheared runs' rates and coherent rate against theory, and the same method's
    rates in the at-rest control ("rest", "rest_coherent"), if it ran."""
    out = {}
    for law in GROWTH_LAWS:
        mine = [r for r in rows if r["law"] == law and r["shear"] and math.isfinite(r["rate"])]
        out[law] = {"rate": confidence_interval([r["rate"] for r in mine]), "nu": mine[0]["nu"],
                    "theory": float(np.mean([r["theory"] for r in mine])),
                    "michalke": mine[0]["michalke"], "Re": float(np.mean([r["Re"] for r in mine])),
                    "k": mine[0]["k_delta"], "T": float(np.mean([r["T"] for r in mine])),
                    "delta_end": float(np.mean([r["delta_end"] for r in mine])),
                    "delta_fit": float(np.nanmean([r["delta_fit"] for r in mine])),
                    "theory_fit": float(np.nanmean([r["theory_fit"] for r in mine]))}
        out[law]["ratio"] = out[law]["rate"][0] / out[law]["theory"]
        seeds = sorted({int(r["seed"]) for r in mine})
        coherent, interval = coherent_summary(law, mine[0]["k_delta"], seeds)
        out[law].update(coherent=coherent, coherent_interval=interval, seeds=len(seeds),
                        coherent_ratio=coherent / out[law]["theory"])
        rest = [r for r in rows if r["law"] == law and not r["shear"]]
        if rest:
            found = [r["rate"] for r in rest if math.isfinite(r["rate"])]
            rest_seeds = sorted({int(r["seed"]) for r in rest})
            out[law].update(rest=confidence_interval(found), rest_found=len(found),
                            rest_layers=len(rest), rest_seeds=len(rest_seeds),
                            rest_coherent=coherent_summary(law, mine[0]["k_delta"], rest_seeds,
                                                           shear=0))
    return out


def ip2_verdict(rows):
    """For each IP2 point: whether it rolls up as IP1 does at its density (its interface wave
    at least half IP1's and growing)."""
    control = {r["rho"]: r for r in rows if r["law"] == "ip1"}
    return [(r, r["wave"] >= 0.5 * control[r["rho"]]["wave"] and r["wave_rate"] > 0)
            for r in rows if r["law"] == "ip2"], control


def draw(growth_rows, layer_rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 3.8))
    res = np.geomspace(3, 300, 30)
    axes[0].plot(res, [fastest_mode(r)[1] for r in res], "k-", lw=1,
                 label="Orr-Sommerfeld, fastest mode (meso_luciani.stability)")
    axes[0].axhline(MICHALKE, color="k", ls=":", lw=1, label="inviscid, Michalke (1964)")
    for index, law in enumerate(GROWTH_LAWS):
        colour = f"C{index}"
        found = [r for r in growth_rows if r["law"] == law and math.isfinite(r["rate"])]
        mine = [r for r in found if r["shear"]]
        axes[0].errorbar([r["Re"] for r in mine], [r["rate"] * DELTA / U for r in mine],
                         yerr=[2 * r["stderr"] * DELTA / U for r in mine], fmt="o", ms=4,
                         color=colour,
                         label=f"{law}, measured (both layers, {len(GROWTH_SEEDS)} seeds)")
        rest = [r for r in found if not r["shear"]]
        if rest:
            axes[0].plot([r["Re"] for r in rest], [r["rate"] * DELTA / U for r in rest], "o",
                         ms=4, mfc="none", color=colour, label=f"{law}, the same fit at rest")
        theory = np.mean([r["theory"] for r in mine])
        k = mine[0]["k_delta"] / DELTA
        for shear, style in ((1, "-"), (0, ":")):
            paths = [p for p in sorted(MODES.glob(f"{law}-*.modes"))
                     if p.stem.endswith("-rest") != bool(shear)]
            for n, path in enumerate(paths):
                series = np.loadtxt(path)
                for column in (1, 3):
                    Y = np.hypot(series[:, column], series[:, column + 1])
                    first = n == 0 and column == 1
                    axes[2].plot(series[:, 0], k * Y, color=colour, ls=style, lw=0.7, alpha=0.7,
                                 label=(law if shear else f"{law} at rest") if first else None)
        t = np.linspace(0, GROWTH_TIME, 50)
        end = np.mean([r["t_to"] for r in mine])
        axes[2].plot(t, LINEAR * np.exp(theory * (t - end)), color=colour,
                     ls="--", lw=1.2, label=f"{law}: slope of the theory")
    axes[0].set_xscale("log")
    axes[0].set_xlabel("Re = U delta / nu")
    axes[0].set_ylabel("growth rate x delta / U")
    axes[0].legend(fontsize=7)
    axes[2].set_yscale("log")
    axes[2].axhline(LINEAR, color="gray", ls=":", lw=1)
    axes[2].set_xlabel("time")
    axes[2].set_ylabel("k |displacement mode|")
    axes[2].legend(fontsize=7)
    verdicts, control = ip2_verdict(layer_rows)
    axes[1].scatter([r["Ma"] for r, _ in verdicts], [r["wave"] / control[r["rho"]]["wave"]
                                                     for r, _ in verdicts],
                    c=[r["clumping"] for r, _ in verdicts], cmap="viridis", s=30)
    axes[1].set_xscale("log")
    axes[1].axhline(0.5, color="gray", ls=":", lw=1)
    axes[1].set_xlabel("Mach number U / sqrt(T) of the IP2 streams at the end")
    axes[1].set_ylabel("interface wave / IP1's at the same density")
    fig.colorbar(axes[1].collections[0], ax=axes[1], label="clumping (1: ideal gas)")
    fig.tight_layout()
    fig.savefig(HERE / "kh-growth.png", dpi=90)
    plt.close(fig)


def gallery_lines(growth_rows, layer_rows, elapsed=None):
    g = growth_summary(growth_rows)
    table = ["| law | T during the run | Re = U delta / nu | k delta | runs' growth rates | "
             "coherent rate (bootstrap 95%) | Orr-Sommerfeld at its Re | coherent / theory | "
             "layer during the fit / delta | Orr-Sommerfeld at that thickness | "
             "inviscid 0.19 U / delta | layer at the end / delta |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for law, s in g.items():
        lo, hi = s["coherent_interval"]
        table.append(f"| {law} | {s['T']:.3f} | {s['Re']:.1f} | {s['k']:.3f} | "
                     f"{s['rate'][0]:.4f} +- {s['rate'][1]:.4f} | {s['coherent']:.4f} "
                     f"({lo:.4f}-{hi:.4f}) | {s['theory']:.4f} | {s['coherent_ratio']:.2f} | "
                     f"{s['delta_fit']:.2f} | {s['theory_fit']:.4f} | "
                     f"{s['michalke']:.4f} | {s['delta_end']:.2f} |")
    verdicts, control = ip2_verdict(layer_rows)
    sweep = ["| law | density | starting T | Z | Dv | mixing | interface wave | its growth rate | "
             "T at the end | Ma = U / sqrt(T) | clumping | rolls up |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(control.values(), key=lambda r: r["rho"]):
        sweep.append(f"| ip1 | {r['rho']:g} | {r['T0']:g} | | | {r['mixing']:.2f} | "
                     f"{r['wave']:.2f} | {r['wave_rate']:.3f} | {r['T_end']:.3f} | | "
                     f"{r['clumping']:.2f} | yes (control) |")
    for r, rolls in verdicts:
        sweep.append(f"| ip2 | {r['rho']:g} | {r['T0']:g} | {r['Z']:g} | {r['Dv']:g} | "
                     f"{r['mixing']:.2f} | {r['wave']:.2f} | {r['wave_rate']:.3f} | "
                     f"{r['T_end']:.4f} | {r['Ma']:.1f} | {r['clumping']:.2f} | "
                     f"{'yes' if rolls else 'no'} |")
    # two rows (layers) per growth run
    took = run_time(elapsed, sum(r["wall_s"] for r in growth_rows) / 2 +
                    sum(r["wall_s"] for r in layer_rows))
    return section("kelvin-helmholtz-theory", "python/meso_luciani/studies/kelvin_helmholtz.py", [
        "## kelvin-helmholtz-theory: growth against linear theory, and the IP2 question", "",
        f"Shear layers U tanh(y / delta) of the warm fluid laws (IP1 at T {GROWTH_T['ip1']}, "
        f"IP4 at {GROWTH_T['ip4']}; U {U}, delta {DELTA}, density 1, dt {GROWTH_DT}) in "
        "`examples/kelvin-helmholtz/in.kelvin-helmholtz-linear`, the base flow "
        "held against viscous spreading by a body force -m nu u'' with nu from the "
        "fluid-properties section (that it holds an unkicked layer is tested), "
        "each run kicked at the fastest wavenumber at its Reynolds number, in antithetic pairs "
        f"(the same thermal start kicked at +-{KICK} U: half their difference cancels the "
        "thermal long waves, which the instability amplifies too).  The growth rate is that of "
        "the mode Y of the particles' vertical displacement since the kick: the slope of "
        f"ln |Y| from where k |Y| passes {EARLY}, and no earlier than t {TRANSIENT:.0f} (past "
        "the kick's transient), to where it "
        f"passes {LINEAR} "
        f"({len(GROWTH_SEEDS)} seeds, both layers, 95% intervals; and the rate of the seeds' "
        "mean complex mode, with a bootstrap interval over seeds).  Theory: "
        "the viscous Orr-Sommerfeld problem of the tanh layer (`meso_luciani.stability`, "
        "Chebyshev collocation, which gives Michalke's inviscid 0.1897 at k delta 0.4446 as "
        "its test), at the Re of the temperature each run had.  Mach number U / c_T: "
        "0.3 (c_T from the fluid-properties section).", "",
        "![growth against theory; IP2 sweep](../examples/kelvin-helmholtz/kh-growth.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies kelvin-helmholtz` ({took}).",
        "", *table, "", growth_paragraph(g), "", *control_paragraph(g),
        "The IP2 question, in the periodic layer of the kelvin-helmholtz section (U 1, 160 x 80, "
        "perturbed at wavelength 80): IP2 swept in density, starting temperature, Z and Dv, "
        "beside IP1 at each density.  'Rolls up': the interface wave at least half IP1's at the "
        "same density, and growing.  The temperature is the thermal one at the end (velocities "
        "about the mean of 4 x 4 cells); IP2's only pressure is rho T, so its sound speed is "
        "sqrt(T); clumping is the variance of the count in 2 x 2 cells over its mean (1 for an "
        "ideal gas).", "", *sweep, "",
        *ip2_paragraph(verdicts, control), ""])


def growth_paragraph(g):
    """What the growth table says, from its numbers: the verdict is the runs' own rates'
    95% interval against the Orr-Sommerfeld rate at the layer's starting thickness."""
    out, agree = [], []
    for law, s in g.items():
        mean, half = s["rate"]
        inside = mean - half <= s["theory"] <= mean + half
        agree.append(inside)
        lo, hi = s["coherent_interval"]
        coherent = ("includes" if lo <= s["theory"] <= hi else
                    "lies below" if hi < s["theory"] else "lies above")
        out.append(f"{law}: the runs' rates are {s['ratio']:.2f} +- {half / s['theory']:.2f} "
                   f"of the Orr-Sommerfeld rate at its Re (95% interval over "
                   f"{2 * s['seeds']} layers: it {'includes' if inside else 'excludes'} "
                   f"the theory); the seeds' mean complex mode grows at "
                   f"{s['coherent_ratio']:.2f} of it (its bootstrap interval {coherent} the "
                   "theory)")
    closing = ("The runs' 95% intervals include the Orr-Sommerfeld rate of the tanh layer, with "
               "the viscosity measured in the fluid-properties section, for both laws" if
               all(agree) else "The runs' rates disagree with linear theory for some law")
    closing += (" (the at-rest control below shows how much of the fitted rate is there without "
                "any instability)." if all("rest" in s for s in g.values()) else ".")
    fit_span = math.log(LINEAR / EARLY) / np.mean([s["rate"][0] for s in g.values()])
    thick = "; ".join(f"{law} {s['delta_fit']:.2f} delta on average, where the theory gives "
                      f"{s['rate'][0] / s['theory_fit']:.2f} times less than measured"
                      for law, s in g.items())
    return ("; ".join(out) + ".  " + closing + f"  The kick is {KICK} U: at 0.02 U (this "
            "study's earlier setting) the kicked mode was no larger than the thermal waves of "
            "the same wavelength, the layer thickened by their mixing before the mode was "
            "measured, and the rates came out below the theory.  The growth is slow at these "
            f"Re (from k |Y| {EARLY} to {LINEAR} takes {fit_span:.0f} time units at the runs' "
            "mean rate), so the layer still thickens during the fit, most of it late, when the "
            f"mode is large ({thick}).  So the measured rates compare with the theory at the "
            "starting thickness, which the layer has in the fit's early part, and not with the "
            "theory at the fit's mean thickness.  The coherent rate is lower than the runs' "
            "rates, which fits the seeds' phases drifting apart (their mean then grows more "
            "slowly than each; not measured).  The layers end "
            f"{min(s['delta_end'] for s in g.values()):.2f} to "
            f"{max(s['delta_end'] for s in g.values()):.2f} delta thick: the body force holds an "
            "unkicked layer (test_kelvin_helmholtz_theory.py), but once the mode grows, its "
            "Reynolds stress thickens the mean flow.")


def separated(s):
    """Whether the sheared runs' 95% interval lies wholly above the at-rest control's."""
    (mean, half), (rest, rest_half) = s["rate"], s["rest"]
    return mean - half > rest + rest_half


def control_paragraph(g):
    """The at-rest control, if it ran: what the same fit finds where no instability can grow,
    and whether the sheared runs stand above it."""
    if not all("rest" in s for s in g.values()):
        return []
    parts = []
    for law, s in g.items():
        rest, half = s["rest"]
        coherent, (lo, hi) = s["rest_coherent"]
        parts.append(f"{law}: the fit finds a rate in {s['rest_found']} of {s['rest_layers']} "
                     f"layers, {rest:.4f} +- {half:.4f} ({rest / s['rate'][0]:.2f} of the "
                     f"sheared runs'; coherent {coherent:.4f}, bootstrap {lo:.4f}-{hi:.4f}); "
                     f"separated from the sheared runs: {'yes' if separated(s) else 'no'}")
    # the time over which a fluid at rest damps the kick's velocity at the wavenumber
    damping = max(1.0 / (s["nu"] * (s["k"] / DELTA) ** 2) for s in g.values())
    apart = [law for law, s in g.items() if separated(s)]
    within = [law for law in g if law not in apart]
    floor = min(s["rest"][0] / s["rate"][0] for s in g.values())
    if not within:
        verdict = ("The sheared runs' rates stand above the control's for both laws, but the "
                   f"control's are {floor:.2f} of them or more: ")
    else:
        verdict = (f"The sheared runs' rates stand above the control's for "
                   f"{' and '.join(apart) or 'neither law'}, not beyond the intervals for "
                   f"{' and '.join(within)}; the control's are {floor:.2f} of the sheared ones "
                   "or more: ")
    verdict += ("in a fluid at rest |Y| too rises from 0.03 to 0.3 within the run, because the "
                "displacement integrates the kick's own velocity, which viscosity damps only "
                f"over 1 / (nu k^2), up to {damping:.0f} time units here, and the antithetic "
                "pair's runs drift apart besides.  So the fitted rate is the instability on top "
                "of a floor of the same size, and its agreement with Orr-Sommerfeld above is no "
                "measurement of the instability's rate: that needs the mode to outgrow the floor "
                "by several e-foldings (a larger Re, or a kick shaped as the eigenmode), which "
                "was not run.")
    return ["The at-rest control: the same runs (seeds, kick, fit) with the base flow and its "
            "body force off (`-var shear 0`), where the tanh layer's instability cannot grow.  "
            + "; ".join(parts) + ".  " + verdict, ""]


def ip2_paragraph(verdicts, control):
    """What the IP2 sweep says, from its numbers."""
    rolled = [r for r, rolls in verdicts if rolls]
    mach = [r["Ma"] for r, _ in verdicts]
    cold = [r for r, _ in verdicts if r["T0"] < 1]
    hot = [r for r, _ in verdicts if r["T0"] >= 1]
    text = (f"IP2 rolls up by this criterion at {len(rolled)} of its {len(verdicts)} points"
            + (" (" + "; ".join(f"density {r['rho']:g}, starting T {r['T0']:g}, Z {r['Z']:g}, "
                                f"Dv {r['Dv']:g}: wave {r['wave']:.2f} against IP1's "
                                f"{control[r['rho']]['wave']:.2f}, ending at Mach "
                                f"{r['Ma']:.0f}" for r in rolled) + "; whether that wave is a "
                                "billow was not checked: no picture of it is made here)"
               if rolled else "") +
            f".  Every IP2 layer ends cold: T {min(r['T_end'] for r, _ in verdicts):.1e} to "
            f"{max(r['T_end'] for r, _ in verdicts):.1e}, so its streams end at Mach "
            f"{min(mach):.0f} to {max(mach):.0f} against its only pressure, rho T.  Started "
            f"cold, it stays about as even as the lattice it started on (clumping "
            f"{min(r['clumping'] for r in cold):.2f} to {max(r['clumping'] for r in cold):.2f}, "
            f"an ideal gas's being 1); started hot (T {hot[0]['T0']:g}), the dashpots take the "
            f"heat out within the run and it clumps ({min(r['clumping'] for r in hot):.1f} to "
            f"{max(r['clumping'] for r in hot):.1f}), its marker mixing then coming from the "
            "thermal flight of the start, not from billows.  IP1, the control, ends at T "
            f"{min(r['T_end'] for r in control.values()):.2f} to "
            f"{max(r['T_end'] for r in control.values()):.2f}.  A supersonic shear layer is "
            "stabilised (compressible mixing layers grow several times more slowly than "
            "incompressible ones once the convective Mach number nears 1; Papamoschou and "
            "Roshko 1988), and IP2's is hypersonic whatever it starts at.  So the paper's claim "
            "needs pressure that stays, which IP2 lacks and IP4's repulsion beyond Dv gives.")
    return [text]


class KelvinHelmholtz(Study):
    """Its rows are (the growth runs' rows, the IP2 sweep's)."""
    name = "kelvin-helmholtz-theory"

    def options(self, parser):
        parser.add_argument("--growth-only", action="store_true",
                            help="rerun the growth runs only; the IP2 sweep is the committed CSV's")
        parser.add_argument("--controls-only", action="store_true",
                            help="rerun the at-rest controls only; the rest is the committed CSVs'")

    def jobs(self, args, done):
        controls = [(growth_run, (law, seed), {"shear": 0}) for law in GROWTH_LAWS
                    for seed in GROWTH_SEEDS]
        growth = controls if args.controls_only else (
            [(growth_run, (law, seed)) for law in GROWTH_LAWS for seed in GROWTH_SEEDS] + controls)
        layers = [] if args.growth_only or args.controls_only else (
            [(layer_run, ("ip2", *point)) for point in IP2_SWEEP] +
            [(layer_run, ("ip1", rho, 0.01, 0, 0)) for rho in (1.0, 2.0)])
        self.growth_jobs = len(growth)
        return growth + layers

    def run(self, job):
        return job[0](*job[1], self.command, self.env, **(job[2] if len(job) > 2 else {}))

    def rows(self, results, done, args):
        growth_rows = [row for rows in results[:self.growth_jobs] for row in rows]
        if args.controls_only:
            growth_rows = [r for r in read(GROWTH_CSV) if r["shear"]] + growth_rows
        partial = args.growth_only or args.controls_only
        return growth_rows, read(IP2_CSV) if partial else results[self.growth_jobs:]

    def partial(self, args, done):   # the run time is then the CSVs' (the sweep's was not rerun)
        return args.growth_only or args.controls_only

    def read(self):
        return refit(read(GROWTH_CSV)), read(IP2_CSV)

    def write(self, rows):
        write(GROWTH_CSV, GROWTH_COLUMNS, rows[0])
        write(IP2_CSV, IP2_COLUMNS, rows[1])

    def draw(self, rows):
        draw(*rows)

    def section(self, rows, elapsed):
        return gallery_lines(*rows, elapsed)


STUDY = KelvinHelmholtz()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
