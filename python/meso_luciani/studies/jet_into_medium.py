# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Jet into a medium, measured as a plane jet (issue 18, part 5): how its width and centreline
speed grow and fall with distance, against the laminar and the turbulent similarity laws.

The scene is examples/jet-into-medium/in.jet-into-medium (the channel, its inlet driving a band
at U and holding the rest at rest) with a medium equilibrated first: `settle` time units at rest
under a Langevin thermostat at T over all the fluid, then the jet starts and the clock restarts.
The fluid is IP1 (K 5, De 1.2) at T 0.2, whose nu(T) python/meso_luciani/studies/fluid_properties.py
measured; the jet is w = 4 wide at U = 0.75 (Ma 0.5, for the reason the von-karman-strouhal
section gives); the channel is 60 w long and 48 w wide.  LAMMPS's fix ave/chunk averages vx on
2 x 2 bins over the second half of the run.  Per station x (4 bins wide) after the inlet: the
centreline excess speed U_c (over the far field's, |y - y_c| > 0.35 Ly), the half-width b where
the excess falls to U_c / 2, and the kinematic momentum flux M = integral of excess^2 dy.

Similarity laws of a plane jet, with a virtual origin x0:
  laminar (Bickley 1937; Schlichting, Boundary-Layer Theory, the plane free jet):
      b = 3.203 (nu^2 (x - x0)^2 / M)^(1/3) ~ x^(2/3),  U_c = 0.4543 (M^2 / (nu (x - x0)))^(1/3)
  turbulent (self-similar; Pope, Turbulent Flows, 2000, section 5.2):
      b = S (x - x0), S ~ 0.10 ~ x^1,  U_c ~ x^(-1/2)
The fits b = a (x - x0)^n and U_c = c (x - x0)^m (x0 shared) give n and m per seed; the
verdict is which law's pair (2/3, -1/3) or (1, -1/2) the seeds' mean lies nearer, and the
laminar law's half-width with the measured nu and M is compared with the measured one.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies jet-into-medium             # ~12 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies jet-into-medium --from-csv  # redraw

Writes examples/jet-into-medium/{jet-spreading.csv,jet-spreading.png} and the
jet-into-medium-spreading section of doc/gallery.md.
"""

import csv
import math
import pathlib
import subprocess
import tempfile
import time

import numpy as np
from scipy import optimize


from meso_luciani.flow import thermal_temperature
from meso_luciani.readers import last_block, read_dump
from meso_luciani.uncertainty import confidence_interval
from meso_luciani.docs import read_rows, run_time, section, write_rows
from meso_luciani.studies import examples, scene_folder
from meso_luciani.studies import fluid_properties  # its measured nu(T) and c_T(T)

from meso_luciani.studies.runner import Study

HERE = scene_folder("jet-into-medium")

CSV = HERE / "jet-spreading.csv"
PROFILES = HERE / "jet-spreading-profiles.csv"
SEEDS = (5, 17, 29)
# A narrow jet, so that the far field where similarity can hold (x beyond ~5 w) lies well
# inside the channel, and a wide channel, so that the jet does not fill it there: a jet 12 wide
# (tried first) spreads to the walls within 15 w and stops, a confined jet
W, U, T, DT = 4, 0.75, 0.2, 0.04
LX, LY, INLET, CELL = 60 * W, 48 * W, 12, 2
TIME, SETTLE, STATION = 1200, 40, 8
FIT_FROM, FIT_TO = 6 * W, 45 * W          # stations used, in x after the inlet
FAR = 0.35                                # the far field: |y - y_c| > FAR Ly
LAMINAR, TURBULENT = (2 / 3, -1 / 3), (1.0, -0.5)
BICKLEY_WIDTH, BICKLEY_SPEED, SPREADING = 3.203, 0.4543, 0.10
MOMENTUM = 0.25    # how far the momentum flux may drift for a similarity law to apply


def variables(seed, time_=TIME, Lx=LX, Ly=LY):
    return {"law": "custom", "K": 5, "De": 1.2, "Z": 0, "Dv": 0, "U": U, "Lx": Lx, "Ly": Ly,
            "jet_width": W, "jet_y0": 0.5 * Ly - 0.5 * W, "jet_y1": 0.5 * Ly + 0.5 * W,
            "inlet": INLET, "temperature": T, "inlet_T": T, "settle": SETTLE, "time": time_,
            "dt": DT,
            "skin": 0.6, "profile_every": 10, "cell": CELL, "profile_stress": 1,
            "dump_count": 4, "seed": seed,
            "image": "no"}


def stations(profile, Lx, Ly):
    """(x, U_c, b, M, then the momentum budget) per station from the last block of the
    ave/chunk grid: x after the inlet, the centreline excess speed, the half-width, the
    kinematic momentum flux of the mean flow's excess, and integrals over the channel's whole
    width: the x-momentum flux int Pi_xx dy, its mean-flow part int n <vx>^2 dy, its kinetic
    fluctuations' part int n (<vx^2> - <vx>^2) dy (thermal and unsteady motion), and their
    anisotropic part int n (<vx'^2> - <vy'^2>) dy (the thermal part, isotropic, cancels: what
    is left is the unsteady flow's Reynolds stress).  Pi = -n x the mean stress*volume of
    compute stress/atom (kinetic part with the full velocity: mean flow, fluctuations, and
    the virial: pressure and viscous stress).  Free-slip walls and no force between the
    inlet's fringe and the channel's end: in a steady state int Pi_xx dy is the same at every
    station."""
    nx, ny = int(round(Lx / CELL)), int(round(Ly / CELL))
    vx = profile[:, 4].reshape(nx, ny)          # bin/2d x then y: y varies fastest
    n = profile[:, 6].reshape(nx, ny)
    pxx, pyy = (-n * profile[:, k].reshape(nx, ny) for k in (7, 8))
    vxx, vyy = (profile[:, k].reshape(nx, ny) for k in (9, 10))
    vy = profile[:, 5].reshape(nx, ny)
    y = (np.arange(ny) + 0.5) * CELL - 0.5
    yc = 0.5 * Ly - 0.5
    far = np.abs(y - yc) > FAR * Ly
    out = []
    for i0 in range(int(INLET / CELL), nx - STATION // CELL + 1, STATION // CELL):
        u = vx[i0:i0 + STATION // CELL].mean(axis=0)
        excess = u - u[far].mean()
        centre = np.abs(y - yc) < W
        peak = excess[centre].max()
        half = 0.5 * peak
        j = int(np.argmin(np.abs(y - yc)))
        up, down = j, j
        while up < ny - 1 and excess[up] > half:
            up += 1
        while down > 0 and excess[down] > half:
            down -= 1
        edge = (lambda a, b: y[a] + (half - excess[a]) / (excess[b] - excess[a]) * (y[b] - y[a]))
        b = 0.5 * (edge(up - 1, up) - edge(down + 1, down))
        x = (i0 + 0.5 * STATION / CELL) * CELL - INLET
        piece = slice(i0, i0 + STATION // CELL)

        def across(field):   # the station's integral over the channel's width
            return float(field[piece].mean(axis=0).sum() * CELL)

        out.append((x, peak, b, float(np.sum(excess[~far] ** 2) * CELL), across(pxx),
                    across(n * vx ** 2), across(n * (vxx - vx ** 2)),
                    across(n * ((vxx - vx ** 2) - (vyy - vy ** 2)))))
    return np.array(out)


def fitted(st, Lx=LX):
    """The stations the fits use: FIT_FROM..FIT_TO, clear of the inlet that the stream meets
    again at the channel's end, where the jet is still a jet (U_c above U / 10)."""
    return ((st[:, 0] >= FIT_FROM) & (st[:, 0] <= min(FIT_TO, Lx - INLET - 2 * W))
            & (st[:, 1] > 0.1 * U) & (st[:, 2] > 0))


def power_fits(st, Lx=LX):
    """b = a (x - x0)^n and U_c = c (x - x0)^m with a shared x0, over the fitted stations."""
    use = fitted(st, Lx)
    x, uc, b = st[use, 0], st[use, 1], st[use, 2]

    def model(xx, x0, la, n, lc, m):
        half = len(xx) // 2
        return np.concatenate([la + n * np.log(xx[:half] - x0), lc + m * np.log(xx[half:] - x0)])

    p, _ = optimize.curve_fit(model, np.concatenate([x, x]), np.log(np.concatenate([b, uc])),
                              p0=(-W, 0.0, 0.8, 0.0, -0.4),
                              bounds=([-20 * W, -10, 0, -10, -2], [x.min() - 1, 10, 2, 10, 0]))
    return {"x0": p[0], "n": p[2], "m": p[4]}


def analyse(seed, folder, time_=TIME, Lx=LX, Ly=LY):
    st = stations(last_block(folder / "jet-into-medium.profile", 3), Lx, Ly)
    temps = []
    for step, frame in sorted(read_dump(folder / "jet-into-medium.dump").items()):
        if step * DT < time_ / 2:
            continue
        jet = (np.abs(frame["y"] - 0.5 * Ly) < 2 * W) & (frame["x"] > INLET)
        temps.append(thermal_temperature(frame["x"][jet], frame["y"][jet] + 0.5,
                                         frame["vx"][jet], frame["vy"][jet], Lx, Ly))
    settled = [line.split() for line in (folder / "log.lammps").read_text().splitlines()]
    fit = power_fits(st, Lx)
    eta_at, span = fluid_properties.viscosity_fit(fluid_properties.read_csv(), "ip1")
    temperature = float(np.mean(temps))
    nu = eta_at(temperature)
    use = fitted(st, Lx)
    xs = st[use, 0] - fit["x0"]
    laminar_b = BICKLEY_WIDTH * (nu ** 2 * xs ** 2 / st[use, 3]) ** (1 / 3)
    laminar_u = BICKLEY_SPEED * (st[use, 3] ** 2 / (nu * xs)) ** (1 / 3)
    row = {"seed": seed, "T": temperature, "inside_fit": span[0] <= temperature <= span[1],
           "nu": nu, "Re": U * W / nu, "settle_T": settle_temperature(settled), **fit,
           "b_over_laminar": float(np.mean(st[use, 2] / laminar_b)),
           "uc_over_laminar": float(np.mean(st[use, 1] / laminar_u)),
           "spreading": float(np.polyfit(st[use, 0], st[use, 2], 1)[0]),
           "M_drift": float(st[use, 3][-1] / st[use, 3][0] - 1),
           **budget(st[use])}
    return row, st


def budget(st):
    """Where the mean flow's momentum goes, from the first fitted station to the last, each
    change over the mean flow's flux int n <vx>^2 dy at the first: of the whole width's flux
    int Pi_xx dy (zero in a steady state), of its mean-flow part, of the fluctuations'
    anisotropic part (the unsteady flow's Reynolds stress: the thermal motion, isotropic,
    cancels in it), and of the rest: the isotropic part of the fluctuations (the thermal
    pressure), the virial (pressure and viscous stress).  The rest is not split further: the
    jet heats the fluid, and the heat moves flux between the thermal and the virial pressure
    by several times the jet's own flux."""
    total, mean_flow, reynolds = st[:, 4], st[:, 5], st[:, 7]

    def change(column):
        return float((column[-1] - column[0]) / mean_flow[0])

    return {"flux_change": change(total), "mean_flow_change": change(mean_flow),
            "reynolds_change": change(reynolds), "flux_first": float(total[0]),
            "mean_flow_first": float(mean_flow[0]),
            "pressure_change": change(total - mean_flow - reynolds)}


def settle_temperature(lines):
    """The temperature at the end of the settling run: the last thermo row of the first run
    (the log's first 'Loop time' closes it)."""
    last = None
    for words in lines:
        if words[:2] == ["Loop", "time"]:
            return last
        if len(words) >= 5 and words[0].isdigit():
            try:
                last = float(words[1])
            except ValueError:
                pass
    return last


def run(seed, command, env, time_=TIME, Lx=LX, Ly=LY):
    start = time.time()
    args = [a for k, v in variables(seed, time_, Lx, Ly).items() for a in ("-var", k, str(v))]
    with tempfile.TemporaryDirectory() as tmp:
        result = subprocess.run(command + ["-in", str(HERE / "in.jet-into-medium"), "-var",
                                           "scenes", str(examples()), *args, "-log",
                                           "log.lammps", "-nocite", "-screen", "none"],
                                cwd=tmp, env=env, capture_output=True, text=True)
        if result.returncode != 0:
            log = pathlib.Path(tmp, "log.lammps")
            tail = log.read_text()[-2000:] if log.exists() else result.stdout[-2000:]
            raise RuntimeError(f"seed {seed}: {tail}{result.stderr[-500:]}")
        row, st = analyse(seed, pathlib.Path(tmp), time_, Lx, Ly)
    row["wall_s"] = time.time() - start
    return row, st


COLUMNS = ["seed", "T", "inside_fit", "nu", "Re", "settle_T", "x0", "n", "m", "b_over_laminar",
           "uc_over_laminar", "spreading", "M_drift", "flux_first", "mean_flow_first",
           "flux_change", "mean_flow_change", "reynolds_change", "pressure_change", "wall_s"]


def read_csv():
    rows = read_rows(CSV, flags=("inside_fit",))
    data = np.loadtxt(PROFILES, delimiter=",", skiprows=1)
    return rows, {s: data[data[:, 0] == s, 1:] for s in SEEDS}


def verdict(rows):
    """The seeds' mean exponents (n, m) with 95% intervals, and the law they fit: the nearer of
    the two, but neither when the momentum flux, which both laws conserve, changes by more than
    MOMENTUM over the fitted stations."""
    n, m = confidence_interval([r["n"] for r in rows]), confidence_interval([r["m"] for r in rows])
    distance = {name: math.hypot(n[0] - law[0], m[0] - law[1])
                for name, law in (("laminar", LAMINAR), ("turbulent", TURBULENT))}
    conserved = abs(np.mean([r["M_drift"] for r in rows])) <= MOMENTUM
    return n, m, min(distance, key=distance.get) if conserved else "neither", distance


def draw(rows, profiles):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for k, r in enumerate(rows):
        st = profiles[r["seed"]]
        use = fitted(st)
        colour = f"C{k}"
        for ax, column in zip(axes, (2, 1, 3)):
            ax.plot(st[use, 0], st[use, column], "o", ms=4, color=colour,
                    label=f"seed {r['seed']:.0f}")
            ax.plot(st[~use, 0], st[~use, column], ".", ms=3, color=colour, alpha=0.3)
    x = np.linspace(FIT_FROM, FIT_TO, 40)
    first = np.mean([profiles[r["seed"]][fitted(profiles[r["seed"]])][0] for r in rows], axis=0)
    for ax, (lam, tur), y0 in ((axes[0], (LAMINAR[0], TURBULENT[0]), first[2]),
                               (axes[1], (LAMINAR[1], TURBULENT[1]), first[1])):
        ax.plot(x, y0 * (x / x[0]) ** lam, "k--", label=f"laminar x^{lam:.2f} (from x0 = 0)")
        ax.plot(x, y0 * (x / x[0]) ** tur, "k:", label=f"turbulent x^{tur:.2f}")
    axes[2].axhline(first[3], color="k", ls="--", lw=1, label="conserved (both laws)")
    axes[0].set(xlabel="x after the inlet", ylabel="half-width b", ylim=(0, 4 * first[2]),
                title="the jet's width (filled: stations fitted)")
    axes[1].set(xlabel="x after the inlet", ylabel="centreline excess speed U_c",
                title="the jet's centreline speed")
    axes[2].set(xlabel="x after the inlet", ylabel="momentum flux M = int excess^2 dy",
                title="the jet's momentum flux")
    for ax in axes:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "jet-spreading.png", dpi=110)


def gallery_lines(rows, elapsed=None):
    n, m, nearer, distance = verdict(rows)
    mean = {k: confidence_interval([r[k] for r in rows]) for k in
            ("T", "Re", "b_over_laminar", "uc_over_laminar", "spreading", "settle_T", "M_drift")}
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    fmt = (lambda pair, digits=2: f"{pair[0]:.{digits}f} +- {pair[1]:.{digits}f}")
    return section("jet-into-medium-spreading", "python/meso_luciani/studies/jet_into_medium.py", [
        "## jet-into-medium-spreading: the jet against the plane-jet similarity laws", "",
        f"The paper's jet into a medium measured as a plane jet: IP1 (K 5, De 1.2) at T {T}, a "
        f"jet w = {W} wide at U = {U} (Ma 0.5) into a channel {LX} x {LY} of the same matter, "
        f"the medium equilibrated first ({SETTLE} time units at rest under a Langevin "
        f"thermostat at T over all of it: T {fmt(mean['settle_T'], 3)} when the jet starts), "
        f"{len(SEEDS)} seeds, {TIME} time units, `fix ave/chunk` averages of vx over the second "
        f"half on {CELL} x {CELL} bins.  Stations {STATION} wide from {FIT_FROM} to {FIT_TO} "
        "after the inlet; a shared virtual origin x0.", "",
        "![jet spreading](../examples/jet-into-medium/jet-spreading.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies jet-into-medium` ({took}).", "",
        "| | width exponent n (b ~ x^n) | speed exponent m (U_c ~ x^m) |",
        "|---|---|---|",
        f"| measured (95% interval over seeds) | {fmt(n)} | {fmt(m)} |",
        f"| laminar plane jet (Bickley 1937) | {LAMINAR[0]:.3f} | {LAMINAR[1]:.3f} |",
        f"| turbulent plane jet (Pope 2000) | {TURBULENT[0]:.3f} | {TURBULENT[1]:.3f} |", "",
        (f"The measured pair is nearer the {nearer} law (distance {distance['laminar']:.2f} "
         f"from laminar, {distance['turbulent']:.2f} from turbulent)." if nearer != "neither"
         else "Neither law applies: both hold the momentum flux M = integral of the excess "
         f"speed squared constant along the jet, and here it falls by "
         f"{-mean['M_drift'][0]:.0%} over the fitted stations (the exponents are then no "
         "test).") + "  The jet's Reynolds "
        f"number U w / nu at its measured T {fmt(mean['T'], 3)} is {fmt(mean['Re'], 0)}: a "
        "turbulent plane jet needs Re of thousands, which the kinetic floor of a particle "
        "fluid's viscosity puts out of reach at Ma <= 0.5 (the von-karman-strouhal section).  "
        f"With the measured nu and the momentum flux measured at each station, Bickley's "
        f"laminar jet gives the half-width to a factor {fmt(mean['b_over_laminar'])} and the "
        f"centreline speed to a factor {fmt(mean['uc_over_laminar'])}.  The linear spreading "
        f"rate db/dx is {fmt(mean['spreading'], 3)} (a turbulent plane jet's: about "
        f"{SPREADING}).", "", budget_paragraph(rows), ""])


def budget_paragraph(rows):
    """Where the mean flow's momentum goes, from the stress and velocity-square columns of the
    grid."""
    mean = {k: confidence_interval([r[k] for r in rows]) for k in
            ("flux_change", "mean_flow_change", "reynolds_change", "pressure_change")}
    fmt = (lambda pair: f"{pair[0]:+.2f} +- {pair[1]:.2f}")
    whole = mean["flux_change"]
    share = abs(whole[0]) * np.mean([r["mean_flow_first"] for r in rows]) / np.mean(
        [r["flux_first"] for r in rows])
    return (
        "Where the momentum goes: the grid also averages each particle's stress "
        "(`compute stress/atom`, its kinetic part with the full velocity) and vx^2, vy^2, so "
        "the x-momentum flux through a station, int Pi_xx dy over the channel's width, is "
        "measured whole and in parts: the mean flow, int n <vx>^2 dy; the unsteady flow's "
        "Reynolds stress, int n (<vx'^2> - <vy'^2>) dy, in which the isotropic thermal motion "
        "cancels; and the rest, pressure (thermal and virial) and viscous stress.  Between the "
        "inlet's fringe and the channel's end nothing pushes along x (free-slip walls), so in "
        "a steady state the whole flux is the same at every station.  From the first fitted "
        "station to the last, in units of the mean flow's flux at the first (95% intervals "
        f"over seeds): the mean flow's part changes by {fmt(mean['mean_flow_change'])}, the "
        f"Reynolds stress by {fmt(mean['reynolds_change'])}, the rest by "
        f"{fmt(mean['pressure_change'])}, and the whole by {fmt(whole)}.  So little of the "
        "momentum the mean flow loses goes into the jet's unsteady motion (flapping or "
        "turbulence would carry it as Reynolds stress): most of it reappears as pressure, in "
        "a jet that heats the matter around it (T above), and the rest is missing from the "
        "whole flux "
        + ("(within its interval, none)." if abs(whole[0]) <= 2 * whole[1] else
           f"(the whole flux is nearly all pressure, so this is a change of {share:.1%} of "
           "it: "
           "the averaged second half is not a steady state to that precision; why was not "
           "measured)."))


def write_csv(rows, profiles):
    write_rows(CSV, COLUMNS, rows)
    with open(PROFILES, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["seed", "x", "U_c", "b", "M", "flux", "mean_flow_flux",
                         "fluctuation_flux", "reynolds_stress"])
        for seed, st in profiles.items():
            writer.writerows([int(seed), *map(float, s)] for s in st)


class JetIntoMedium(Study):
    """Its rows are (the seeds' rows, each seed's stations)."""
    name = "jet-into-medium-spreading"

    def jobs(self, args, done):
        return SEEDS

    def run(self, seed):
        return run(seed, self.command, self.env)

    def rows(self, results, done, args):
        return [r for r, _ in results], {r["seed"]: st for r, st in results}

    def read(self):
        return read_csv()

    def write(self, rows):
        write_csv(*rows)

    def redraw(self, rows, args):   # the budget again from the committed stations
        rows, profiles = rows
        for r in rows:
            st = profiles[r["seed"]]
            r.update(budget(st[fitted(st)]))
        write_rows(CSV, COLUMNS, rows)
        return rows, profiles

    def draw(self, rows):
        draw(*rows)

    def section(self, rows, elapsed):
        return gallery_lines(rows[0], elapsed)


STUDY = JetIntoMedium()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
