# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Each fluid law characterised with LAMMPS's own tools (issue 18, first part): IP1, IP2 and IP4
as the Kelvin-Helmholtz scene has them, at density 1 and temperature 0.1 (lj units), in a
periodic 2d box (in.fluid-properties):
  * shear viscosity two ways: homogeneous shear (fix deform + fix nvt/sllod) at two shear rates,
    and reverse non-equilibrium (fix viscosity, Muller-Plathe), 3 seeds each, 95% intervals;
  * the equation of state P(rho) at the same temperature, rho 0.8 to 1.2;
  * the isothermal sound speed c_T = sqrt(dP/drho) at rho 1 (meso_luciani.fluid), and the Mach
    number of the Kelvin-Helmholtz scene's stream speed U = 1 against it.
Runs in the 29Aug2024 LAMMPS of `make plugin-lammps` (fix viscosity is in EXTRA-FIX, which
Debian's LAMMPS lacks), with the plugin loaded from LAMMPS_PLUGIN_PATH.

  PYTHONPATH=python /usr/bin/python3 examples/fluid-properties/study.py            # ~3 min
  PYTHONPATH=python /usr/bin/python3 examples/fluid-properties/study.py --from-csv # redraw

Writes examples/fluid-properties/{fluid-properties.csv,fluid-properties.png} and the
fluid-properties section of doc/gallery.md.
"""

import argparse
import concurrent.futures
import csv
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from meso_luciani.analysis import confidence_interval  # noqa: E402
from meso_luciani.docs import publish, section  # noqa: E402
from meso_luciani.fluid import isothermal_sound_speed, muller_plathe_viscosity  # noqa: E402

LAWS = {"ip1": "K 5, De 1.2", "ip2": "Z 0.3, Dv 1.5", "ip4": "K 5, De 1.2, Z 0.3, Dv 0.8"}
SEEDS = (4767, 5113, 6271)
RATES = (0.005, 0.01)
DENSITIES = (0.8, 0.9, 1.0, 1.1, 1.2)
T, SIDE, KH_U = 0.1, 40, 1.0
CSV = HERE / "fluid-properties.csv"
BUILD = pathlib.Path(os.environ.get("MESO_LUCIANI_BUILD", ROOT / "build"))


def lammps():
    """The plugin LAMMPS and the environment that auto-loads our plugin in it."""
    folder = pathlib.Path((BUILD / "plugin-lammps-dir").read_text().strip())
    env = dict(os.environ, LAMMPS_PLUGIN_PATH=str(BUILD / "plugin-lammps"),
               LD_LIBRARY_PATH=str(folder), OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return [str(folder / "lmp")], env


def run(job):
    """One run of in.fluid-properties: a row of the CSV."""
    law, method, seed, value = job
    command, env = lammps()
    extra = {"sllod": ["-var", "rate", str(value)], "eos": ["-var", "rho", str(value)],
             "mp": []}[method]
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        result = subprocess.run(command + ["-in", str(HERE / "in.fluid-properties"), "-var", "law",
                                           law, "-var", "method", method, "-var", "seed", str(seed),
                                           "-var", "T", str(T), "-var", "side", str(SIDE), *extra,
                                           "-log", "log.lammps", "-nocite"],
                                cwd=tmp, env=env, capture_output=True, text=True)
        out = result.stdout
        if result.returncode != 0:
            raise RuntimeError(f"{job}: {out[-2000:]}{result.stderr[-500:]}")
        row = {"law": law, "method": method, "seed": seed, "value": value, "wall_s": 0.0}
        if method == "sllod":
            m = re.search(r"^sllod eta (\S+) T (\S+)", out, re.M)
            row.update(eta=float(m.group(1)), T=float(m.group(2)), P=math.nan, r2=math.nan)
        elif method == "eos":
            m = re.search(r"^eos P (\S+) T (\S+)", out, re.M)
            row.update(eta=math.nan, T=float(m.group(2)), P=float(m.group(1)), r2=math.nan)
        else:
            m = re.search(r"^mp done T (\S+)", out, re.M)
            eta, _, _, r2 = muller_plathe_viscosity(pathlib.Path(tmp) / "mp.flux",
                                                    pathlib.Path(tmp) / "mp.profile", SIDE,
                                                    2 * SIDE)
            row.update(eta=eta, T=float(m.group(1)), P=math.nan, r2=r2)
    row["wall_s"] = time.time() - start
    return row


def jobs():
    out = []
    for law in LAWS:
        out += [(law, "sllod", s, r) for r in RATES for s in SEEDS]
        out += [(law, "mp", s, 0) for s in SEEDS]
        out += [(law, "eos", SEEDS[0], rho) for rho in DENSITIES]
    return out


def run_all(workers):
    rows, start = [], time.time()
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        for row in pool.map(run, jobs()):
            rows.append(row)
            print(f"{len(rows)}: {row}", flush=True)
    return rows, time.time() - start


COLUMNS = ["law", "method", "seed", "value", "eta", "T", "P", "r2", "wall_s"]


def write_csv(rows):
    with open(CSV, "w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS)
        writer.writeheader()
        writer.writerows({k: r[k] for k in COLUMNS} for r in rows)


def read_csv():
    with open(CSV) as f:
        return [{k: (v if k in ("law", "method") else float(v)) for k, v in r.items()}
                for r in csv.DictReader(f)]


def summary(rows):
    """Per law: viscosities (mean, half-width) by method and rate, EOS, c_T, Ma."""
    out = {}
    for law in LAWS:
        mine = [r for r in rows if r["law"] == law]
        eta = {f"sllod {rate:g}": confidence_interval([r["eta"] for r in mine if r["method"] ==
                                                       "sllod" and r["value"] == rate])
               for rate in RATES}
        eta["mp"] = confidence_interval([r["eta"] for r in mine if r["method"] == "mp"])
        eos = sorted((r["value"], r["P"]) for r in mine if r["method"] == "eos")
        c, slope = isothermal_sound_speed([e[0] for e in eos], [e[1] for e in eos])
        temps = [r["T"] for r in mine if r["method"] != "eos"]
        out[law] = {"eta": eta, "eos": eos, "c": c, "slope": slope, "Ma": KH_U / c,
                    "T": (min(temps), max(temps))}
    return out


def draw(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    stats = summary(rows)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for k, (law, s) in enumerate(stats.items()):
        labels = list(s["eta"])
        axes[0].errorbar(np.arange(len(labels)) + 0.1 * k, [s["eta"][m][0] for m in labels],
                         yerr=[s["eta"][m][1] for m in labels], fmt="o", capsize=3,
                         label=f"{law} ({LAWS[law]})")
        axes[0].set_xticks(range(len(labels)))
        axes[0].set_xticklabels(["SLLOD rate " + m.split()[1] if m != "mp" else "Muller-Plathe"
                                 for m in labels], fontsize=7)
        axes[1].plot([e[0] for e in s["eos"]], [e[1] for e in s["eos"]], "o-", label=law)
    axes[1].plot(DENSITIES, [rho * T for rho in DENSITIES], "k--", lw=1, label="rho T (ideal)")
    axes[0].set_ylabel("shear viscosity (lj, 2d), mean +- 95%")
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("number density rho")
    axes[1].set_ylabel(f"pressure at T = {T}")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "fluid-properties.png", dpi=90)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    stats = summary(rows)
    table = ["| law | coefficients | eta SLLOD rate 0.005 | eta SLLOD rate 0.01 | "
             "eta Muller-Plathe | agree (95%) | T during the runs | dP/drho at rho 1 | c_T | "
             "Ma of U = 1 |", "|---|---|---|---|---|---|---|---|---|---|"]
    for law, s in stats.items():
        e = s["eta"]
        lo = max(v[0] - v[1] for v in e.values())
        hi = min(v[0] + v[1] for v in e.values())
        agree = "yes" if lo <= hi else "no"
        table.append(f"| {law} | {LAWS[law]} | " + " | ".join(
            f"{e[m][0]:.3f} +- {e[m][1]:.3f}" for m in e) +
            f" | {agree} | {s['T'][0]:.3f} to {s['T'][1]:.3f} | {s['slope']:.3f} | "
            f"{s['c']:.3f} | {s['Ma']:.1f} |")
    eos = ["| rho | " + " | ".join(LAWS) + " |", "|---" * (len(LAWS) + 1) + "|"]
    for k, rho in enumerate(DENSITIES):
        eos.append(f"| {rho:g} | " + " | ".join(f"{stats[law]['eos'][k][1]:.4f}" for law in LAWS)
                   + " |")
    run_time = (f"{elapsed / 60:.0f} min on 2 cores" if elapsed else
                f"{sum(r['wall_s'] for r in rows) / 120:.0f} min on 2 cores, from the CSV's wall_s")
    return section("fluid-properties", "examples/fluid-properties/study.py", [
        "## fluid-properties: viscosity, equation of state and sound speed of the fluid laws", "",
        f"IP1, IP2 and IP4 as the Kelvin-Helmholtz scene has them, at density 1 and temperature "
        f"{T} in a periodic 2d box ({SIDE} x {SIDE}; Muller-Plathe {SIDE} x {2 * SIDE}), no "
        "walls.  Viscosity by homogeneous shear (`fix deform ... remap v`, `fix nvt/sllod`, eta "
        "= -<Pxy>/rate) at two rates, and by reverse non-equilibrium (`fix viscosity`, thermostat "
        "on vy only), 3 seeds each; the pressure at 5 densities (`fix nvt`); c_T = sqrt(dP/drho) "
        "at rho 1 (isothermal: the adiabatic sound speed is higher, so the Mach number here is "
        "an upper bound).  LAMMPS 29Aug2024.", "",
        "![fluid properties](../examples/fluid-properties/fluid-properties.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 examples/fluid-properties/study.py` ({run_time}).",
        "", *table, "", "Equation of state P(rho) at T = " + f"{T}:", "", *eos, "",
        "IP2 has no conservative force: its pressure is the kinetic rho T, the analytic check of "
        "the column (the dashpots' virial averages to zero at rest).  The Mach number of the "
        "Kelvin-Helmholtz streams (U = 1) against c_T says how compressible that scene is: above "
        "0.3 it is not the incompressible layer of linear theory.", ""])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--from-csv", action="store_true")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--gallery", default=str(ROOT / "doc" / "gallery.md"))
    args = parser.parse_args()
    elapsed = None
    if args.from_csv:
        rows = read_csv()
    else:
        rows, elapsed = run_all(args.jobs)
        write_csv(rows)
    draw(rows)
    publish(gallery_lines(rows, elapsed), args.gallery, "fluid-properties")


if __name__ == "__main__":
    main()
