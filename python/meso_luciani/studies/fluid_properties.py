# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Each fluid law characterised with LAMMPS's own tools (issue 18, first part): IP1, IP2 and IP4
as the Kelvin-Helmholtz scene has them, at density 1 (lj units), in a periodic 2d box
(in.fluid-properties), no walls:
  * shear viscosity by homogeneous shear (Lees-Edwards images, fix deform ... remap v, a
    Langevin thermostat about the profile) at four temperatures, and at T 0.1 at two more shear
    rates; by Green-Kubo at constant energy (IP1 only: conservative); by reverse
    non-equilibrium (fix viscosity, Muller-Plathe) under a weak thermostat (IP1, IP4);
  * whether they agree: each Green-Kubo and Muller-Plathe value against the homogeneous-shear
    viscosity at its own temperature (a fit of ln eta against 1/T), the criterion: their mean
    ratio within 15% of 1;
  * the dashpots' share from g(r) (meso_luciani.fluid.dashpot_viscosity) and, for IP2, the
    g = 1 value pi rho^2 Z Dv^4 / 32;
  * the equation of state P(rho) at T 0.1, rho 0.8 to 1.2, and the isothermal sound speed
    c_T = sqrt(dP/drho) at rho 1.
Runs in the 29Aug2024 LAMMPS of `make plugin-lammps` (fix viscosity is in EXTRA-FIX, which
Debian's LAMMPS lacks), with the plugin loaded from LAMMPS_PLUGIN_PATH.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies fluid-properties            # ~15 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies fluid-properties --from-csv # redraw

Writes examples/fluid-properties/{fluid-properties.csv,fluid-properties.png} and the
fluid-properties section of doc/gallery.md.
"""

import math
import pathlib
import re
import subprocess
import tempfile
import time

import numpy as np


from meso_luciani.uncertainty import confidence_interval
from meso_luciani.docs import read_rows, run_time, section, write_rows
from meso_luciani.fluid import (dashpot_viscosity, green_kubo_viscosity,
                                isothermal_sound_speed, muller_plathe_viscosity)
from meso_luciani.studies import scene_folder

from meso_luciani.studies.runner import Study

HERE = scene_folder("fluid-properties")

# K, De, Z, Dv of each law, as in examples/kelvin-helmholtz
LAWS = {"ip1": (5.0, 1.2, 0.0, 0.0), "ip2": (0.0, 0.0, 0.3, 1.5), "ip4": (5.0, 1.2, 0.3, 0.8)}
SEEDS = (4767, 5113)
SHEAR_TEMPERATURES = (0.05, 0.075, 0.1, 0.125, 0.15)
# IP1 also hotter, for the von Karman sweep's high Reynolds numbers (IP4's dashpots cool it: a
# Langevin at 0.3 holds it near 0.19)
HOT_TEMPERATURES = (0.2, 0.25)
SHEAR_RATE, RATES = 0.02, (0.01, 0.03)
MP_TEMPERATURES, MP_DAMP = (0.1, 0.125, 0.15), 100
GK_TEMPERATURES = (0.08, 0.1, 0.12)
DENSITIES = (0.8, 0.9, 1.0, 1.1, 1.2)
HOT_DENSITIES = (0.9, 1.0, 1.1)   # IP1's c_T at HOT_TEMPERATURES
T, SIDE, TIME, DT, GK_EVERY = 0.1, 40, 800, 0.01, 2
GK_TIME = 3000               # Green-Kubo's noise falls as the run's square root
AGREE = 0.15
# the thermostat each method's runs are compared under (Green-Kubo's run at constant energy)
THERMOSTAT = {"shear": "langevin", "gk": "none", "mp": "langevin"}
CSV = HERE / "fluid-properties.csv"


def describe(law):
    K, De, Z, Dv = LAWS[law]
    return ", ".join(f"{name} {value:g}" for name, value in
                     (("K", K), ("De", De), ("Z", Z), ("Dv", Dv)) if value)


def measure(law, method, seed, variables, command, env, duration=None):
    """One run of in.fluid-properties and what it measured: a dict of the CSV's columns.
    `command` and `env` start a LAMMPS that has the plugin (tests pass build/lmp-meso's)."""
    K, De, Z, Dv = LAWS[law]
    duration = duration or (GK_TIME if method == "gk" else TIME)
    args = ["-var", "law", law, "-var", "method", method, "-var", "seed", str(seed),
            "-var", "side", str(SIDE), "-var", "time", str(duration), "-var", "dt", str(DT)]
    for key, value in variables.items():
        args += ["-var", key, str(value)]
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        result = subprocess.run(command + ["-in", str(HERE / "in.fluid-properties"), *args,
                                           "-log", "log.lammps", "-nocite"],
                                cwd=tmp, env=env, capture_output=True, text=True)
        out, folder = result.stdout, pathlib.Path(tmp)
        if result.returncode != 0:
            raise RuntimeError(f"{law} {method} {variables}: {out[-2000:]}{result.stderr[-500:]}")
        row = {"law": law, "method": method, "seed": seed, **key_of(variables),
               "eta": math.nan, "eta_dashpots": math.nan, "P": math.nan, "r2": math.nan,
               "profile_rate": math.nan}
        if method == "shear":
            m = re.search(r"^shear eta (\S+) T (\S+)", out, re.M)
            row.update(eta=float(m.group(1)), T=float(m.group(2)),
                       eta_dashpots=dashpot_viscosity(folder / "shear.rdf", 1.0, Z, Dv))
        elif method == "eos":
            m = re.search(r"^eos P (\S+) T (\S+)", out, re.M)
            row.update(P=float(m.group(1)), T=float(m.group(2)))
        elif method == "gk":
            m = re.search(r"^gk done T (\S+) area (\S+)", out, re.M)
            row["T"] = float(m.group(1))
            row["eta"] = green_kubo_viscosity(folder / "gk.correlation", float(m.group(2)),
                                              row["T"], DT)[0]
        else:
            m = re.search(r"^mp done T (\S+) Lx (\S+) Ly (\S+)", out, re.M)
            eta, _, rate, r2 = muller_plathe_viscosity(folder / "mp.flux", folder / "mp.profile",
                                                       float(m.group(2)), float(m.group(3)))
            row.update(eta=eta, T=float(m.group(1)), profile_rate=rate, r2=r2)
    row["wall_s"] = time.time() - start
    return row


def key_of(variables):
    """The settings of a run as the CSV has them (in.fluid-properties's defaults filled in)."""
    return {"target_T": variables.get("T", T), "rate": variables.get("rate", math.nan),
            "rho": variables.get("rho", 1.0), "damp": variables.get("damp", 10.0),
            "thermostat": variables.get("thermostat",
                                        "none" if variables.get("damp") == 0 else "langevin")}


def same_run(row, law, method, seed, variables):
    key = key_of(variables)
    return (row["law"], row["method"], row["seed"], row["thermostat"]) == \
        (law, method, seed, key["thermostat"]) and all(
            math.isclose(row[k], key[k]) or (math.isnan(row[k]) and math.isnan(key[k]))
            for k in ("target_T", "rate", "rho", "damp"))


def jobs():
    """(law, method, seed, variables) of every run of the study."""
    out = []
    for seed in SEEDS:
        for law in ("ip1", "ip4"):
            out += [(law, "shear", seed, {"T": t, "rate": SHEAR_RATE})
                    for t in SHEAR_TEMPERATURES]
            out += [(law, "mp", seed, {"T": t, "damp": MP_DAMP}) for t in MP_TEMPERATURES]
        out += [("ip1", "shear", seed, {"T": t, "rate": SHEAR_RATE}) for t in HOT_TEMPERATURES]
        out += [("ip1", "gk", seed, {"T": t, "damp": 0, "gk_every": GK_EVERY})
                for t in GK_TEMPERATURES]
        out += [(law, "shear", seed, {"T": T, "rate": r}) for law in LAWS for r in RATES]
        out += [("ip2", "shear", seed, {"T": T, "rate": SHEAR_RATE})]
    # the flawed thermostat, to show what it does to a dissipative law
    out += [("ip4", "shear", SEEDS[0], {"T": T, "rate": r, "thermostat": "nvt"}) for r in RATES]
    # the pressure is static: a strong thermostat holds even IP2's dissipative gas at T
    out += [(law, "eos", SEEDS[0], {"rho": rho, "damp": 0.1}) for law in LAWS
            for rho in DENSITIES]
    out += [("ip1", "eos", SEEDS[0], {"T": t, "rho": rho, "damp": 0.1})
            for t in HOT_TEMPERATURES for rho in HOT_DENSITIES]
    return out


COLUMNS = ["law", "method", "seed", "target_T", "rate", "rho", "damp", "thermostat", "eta",
           "eta_dashpots", "T", "P", "r2", "profile_rate", "wall_s"]


def write_csv(rows):
    write_rows(CSV, COLUMNS, rows)


def read_csv(path=CSV):
    return read_rows(path, text=("law", "method", "thermostat"))


def picked(rows, law, method, thermostat="langevin", **match):
    return [r for r in rows if r["law"] == law and r["method"] == method and
            r["thermostat"] == thermostat and all(math.isclose(r[k], v) for k, v in match.items())]


def viscosity_fit(rows, law):
    """ln eta quadratic in 1 / T through the homogeneous-shear runs at the standard rate: near
    straight (Arrhenius) over the cool liquid, flattening toward the kinetic floor where IP1 is
    hot (0.22 at T 0.2, 0.21 at 0.25).  Returns eta(T) and the range of T it was fitted over."""
    points = picked(rows, law, "shear", rate=SHEAR_RATE)
    temps = np.array([r["T"] for r in points])
    coefficients = np.polyfit(1.0 / temps, np.log([r["eta"] for r in points]), 2)
    return ((lambda t: math.exp(np.polyval(coefficients, 1.0 / t))),
            (float(temps.min()), float(temps.max())))


def sound_speed(rows, law, temperature):
    """c_T at rho 1 and at `temperature`, linear in T between the temperatures its equation of
    state was measured at (held at the nearest outside them)."""
    points = sorted({r["target_T"] for r in picked(rows, law, "eos")})
    speeds = []
    for t in points:
        eos = sorted((r["rho"], r["P"]) for r in picked(rows, law, "eos", target_T=t))
        speeds.append(isothermal_sound_speed([e[0] for e in eos], [e[1] for e in eos])[0])
    return float(np.interp(temperature, points, speeds))


def summary(rows):
    """Per law: the viscosities and how the methods compare, the EOS and c_T."""
    out = {}
    for law in LAWS:
        s = {}
        if law != "ip2":
            eta_at, span = viscosity_fit(rows, law)
            s.update(eta_at=eta_at, span=span, eta_T=eta_at(T))
            for method in ("gk", "mp"):
                mine = picked(rows, law, method, THERMOSTAT[method])
                ratios = [r["eta"] / eta_at(r["T"]) for r in mine]
                if ratios:
                    s[method] = {"ratio": confidence_interval(ratios),
                                 "worst": max(abs(x - 1) for x in ratios),
                                 "T": (min(r["T"] for r in mine), max(r["T"] for r in mine))}
        at_T = [r for r in picked(rows, law, "shear") if math.isclose(r["target_T"], T)]
        s["rates"] = {rate: confidence_interval([r["eta"] for r in at_T
                                                 if math.isclose(r["rate"], rate)])
                      for rate in sorted({r["rate"] for r in at_T})}
        s["T_at_target"] = confidence_interval([r["T"] for r in at_T])
        s["dashpots"] = confidence_interval([r["eta_dashpots"] for r in at_T])
        eos = sorted((r["rho"], r["P"], r["T"]) for r in picked(rows, law, "eos", target_T=T))
        s["eos"] = eos
        s["c"], s["slope"] = isothermal_sound_speed([e[0] for e in eos], [e[1] for e in eos])
        out[law] = s
    K, De, Z, Dv = LAWS["ip2"]
    out["ip2"]["eta_ideal"] = math.pi * Z * Dv ** 4 / 32.0
    out["ip2"]["eta_T"] = confidence_interval([r["eta"] for r in picked(rows, "ip2", "shear")])[0]
    return out


def agreement(s):
    """Whether the Green-Kubo and the Muller-Plathe viscosities of a law are on average within
    AGREE of the homogeneous-shear viscosity at their own temperatures."""
    return all(abs(s[m]["ratio"][0] - 1.0) <= AGREE for m in ("gk", "mp") if m in s)


def agrees(law, s):
    """The table's verdict: IP2's second way is the analytic dashpot viscosity of g = 1."""
    if law == "ip2":
        close = abs(s["eta_T"] / s["eta_ideal"] - 1.0) <= AGREE
        return f"{'yes' if close else 'no'}: pi rho^2 Z Dv^4 / 32 = {s['eta_ideal']:.3f}"
    return "yes" if agreement(s) else "no"


def draw(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    stats_ = summary(rows)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    marks = {"shear": "o", "gk": "s", "mp": "^"}
    names = {"shear": "homogeneous shear", "gk": "Green-Kubo (NVE)",
             "mp": "Muller-Plathe"}
    for k, law in enumerate(LAWS):
        colour = f"C{k}"
        for method, mark in marks.items():
            mine = picked(rows, law, method, THERMOSTAT[method])
            if mine:
                axes[0].plot([r["T"] for r in mine], [r["eta"] for r in mine], mark,
                             color=colour, mfc="none" if method != "shear" else colour, ms=5,
                             label=f"{law}, {names[method]}")
        if "eta_at" in stats_[law]:
            grid = np.linspace(*stats_[law]["span"], 50)
            axes[0].plot(grid, [stats_[law]["eta_at"](t) for t in grid], "-", color=colour,
                         lw=1)
        eos = stats_[law]["eos"]
        axes[1].plot([e[0] for e in eos], [e[1] for e in eos], "o-", color=colour,
                     label=f"{law} ({describe(law)})")
    axes[0].axhline(stats_["ip2"]["eta_ideal"], color="C1", ls=":", lw=1,
                    label="ip2, pi rho^2 Z Dv^4/32 (g = 1)")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("temperature during the run")
    axes[0].set_ylabel("shear viscosity (lj, 2d)")
    axes[0].legend(fontsize=6, ncol=2)
    axes[1].plot(DENSITIES, [rho * T for rho in DENSITIES], "k--", lw=1, label="rho T (ideal)")
    axes[1].set_xlabel("number density rho")
    axes[1].set_ylabel(f"pressure at T = {T}")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "fluid-properties.png", dpi=90)
    plt.close(fig)


def interval(pair, digits=3):
    mean, half = pair
    return f"{mean:.{digits}f} +- {half:.{digits}f}" if math.isfinite(half) else \
        f"{mean:.{digits}f}"


def gallery_lines(rows, elapsed=None):
    st = summary(rows)
    table = ["| law | coefficients | eta at T 0.1 (shear) | eta at shear rates "
             + ", ".join(f"{r:g}" for r in (RATES[0], SHEAR_RATE, RATES[1]))
             + " | Green-Kubo / shear at its T | Muller-Plathe / shear at its T | agree "
             f"(mean within {AGREE:.0%}) | dashpots' share (g(r)) | dP/drho at rho 1 | c_T |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for law, s in st.items():
        ratio = {m: (f"{interval(s[m]['ratio'], 2)}, worst {s[m]['worst']:.0%} (T "
                     f"{s[m]['T'][0]:.3f}-{s[m]['T'][1]:.3f})" if m in s else "not valid here")
                 for m in ("gk", "mp")}
        rates = ", ".join(interval(v) for v in s["rates"].values())
        table.append(
            f"| {law} | {describe(law)} | {s['eta_T']:.3f} | {rates} | {ratio['gk']} | "
            f"{ratio['mp']} | {agrees(law, s)} | {interval(s['dashpots'], 4)} | "
            f"{s['slope']:.3f} | {s['c']:.3f} |")
    eos = ["| rho | " + " | ".join(f"{law} P (T)" for law in LAWS) + " |",
           "|---" * (len(LAWS) + 1) + "|"]
    for k, rho in enumerate(DENSITIES):
        eos.append(f"| {rho:g} | " + " | ".join(
            f"{st[law]['eos'][k][1]:.4f} ({st[law]['eos'][k][2]:.3f})" for law in LAWS) + " |")
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    ip2 = st["ip2"]
    nvt = {r["rate"]: r["eta"] for r in picked(rows, "ip4", "shear", thermostat="nvt")}
    return section("fluid-properties", "python/meso_luciani/studies/fluid_properties.py", [
        "## fluid-properties: viscosity, equation of state and sound speed of the fluid laws", "",
        "Not a figure of the paper: what the Reynolds and Mach numbers of the flow scenes are "
        f"made of.  IP1, IP2 and IP4 as the Kelvin-Helmholtz scene has them, density 1, a "
        f"periodic 2d box ({SIDE} x {SIDE}; Muller-Plathe {SIDE} x {2 * SIDE}), no walls, "
        f"{len(SEEDS)} seeds, LAMMPS 29Aug2024 (`examples/fluid-properties`).  Viscosity three "
        "ways: homogeneous shear between Lees-Edwards images (`fix deform ... remap v`, eta = "
        f"-<Pxy>/rate, a Langevin thermostat about the profile, damp 10) at "
        f"{len(SHEAR_TEMPERATURES)} temperatures (IP1 at "
        f"{len(SHEAR_TEMPERATURES) + len(HOT_TEMPERATURES)}, up to {max(HOT_TEMPERATURES)}); "
        "Green-Kubo (`fix ave/correlate` of Pxy and (Pxx-Pyy)/2 at constant energy: only for "
        "IP1, whose forces are conservative); reverse non-equilibrium (`fix viscosity`, "
        f"Langevin damp {MP_DAMP}).  The viscosity depends steeply on temperature (Arrhenius-like: "
        "ln eta is nearly straight in 1/T, flattening where IP1 is hot), and each method heats "
        "differently, so each Green-Kubo and Muller-Plathe value is compared with the shear "
        "viscosity at its own temperature, from a fit of ln eta quadratic in 1/T through the "
        "shear runs.", "",
        "![fluid properties](../examples/fluid-properties/fluid-properties.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies fluid-properties` ({took}).",
        "", *table, "",
        f"Equation of state at T = {T} (a strong Langevin, damp 0.1, holds even IP2 there; the "
        "temperature reached in brackets):", "", *eos, "",
        "A thermostat must not rescale every velocity here (`fix nvt`, `fix nvt/sllod`, which "
        "`-var thermostat nvt` keeps): the dashpots dissipate, and the rescaling hands the heat "
        "back coherently, into long waves the dashpots barely damp.  Under `fix nvt/sllod` IP4 "
        f"shows a viscosity {nvt[0.01]:.2f} at rate 0.01 and {nvt[0.03]:.2f} at 0.03, a shear "
        f"stress that hardly depends on the rate ({nvt[0.01] * 0.01:.4f} and "
        f"{nvt[0.03] * 0.03:.4f}), where the Langevin gives "
        f"{st['ip4']['rates'][0.01][0]:.2f} and {st['ip4']['rates'][0.03][0]:.2f}.  The "
        "Langevin's noise heats each particle on its own.", "",
        f"IP4's dashpots carry {st['ip4']['dashpots'][0] / st['ip4']['eta_T']:.1%} of its "
        "viscosity: pairs rarely come within Dv = 0.8 at this density (g(r) < 1 there), so its "
        "viscosity is its collisions', like IP1's at the same temperature.  IP2's viscosity, "
        f"{ip2['eta_T']:.3f} at every rate, is what the dashpots give with g = 1 "
        f"(pi rho^2 Z Dv^4 / 32 = {ip2['eta_ideal']:.3f}).  Its measured g(r) is not 1: the "
        f"particles cluster (the g(r) integral gives {ip2['dashpots'][0]:.3f}), but the pairs "
        "of a cluster move together and do not strain their dashpots.  IP2 has no pressure but "
        "the kinetic rho T (the column above), and under shear its dashpots cool it to T "
        f"{ip2['T_at_target'][0]:.3f} against a thermostat at {T}: a dissipative gas without "
        "pressure support, which clusters.  Muller-Plathe cannot measure it (its profile is not "
        "straight), and its sound speed sqrt(T) goes to zero as it cools: a shear layer of IP2 "
        "is hypersonic.", ""])


class FluidProperties(Study):
    name, missing = "fluid-properties", True

    def jobs(self, args, done):
        return [job for job in jobs() if not any(same_run(r, *job) for r in done)]

    def run(self, job):
        return measure(*job, self.command, self.env)

    def report(self, count, total, job, row):
        print(f"{count}/{total}: {row}", flush=True)

    def read(self):
        return read_csv()

    def write(self, rows):
        write_csv(rows)

    def draw(self, rows):
        draw(rows)

    def section(self, rows, elapsed):
        return gallery_lines(rows, elapsed)


STUDY = FluidProperties()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
