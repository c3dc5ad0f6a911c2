# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Von Karman street, Re swept (issue 18, part 4): the Strouhal number of the wake behind a disk
against the Reynolds number, beside cylinder data.

The scene is examples/von-karman/in.von-karman (the channel with a disk of frozen particles),
with the channel's inlet a Langevin thermostat about the stream at the inflow temperature, so
the matter enters at a known temperature.  Geometry in disk diameters d: channel 13 d long and
5 d wide (blockage d / W = 0.2, reflecting walls: free slip), disk centre 4 d after the inlet;
a centre probe d/2 wide 2 d behind the disk records vy, two side probes d/2 above and below it
record vx.  The fluid is IP1 (K 5, De 1.2): the law whose viscosity nu(T) and sound speed
c_T(T) examples/fluid-properties/study.py measured up to T 0.25.  Re is swept by the inflow
temperature (nu falls fivefold from T 0.06 to 0.25) at d 28, and by d (16, 42).

  Re = U D / nu(T),  St = f D / U,  Ma = U / c_T(T),  D = d + 1

D is the disk of frozen particles plus the half spacing each side where the fluid meets it; T
is the thermal temperature (about 4 x 4 cell means) of the moving particles within 1 D before to
2 D behind the disk, where the wake forms, averaged over the frames after the start-up; f is the
peak of the centre probe's periodogram (Hann window, the record after the start-up).

Ma: U 0.75 gives Ma 0.5, not 0.3.  A particle fluid's viscosity has a kinetic floor: nu / c_T is
at least ~0.15 spacings here (0.21 / 1.44 at T 0.25), so Re / Ma <= 7 D, and Re 150 at Ma 0.3
would need D ~ 70 and ~16 times this sweep's particle-steps (cost ~ Re^3 nu^3 / U^4).  At
Ma 0.5 the flow past the disk's shoulders is near sonic; the comparison is with incompressible
data, and compressibility is one reason the two may differ (with the blockage).

Also: a control without the disk (no line), the same point at half the time step (what the
step costs in accuracy), the paper's "Z high" (IP4, Z 0.3, Dv 0.8) at the hottest inflow,
whose dashpots cool the stream, and a wider channel (8 d, blockage 0.125) at Re 22-72, whose
first transverse acoustic mode lies far below the shedding frequency.

  PYTHONPATH=python /usr/bin/python3 examples/von-karman/study.py             # ~50 min
  PYTHONPATH=python /usr/bin/python3 examples/von-karman/study.py --from-csv  # redraw

Writes examples/von-karman/{strouhal.csv,strouhal.png} and the von-karman-strouhal section of
doc/gallery.md.  Runs in the 29Aug2024 LAMMPS of `make plugin-lammps` (as fluid-properties).
"""

import concurrent.futures
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy import signal, stats

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from meso_luciani.analysis import (read_dump, shedding_spectrum,  # noqa: E402
                                   thermal_temperature, velocity_field, vorticity)
from meso_luciani.docs import (publish, read_rows, run_time, section,  # noqa: E402
                               study_arguments, study_module, write_rows)


fluid = study_module("fluid-properties")  # its measured nu(T) and c_T(T)

CSV = HERE / "strouhal.csv"
PROBES = HERE / "strouhal-probes.npz"   # each run's probe record after the start-up
FLOW = HERE / "strouhal-flow.npz"       # the coarse velocity field at the end of PICTURED
U, DT, SEED = 0.75, 0.04, 5
LENGTH, WIDTH, UPSTREAM = 13, 5, 4       # channel and disk centre, in disk diameters
WIDE = 8
TIME, SETTLE = 60, 15                    # run and start-up, in d / U
FRAMES = 6
IP1, IP4 = (5.0, 1.2, 0.0, 0.0), (5.0, 1.2, 0.3, 0.8)
# (case, disk d, scale (the d the geometry is sized for), inflow T, law, dt, channel width / d)
JOBS = ([("sweep", d, d, 0.06, IP1, DT, WIDTH) for d in (12, 16, 20)]
        + [("sweep", 16, 16, 0.1, IP1, DT, WIDTH)]
        + [("sweep", 28, 28, t, IP1, DT, WIDTH) for t in (0.06, 0.1, 0.14, 0.2)]
        + [("sweep", 42, 42, 0.2, IP1, DT, WIDTH), ("control", 0, 28, 0.14, IP1, DT, WIDTH),
           ("step", 16, 16, 0.2, IP1, DT, WIDTH), ("step", 16, 16, 0.2, IP1, DT / 2, WIDTH),
           ("z-high", 28, 28, 0.2, IP4, DT, WIDTH)]
        # a wider channel (blockage 0.125), whose first transverse acoustic mode lies well
        # below the shedding frequency
        + [("wide", d, d, t, IP1, DT, WIDE) for d, t in ((16, 0.06), (16, 0.2), (20, 0.06),
                                                          (20, 0.14), (20, 0.2))])
PICTURED = JOBS[8]   # the highest Re: its last frame is kept for the picture
# a line: a prominence (Welch power over the median near it) this many times the control's; it
# is periodic shedding when it is also as narrow as the record allows (a Hann-windowed sine's
# half-maximum width is 1.9 resolutions; a line that noise drives in a stable wake is wider)
LINE, PERIODIC_WIDTH = 10.0, 2.5
# Published St(Re) of an unconfined circular cylinder, laminar parallel shedding
WILLIAMSON = ("Williamson (1989), JFM 206, 579: St = 0.1816 - 3.3265 / Re + 1.6e-4 Re",
              (49, 178), lambda re: 0.1816 - 3.3265 / re + 1.6e-4 * re)
ROSHKO = ("Roshko (1954), NACA Report 1191: St = 0.212 - 4.5 / Re", (50, 150),
          lambda re: 0.212 - 4.5 / re)
ONSET = 47    # Provansal, Mathis & Boyer (1987), JFM 182, 1: Re_c 47 (Williamson: 49)


def geometry(scale, width=WIDTH):
    Lx, Ly = LENGTH * scale, width * scale
    return Lx, Ly, UPSTREAM * scale, 0.5 * Ly


def variables(case, d, scale, T, law, dt, width=WIDTH):
    """The -var settings of one run of in.von-karman."""
    Lx, Ly, xc, _ = geometry(scale, width)
    K, De, Z, Dv = law
    return {"law": "custom", "K": K, "De": De, "Z": Z, "Dv": Dv, "d": d, "Lx": Lx, "Ly": Ly,
            "obstacle_x": xc / Lx, "U": U, "temperature": T, "inlet_T": T, "dt": dt,
            "time": (TIME if d else 40) * scale / U, "probe": 0.5 * scale,
            "probe_x": xc + 2 * scale, "probe_offset": 0.5 * scale,
            "probe_every": max(1, round(0.4 / dt)), "skin": 0.6, "dump_count": FRAMES,
            "seed": SEED, "image": "no"}


def spectral_line(times, values):
    """(f, full width at half maximum, frequency resolution, share) of the periodogram's peak
    (Hann window): f and the half-power points interpolated between bins; share, the part of
    the power between f / 2 and 2 f that lies within 3 bins of the peak.  A raw periodogram
    of a broad line is spiky, so its half-maximum width is a single spike's: the share is what
    tells a line (near 1) from a broad hump or noise."""
    dt = float(np.median(np.diff(times)))
    freqs, power = signal.periodogram(values - values.mean(), 1.0 / dt, window="hann")
    k = 1 + int(np.argmax(power[1:]))
    if 1 < k < len(power) - 1:   # the vertex of a parabola through log power
        a, b, c = np.log(power[k - 1:k + 2])
        shift = 0.5 * (a - c) / (a - 2 * b + c)
    else:
        shift = 0.0
    step = freqs[1] - freqs[0]
    half = power[k] / 2
    lo = k
    while lo > 0 and power[lo] > half:
        lo -= 1
    hi = k
    while hi < len(power) - 1 and power[hi] > half:
        hi += 1

    def crossing(i, j):
        return freqs[i] + (half - power[i]) / (power[j] - power[i]) * (freqs[j] - freqs[i])

    width = crossing(hi - 1, hi) - crossing(lo, lo + 1)
    band = (freqs >= freqs[k] / 2) & (freqs <= 2 * freqs[k])
    share = power[max(0, k - 3):k + 4].sum() / power[band].sum()
    return (float(freqs[k] + shift * step), float(width), float(1.0 / (times[-1] - times[0])),
            float(share))


def numbers(temperature, Z, f, D, fluid_rows=None):
    """What a run's temperature and frequency make, from fluid-properties' measurements
    (IP4's fit for a law with dashpots): nu, Re, Ma, St and whether T is inside the fit."""
    rows, law = fluid_rows or fluid.read_csv(), "ip4" if Z else "ip1"
    eta_at, span = fluid.viscosity_fit(rows, law)
    nu = eta_at(temperature)   # rho 1
    return {"T": temperature, "Z": Z, "f": f, "D": D, "nu": nu, "Re": U * D / nu,
            "Ma": U / fluid.sound_speed(rows, law, temperature), "St": f * D / U,
            "inside_fit": span[0] <= temperature <= span[1]}


def analyse(case, d, scale, T, law, dt, channel, folder):
    """One run's row: its temperature, Re, Ma, St, line and the wake's symmetry."""
    Lx, Ly, xc, _ = geometry(scale, channel)
    D = d + 1.0 if d else scale + 1.0
    probe = np.loadtxt(folder / "von-karman.probe")
    after = probe[:, 1] >= SETTLE * scale / U
    t, vy, up, down = probe[after, 1], probe[after, 3], probe[after, 4], probe[after, 6]
    temps = []
    for step, frame in sorted(read_dump(folder / "von-karman.dump").items()):
        if step * dt < SETTLE * scale / U:
            continue
        moving = (frame["vx"] != 0) | (frame["vy"] != 0)
        near = moving & (frame["x"] > xc - D) & (frame["x"] < xc + 2 * D)
        temps.append(thermal_temperature(frame["x"][near], frame["y"][near] + 0.5,
                                         frame["vx"][near], frame["vy"][near], Lx, Ly))
    f, width, resolution, share = spectral_line(t, vy)
    _, prominence, _, _ = shedding_spectrum(t, vy)
    return {**numbers(float(np.mean(temps)), law[2], f, D), "case": case, "d": d,
            "scale": scale, "inflow_T": T, "dt": dt, "channel": channel,
            "T_spread": float(np.std(temps)),
            "width": width, "resolution": resolution, "line_share": share,
            "prominence": prominence,
            "amplitude": float(np.std(vy)),
            "vx_sides_correlation": float(np.corrcoef(up, down)[0, 1]),
            "vy_sides_correlation": float(np.corrcoef(probe[after, 5], probe[after, 7])[0, 1]),
            "wake_vx": float(probe[after, 2].mean()),
            "probe": probe[after, 1:].astype(np.float32)}


def save_flow(frame, row):
    """The picture's coarse velocity field of a frame (cells D / 6: coarse enough that the
    street stands above the thermal noise) in FLOW."""
    Lx, Ly, _, _ = geometry(row["scale"], row["channel"])
    cell = row["D"] / 6
    u, v, _ = velocity_field(frame["x"], frame["y"] + 0.5, frame["vx"], frame["vy"], Lx, Ly,
                             cell=cell)
    np.savez_compressed(FLOW, u=u.astype(np.float32), v=v.astype(np.float32),
                        size=np.array([Lx, Ly, cell]))


def run(job, command, env):
    start = time.time()
    args = [a for key, value in variables(*job).items() for a in ("-var", key, str(value))]
    with tempfile.TemporaryDirectory() as tmp:
        result = subprocess.run(command + ["-in", str(HERE / "in.von-karman"), "-var", "scenes",
                                           str(ROOT / "examples"), *args, "-log", "log.lammps",
                                           "-nocite", "-screen", "none"],
                                cwd=tmp, env=env, capture_output=True, text=True)
        if result.returncode != 0:
            log = pathlib.Path(tmp, "log.lammps")
            tail = log.read_text()[-2000:] if log.exists() else result.stdout[-2000:]
            raise RuntimeError(f"{job}: {tail}{result.stderr[-500:]}")
        row = analyse(*job, pathlib.Path(tmp))
        if job == PICTURED:
            frames = read_dump(pathlib.Path(tmp) / "von-karman.dump")
            save_flow(frames[max(frames)], row)
    row["wall_s"] = time.time() - start
    return row


def key(row_or_job):
    """What identifies a run: case, d, scale, inflow T, Z, dt, channel width."""
    if isinstance(row_or_job, dict):
        r = row_or_job
        return (r["case"], r["d"], r["scale"], r["inflow_T"], r["Z"], r["dt"],
                r.get("channel", WIDTH))
    case, d, scale, T, law, dt, width = row_or_job
    return (case, d, scale, T, law[2], dt, width)


def same(a, b):
    return a[0] == b[0] and all(abs(x - y) < 1e-9 for x, y in zip(a[1:], b[1:]))


def run_all(workers, done=()):
    """Rows and probe records of every job of JOBS, in its order: those in `done` (rows with
    their "probe") kept, the others run."""
    command, env = fluid.lammps()
    start = time.time()
    kept = {k: next(r for r in done if same(key(r), key(job))) for k, job in enumerate(JOBS)
            if any(same(key(r), key(job)) for r in done)}
    todo = sorted((k for k in range(len(JOBS)) if k not in kept),
                  key=lambda k: -JOBS[k][2] ** 3 * JOBS[k][6] / JOBS[k][5])   # big first
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        futures = {k: pool.submit(run, JOBS[k], command, env) for k in todo}
        rows = []
        for k in range(len(JOBS)):
            rows.append(kept[k] if k in kept else futures[k].result())
            print(f"{JOBS[k]}: {dict((n, v) for n, v in rows[-1].items() if n != 'probe')}",
                  flush=True)
    np.savez_compressed(PROBES, **{f"run{k}": r.pop("probe") for k, r in enumerate(rows)})
    return rows, time.time() - start


def read_with_probes():
    """The CSV's rows, each with its probe record."""
    rows, probes = read_csv(), np.load(PROBES)
    for k, r in enumerate(rows):
        r["probe"] = probes[f"run{k}"]
    return rows


COLUMNS = ["case", "d", "D", "scale", "inflow_T", "Z", "dt", "channel", "T", "T_spread",
           "inside_fit", "nu", "Re", "Ma", "f", "St", "width", "resolution", "line_share",
           "prominence", "amplitude", "vx_sides_correlation", "vy_sides_correlation", "wake_vx",
           "wall_s"]


def write_csv(rows):
    write_rows(CSV, COLUMNS, rows)


def read_csv(path=CSV):
    return read_rows(path, text=("case",), flags=("inside_fit",))


def series(rows, case):
    return sorted((r for r in rows if r["case"] == case), key=lambda r: r["Re"])


def resolution_st(r):
    """The record's frequency resolution as a Strouhal number."""
    return r["resolution"] * r["D"] / U


def gap_strouhal(r):
    """St on the speed past the disk, U / (1 - blockage): a first blockage correction."""
    return r["St"] * (1 - 1 / r["channel"])


def acoustic_strouhal(r):
    """The channel's first transverse acoustic mode, c / (2 W), as a Strouhal number."""
    return r["D"] / (2 * r["channel"] * r["scale"] * r["Ma"])


def verdicts(rows):
    """Which runs shed (a line LINE times as prominent as the control's) and which of those
    shed periodically (the line as narrow as the record allows); the sweep sorted by Re; the
    onset: bracketed between the sweep's highest Re without periodic shedding and its lowest
    with, and Landau's A^2 ~ (Re - Re_c) through the periodic runs below twice the bracket's
    top (A^2 less the control's noise variance)."""
    control = next(r for r in rows if r["case"] == "control")
    for r in rows:
        r["sheds"] = r["prominence"] >= LINE * control["prominence"]
        r["periodic"] = r["sheds"] and r["width"] <= PERIODIC_WIDTH * r["resolution"]
    sweep = series(rows, "sweep")
    below = [r["Re"] for r in sweep if not r["periodic"]]
    above = [r["Re"] for r in sweep if r["periodic"]]
    lowest = min(above) if above else None
    bracket = (max([x for x in below if lowest is None or x < lowest], default=None), lowest)
    near = [r for r in sweep if r["periodic"] and lowest and r["Re"] <= 2 * lowest]
    landau = None
    if len(near) >= 2:
        fit = stats.linregress([r["Re"] for r in near],
                               [r["amplitude"] ** 2 - control["amplitude"] ** 2 for r in near])
        landau = (-fit.intercept / fit.slope, fit, near)
    return control, sweep, {"bracket": bracket, "landau": landau}


def draw(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    control, sweep, onset = verdicts(rows)
    fig, axes = plt.subplots(1, 4, figsize=(20, 4.6),
                             gridspec_kw={"width_ratios": [1, 1, 1, 1.5]})
    ax = axes[0]
    for name, (lo, hi), curve in (WILLIAMSON, ROSHKO):
        re = np.linspace(lo, hi, 100)
        ax.plot(re, curve(re), lw=1.5, label=name.split(":")[0])
    for case, colour, name in (("sweep", "k", f"channel {WIDTH} d"),
                               ("wide", "C2", f"channel {WIDE} d")):
        for n, r in enumerate(series(rows, case)):
            ax.errorbar(r["Re"], r["St"], yerr=0.5 * r["width"] * r["D"] / U, color=colour,
                        capsize=3, fmt="o" if r["sheds"] else "x",
                        mfc=colour if r["periodic"] else "none", label=name if n == 0 else None)
        mine = series(rows, case)
        if mine:
            ax.axhline(np.mean([acoustic_strouhal(r) for r in mine]), color=colour, ls="--",
                       lw=0.8, label=f"{name}: first transverse acoustic mode")
    ax.axvline(ONSET, color="gray", ls=":", label=f"onset Re {ONSET} (Provansal et al. 1987)")
    if all(onset["bracket"]):
        ax.axvspan(*onset["bracket"], color="C3", alpha=0.15, label="onset here (bracket)")
    ax.set(xlabel="Re = U D / nu(T)", ylabel="St = f D / U", ylim=(0, 0.35),
           title="St against Re (filled: periodic; bars: half the line's width)")
    ax.legend(fontsize=7)
    ax = axes[1]
    ax.plot([r["Re"] for r in sweep], [r["amplitude"] ** 2 - control["amplitude"] ** 2
                                       for r in sweep], "ko")
    if onset["landau"]:
        re_c, fit, near = onset["landau"]
        re = np.linspace(re_c, max(r["Re"] for r in near), 10)
        ax.plot(re, fit.intercept + fit.slope * re, "r-", label=f"Landau fit: Re_c {re_c:.0f}")
        ax.legend(fontsize=8)
    ax.set(xlabel="Re", ylabel="A^2 - A_control^2 (centre probe vy variance)",
           title="onset of shedding")
    ax = axes[2]
    picked = [control, sweep[0], sweep[len(sweep) // 2], sweep[-1]]
    for r in picked:
        if "probe" not in r:
            continue
        record = r["probe"]
        freqs, power = signal.periodogram(record[:, 2] - record[:, 2].mean(),
                                          1.0 / float(np.median(np.diff(record[:, 0]))),
                                          window="hann")
        label = "no disk" if r["case"] == "control" else f"Re {r['Re']:.0f}"
        ax.semilogy(freqs[1:] * r["D"] / U, power[1:], lw=0.8, label=label)
    ax.set(xlim=(0, 0.6), xlabel="f D / U", ylabel="power of the centre probe's vy",
           title="spectra")
    ax.legend(fontsize=7)
    ax = axes[3]
    if FLOW.exists():
        flow = np.load(FLOW)
        top = max(sweep, key=lambda r: r["Re"])
        Lx, Ly, cell = flow["size"]
        w = vorticity(flow["u"], flow["v"], Lx, Ly)
        limit = 3 * U / top["D"]
        ax.imshow(w, origin="lower", extent=(0, Lx, 0, Ly), cmap="RdBu_r", vmin=-limit,
                  vmax=limit)
        ax.set(title=f"vorticity at Re {top['Re']:.0f} ({cell:.0f} x {cell:.0f} cells), end of run",
               xlabel="x", ylabel="y")
    fig.tight_layout()
    fig.savefig(HERE / "strouhal.png", dpi=110)


def gallery_lines(rows, elapsed=None):
    control, sweep, onset = verdicts(rows)
    step = {r["dt"]: r for r in rows if r["case"] == "step"}
    narrow = step[DT]
    zhigh = next(r for r in rows if r["case"] == "z-high")
    hot = next(r for r in sweep if r["d"] == zhigh["d"] and r["inflow_T"] == zhigh["inflow_T"])
    wide_series = series(rows, "wide")
    table = ["| channel / d | d | inflow T | T at the disk | Re | Ma | St | St on the gap speed "
             "U / (1 - d / W) | Williamson | line width / resolution (in St) | power share of the "
             "line | prominence (control's) | vx sides corr. | vy sides corr. | sheds | periodic |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sweep + wide_series:
        ref = WILLIAMSON[2](r["Re"]) if WILLIAMSON[1][0] <= r["Re"] <= WILLIAMSON[1][1] else None
        table.append(
            f"| {r['channel']:g} | {r['d']:g} | {r['inflow_T']:g} | {r['T']:.3f} | "
            f"{r['Re']:.0f} | {r['Ma']:.2f} | "
            f"{r['St']:.3f} | {gap_strouhal(r):.3f} | "
            f"{f'{ref:.3f}' if ref else '-'} | {r['width'] * r['D'] / U:.3f} / "
            f"{r['resolution'] * r['D'] / U:.3f} | {r['line_share']:.2f} | {r['prominence']:.0f} "
            f"({control['prominence']:.0f}) | {r['vx_sides_correlation']:+.2f} | "
            f"{r['vy_sides_correlation']:+.2f} | {'yes' if r['sheds'] else 'no'} | "
            f"{'yes' if r['periodic'] else 'no'} |")
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    lo, hi = onset["bracket"]
    wider = [r for r in sweep if r["sheds"] and not r["periodic"]]
    onset_text = (f"Periodic shedding sets in between Re {lo:.0f} and {hi:.0f}" if lo and hi else
                  f"Every run sheds, down to the lowest Re run, {sweep[0]['Re']:.0f}, and the "
                  f"lowest sheds periodically (a line as narrow as the record allows)" if hi else
                  "No run sheds periodically")
    if wider:
        onset_text += ("; the line is wider (" + ", ".join(
            f"{r['width'] / r['resolution']:.1f} resolutions at Re {r['Re']:.0f}" for r in wider)
            + "), so the wake's period wanders there")
    if onset["landau"]:
        onset_text += (f".  Landau's law A^2 ~ Re - Re_c through the periodic runs up to twice "
                       f"that Re extrapolates to Re_c = {onset['landau'][0]:.0f}")
    onset_text += (f", where a cylinder's is {ONSET} (Provansal, Mathis & Boyer 1987).  That "
                   "does not locate the onset: this fluid's thermal noise drives the wake "
                   "all the time, and a stable wake whose oscillation is damped over more than "
                   f"1 / (pi x resolution) = {1 / (np.pi * resolution_st(sweep[0])):.0f} D / U "
                   "has a line as narrow as the record can show.  Locating it needs records "
                   "several times longer near Re 20-50, which this sweep does not have.")
    periodic = [r for r in sweep if r["periodic"]]
    flat = (min(r["St"] for r in periodic), max(r["St"] for r in periodic)) if periodic else None

    def versus_williamson(rows_):
        ratios = [gap_strouhal(r) / WILLIAMSON[2](r["Re"]) for r in rows_
                  if WILLIAMSON[1][0] <= r["Re"] <= WILLIAMSON[1][1]]
        return f"{min(ratios):.2f}-{max(ratios):.2f}" if ratios else "-"

    channels = ""
    if flat and wide_series:
        channels = (
            f"St is flat in the {WIDTH} d channel, {flat[0]:.3f}-{flat[1]:.3f} from Re "
            f"{periodic[0]['Re']:.0f} to {periodic[-1]['Re']:.0f}, where Williamson's and "
            "Roshko's curves for an unconfined cylinder in an incompressible fluid rise from "
            f"0.14 to 0.18.  Its channel's first transverse acoustic mode, c / (2 W), lies at St "
            f"{np.mean([acoustic_strouhal(r) for r in sweep]):.3f}, next to it.  In the "
            f"{WIDE} d channel, whose mode lies at "
            f"{np.mean([acoustic_strouhal(r) for r in wide_series]):.3f}, St goes from "
            f"{wide_series[0]['St']:.3f} at Re {wide_series[0]['Re']:.0f} to "
            f"{wide_series[-1]['St']:.3f} at Re {wide_series[-1]['Re']:.0f}.  On the speed "
            "past the disk, U / (1 - d / W) (a first blockage correction), St over Williamson's "
            f"is {versus_williamson(sweep)} in the {WIDTH} d channel and "
            f"{versus_williamson(wide_series)} in the {WIDE} d one (where his curve is "
            "defined, Re 49-178).  A channel this narrow at Ma 0.5 may hold its wake at the "
            "acoustic mode's frequency (a lock-in, like Parker's resonance of a plate in a "
            "duct): the wider channel's St leaves that frequency, which fits, but two widths "
            "do not show it.")
    return section("von-karman-strouhal", "examples/von-karman/study.py", [
        "## von-karman-strouhal: the Strouhal number against the Reynolds number", "",
        "The paper's von Karman paths measured as a cylinder wake.  The disk of frozen particles "
        f"(diameter d, D = d + 1 where the fluid meets it) sits {UPSTREAM} d after the inlet of "
        f"a channel {LENGTH} d x {WIDTH} d (blockage 0.2, free-slip walls), whose inlet is a "
        f"Langevin thermostat about the stream U = {U} at the inflow temperature.  IP1 (K 5, "
        "De 1.2): its nu(T) and c_T(T) are the fluid-properties section's.  Re is swept by the "
        "inflow temperature (nu falls fivefold between T 0.06 and 0.25) and by d; the wake "
        "heats the fluid by about 0.04 whatever the inflow, so T is measured where the wake "
        "forms (1 D before to 2 D behind the disk) after a start-up "
        f"of {SETTLE} d/U.  f is the peak of the centre probe's periodogram over the remaining "
        f"{TIME - SETTLE} d/U (Hann window; its width is the full width at half maximum, the "
        "resolution 1 / record; the share is the part of the power between f/2 and 2f within 3 "
        "bins of the peak).  A run sheds when its line stands out "
        f"{LINE:g} times more than the same probe's largest bin without the disk, and sheds "
        f"periodically when the line is also as narrow as the record allows (at most "
        f"{PERIODIC_WIDTH:g} resolutions: a windowed sine's is 1.9).", "",
        "![St against Re](../examples/von-karman/strouhal.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 examples/von-karman/study.py` ({took}).", "",
        *table, "",
        onset_text + "  A street is antisymmetric: the side probes' vx move in opposition "
        "(negative correlation) and their vy together, as they do here.", "",
        channels, "",
        f"Mach number: U = {U} is Ma 0.5, not 0.3.  A particle fluid's viscosity has a kinetic "
        "floor: here nu / c_T is at least ~0.15 spacings, so Re / Ma is at most ~7 D, and Re "
        "150 at Ma 0.3 needs D ~ 70: 16 times this sweep's particle-steps (the cost goes as "
        "Re^3 nu^3 / U^4).", "",
        f"Time step: at d {narrow['d']:g} (Re {narrow['Re']:.0f}), dt {DT} gives St "
        f"{step[DT]['St']:.3f} and dt {DT / 2:g} gives {step[DT / 2]['St']:.3f}, for "
        f"{step[DT / 2]['wall_s'] / step[DT]['wall_s']:.1f} times the run time: a difference "
        f"of {abs(step[DT]['St'] - step[DT / 2]['St']) / resolution_st(step[DT]):.1f} of the "
        "record's frequency resolution, so the step does not move the frequency by "
        "more than the record can tell.", "",
        f"The paper's \"Z high\" (IP4, Z 0.3, Dv 0.8) at d {zhigh['d']:g} and inflow T "
        f"{zhigh['inflow_T']:g}: the dashpots cool the stream to T {zhigh['T']:.3f} at the "
        f"disk (IP1: {hot['T']:.3f}), where IP4's nu is {zhigh['nu']:.2f}: Re {zhigh['Re']:.0f} "
        f"against {hot['Re']:.0f}, St {zhigh['St']:.3f}, "
        f"{'a line' if zhigh['sheds'] else 'no line'} (prominence {zhigh['prominence']:.0f}).  "
        "High Z lowers the Reynolds number by cooling a fluid whose viscosity rises as it "
        "cools; the sweep is therefore run with IP1.", ""])


def main():
    parser = study_arguments(__doc__, ROOT / "doc" / "gallery.md", missing=True)
    args = parser.parse_args()
    elapsed = None
    if args.from_csv:   # nu, Re and Ma again from the current fluid-properties measurements
        fluid_rows = fluid.read_csv()
        rows = [{**r, **numbers(r["T"], r["Z"], r["f"], r["D"], fluid_rows)}
                for r in read_with_probes()]
        write_csv(rows)
    else:
        rows, elapsed = run_all(args.jobs, read_with_probes() if args.missing else ())
        write_csv(rows)
        if args.missing:
            elapsed = None   # the run time is the CSV's
        rows = read_with_probes()
    draw(rows)
    publish(gallery_lines(rows, elapsed), args.gallery, "von-karman-strouhal")


if __name__ == "__main__":
    main()
