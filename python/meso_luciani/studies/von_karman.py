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
c_T(T) python/meso_luciani/studies/fluid_properties.py measured up to T 0.25.  Re is swept by the inflow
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

The onset: small disks (d 6-16) with records 8-16 times longer, Re 15-47.  The thermal noise
drives even a stable wake, so a line is no proof of shedding; the flatness of the line's
envelope (envelope_flatness) is: 2 for a noise-driven wake, pi / 2 at a Hopf onset, toward 1
above it.  Re_c is where a straight line through F(Re) reaches pi / 2 (onset_of).

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies von-karman             # ~60 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies von-karman --from-csv  # redraw

Writes examples/von-karman/{strouhal.csv,strouhal.png} and the von-karman-strouhal section of
doc/gallery.md.  Runs in the 29Aug2024 LAMMPS of `make plugin-lammps` (as fluid-properties).
"""

import pathlib
import subprocess
import tempfile
import time

import numpy as np
from scipy import optimize, signal


from meso_luciani.flow import (shedding_spectrum, thermal_temperature, velocity_field, vorticity)
from meso_luciani.readers import read_dump
from meso_luciani.docs import read_rows, run_time, section, write_rows
from meso_luciani.studies import examples, scene_folder
from meso_luciani.studies import fluid_properties  # its measured nu(T) and c_T(T)

from meso_luciani.studies.runner import Study

HERE = scene_folder("von-karman")



CSV = HERE / "strouhal.csv"
PROBES = HERE / "strouhal-probes.npz"   # each run's centre vy after the start-up
FLOW = HERE / "strouhal-flow.npz"       # the coarse velocity field at the end of PICTURED
U, DT, SEED = 0.75, 0.04, 5
LENGTH, WIDTH, UPSTREAM = 13, 5, 4       # channel and disk centre, in disk diameters
WIDE = 8
TIME, SETTLE = 60, 15                    # run and start-up, in d / U
CONTROL_TIME, ONSET_TIME = 40, 800
FRAMES = 6
IP1, IP4 = (5.0, 1.2, 0.0, 0.0), (5.0, 1.2, 0.3, 0.8)
# (case, disk d, scale (the d the geometry is sized for), inflow T, law, dt, channel width / d,
# run time in d / U)
JOBS = ([("sweep", d, d, 0.06, IP1, DT, WIDTH, TIME) for d in (12, 16, 20)]
        + [("sweep", 16, 16, 0.1, IP1, DT, WIDTH, TIME)]
        + [("sweep", 28, 28, t, IP1, DT, WIDTH, TIME) for t in (0.06, 0.1, 0.14, 0.2)]
        + [("sweep", 42, 42, 0.2, IP1, DT, WIDTH, TIME),
           ("control", 0, 28, 0.14, IP1, DT, WIDTH, CONTROL_TIME),
           ("step", 16, 16, 0.2, IP1, DT, WIDTH, TIME),
           ("step", 16, 16, 0.2, IP1, DT / 2, WIDTH, TIME),
           ("z-high", 28, 28, 0.2, IP4, DT, WIDTH, TIME)]
        # a wider channel (blockage 0.125), whose first transverse acoustic mode lies well
        # below the shedding frequency
        + [("wide", d, d, t, IP1, DT, WIDE, TIME) for d, t in ((16, 0.06), (16, 0.2), (20, 0.06),
                                                                (20, 0.14), (20, 0.2))]
        # the onset: small disks, records long enough for the envelope's statistics
        + [("onset", 6, 6, 0.06, IP1, DT, WIDTH, ONSET_TIME)]
        + [("onset", 8, 8, t, IP1, DT, WIDTH, ONSET_TIME) for t in (0.06, 0.1, 0.14, 0.2)]
        + [("onset", 12, 12, t, IP1, DT, WIDTH, ONSET_TIME / 2) for t in (0.06, 0.1, 0.2)]
        + [("onset", 12, 12, 0.14, IP1, DT, WIDTH, ONSET_TIME / 2),
           ("onset", 16, 16, 0.1, IP1, DT, WIDTH, ONSET_TIME / 2)])
PICTURED = JOBS[8]   # the highest Re: its last frame is kept for the picture
# a line: a prominence (Welch power over the median near it) this many times the control's
LINE = 10.0
ONSET_FLATNESS = np.pi / 2   # the envelope's flatness at a Hopf onset (envelope_flatness)
# Published St(Re) of an unconfined circular cylinder, laminar parallel shedding
WILLIAMSON = ("Williamson (1989), JFM 206, 579: St = 0.1816 - 3.3265 / Re + 1.6e-4 Re",
              (49, 178), lambda re: 0.1816 - 3.3265 / re + 1.6e-4 * re)
ROSHKO = ("Roshko (1954), NACA Report 1191: St = 0.212 - 4.5 / Re", (50, 150),
          lambda re: 0.212 - 4.5 / re)
ONSET = 47    # Provansal, Mathis & Boyer (1987), JFM 182, 1: Re_c 47 (Williamson: 49)


def geometry(scale, width=WIDTH):
    Lx, Ly = LENGTH * scale, width * scale
    return Lx, Ly, UPSTREAM * scale, 0.5 * Ly


def variables(case, d, scale, T, law, dt, width=WIDTH, duration=TIME):
    """The -var settings of one run of in.von-karman."""
    Lx, Ly, xc, _ = geometry(scale, width)
    K, De, Z, Dv = law
    return {"law": "custom", "K": K, "De": De, "Z": Z, "Dv": Dv, "d": d, "Lx": Lx, "Ly": Ly,
            "obstacle_x": xc / Lx, "U": U, "temperature": T, "inlet_T": T, "dt": dt,
            "time": duration * scale / U, "probe": 0.5 * scale,
            "probe_x": xc + 2 * scale, "probe_offset": 0.5 * scale,
            "probe_every": max(1, round(0.4 / dt)), "skin": 0.6, "dump_count": FRAMES,
            "seed": SEED, "image": "no"}


def spectral_line(times, values):
    """(f, frequency resolution, share) of the periodogram's peak (Hann window): f at the
    vertex of a parabola through the log power of the peak's bins; share, the part of the power
    between f / 2 and 2 f that lies within 3 bins of the peak (near 1 for a line, far less for
    a broad hump or noise).  The line's width is lorentzian_line's: a raw periodogram of a
    broad line is spiky, and its half-maximum width is a single spike's."""
    dt = float(np.median(np.diff(times)))
    freqs, power = signal.periodogram(values - values.mean(), 1.0 / dt, window="hann")
    k = 1 + int(np.argmax(power[1:]))
    if 1 < k < len(power) - 1:
        a, b, c = np.log(power[k - 1:k + 2])
        shift = 0.5 * (a - c) / (a - 2 * b + c)
    else:
        shift = 0.0
    band = (freqs >= freqs[k] / 2) & (freqs <= 2 * freqs[k])
    share = power[max(0, k - 3):k + 4].sum() / power[band].sum()
    return (float(freqs[k] + shift * (freqs[1] - freqs[0])),
            float(1.0 / (times[-1] - times[0])), float(share))


def lorentzian_line(times, values, f0, reach=0.8):
    """A Lorentzian line on a flat background fitted to the periodogram within reach x f0 of
    f0 by Whittle's likelihood (a periodogram bin is its spectrum times an exponential
    variable): (centre, half width at half maximum, background, peak), the background and
    the peak as periodogram bins (|FFT|^2) hold them.  The background is the probe's own
    noise near the line; the half width, the wake's damping rate / 2 pi where noise drives a
    stable wake, its phase diffusion where it oscillates by itself."""
    x = np.asarray(values, float) - np.mean(values)
    power = np.abs(np.fft.rfft(x)) ** 2
    freqs = np.fft.rfftfreq(len(x), float(np.median(np.diff(times))))
    near = (np.abs(freqs - f0) < reach * f0) & (freqs > 0)
    f, p = freqs[near], power[near]
    step = freqs[1]

    def model(theta):
        centre, log_width, log_background, log_peak = theta
        return (np.exp(log_peak) / (1 + ((f - centre) / np.exp(log_width)) ** 2)
                + np.exp(log_background))

    def whittle(theta):
        m = model(theta)
        return float(np.sum(np.log(m) + p / m))

    start = (f0, np.log(3 * step), np.log(np.median(p)), np.log(p.max()))
    fit = optimize.minimize(whittle, start, method="Nelder-Mead",
                            options={"xatol": 1e-9, "fatol": 1e-9, "maxiter": 4000})
    centre, log_width, log_background, log_peak = fit.x
    return float(centre), float(np.exp(log_width)), float(np.exp(log_background)), \
        float(np.exp(log_peak))


def envelope_flatness(times, values, f0, blocks=8, band=0.35):
    """Whether a wake oscillates by itself or is noise driven, from its envelope: (F, its
    standard error, the noise's share q of the band's power, F before the noise correction).

    Near a Hopf bifurcation the wake's complex amplitude A obeys the Stuart-Landau equation
    dA/dt = s A - g |A|^2 A + noise, whose stationary density is
    ~ exp((s |A|^2 - g |A|^4 / 2) / Q): the flatness F = <|A|^4> / <|A|^2>^2 is 2 below the
    onset (s < 0 with g |A|^2 << |s|: A is Gaussian), 1 far above it (a limit cycle) and pi / 2
    exactly at it (s = 0: |A|^2 is half-normal), whatever the noise's strength Q.  A is the
    analytic signal of the record's band |f - f0| < band f0.  The probe's own noise in that
    band (Gaussian, independent of the wake) raises F: its power N is lorentzian_line's flat
    background, removed with <|s + n|^4> = <|s|^4> + 4 <|s|^2> N + 2 N^2.  The error is a
    jackknife over `blocks` consecutive pieces of the record (too small where the envelope's
    correlation time nears a piece's length, as it does at the onset)."""
    x = np.asarray(values, float) - np.mean(values)
    spectrum = np.fft.fft(x)
    freqs = np.fft.fftfreq(len(x), float(np.median(np.diff(times))))
    centre, _, background, _ = lorentzian_line(times, values, f0)
    inside = np.abs(freqs - centre) < band * centre
    q = float(min(0.9, background * inside.sum() / np.sum(np.abs(spectrum[inside]) ** 2)))
    power = np.abs(np.fft.ifft(np.where(inside, spectrum, 0.0))) ** 2
    sums = np.array([[p.sum(), (p ** 2).sum(), len(p)] for p in np.array_split(power, blocks)])

    def flatness(total):
        m2, m4 = total[0] / total[2], total[1] / total[2]
        return (m4 / m2 ** 2 - 4 * q * (1 - q) - 2 * q ** 2) / (1 - q) ** 2, m4 / m2 ** 2

    whole, raw = flatness(sums.sum(axis=0))
    leave_one_out = np.array([flatness(sums.sum(axis=0) - piece)[0] for piece in sums])
    error = np.sqrt((blocks - 1) / blocks * np.sum((leave_one_out - leave_one_out.mean()) ** 2))
    return float(whole), float(error), q, float(raw)


def envelope(times, vy, D):
    """The centre probe's line as the onset needs it: the Lorentzian's half width in St units
    and the envelope's flatness (noise corrected, its error, the noise share, uncorrected)."""
    smooth_f, _, _, _ = shedding_spectrum(times, vy)
    _, half_width, _, _ = lorentzian_line(times, vy, smooth_f)
    flat, error, share, raw = envelope_flatness(times, vy, smooth_f)
    return {"half_width_st": half_width * D / U, "flatness": flat, "flatness_error": error,
            "noise_share": share, "raw_flatness": raw}


def numbers(temperature, Z, f, D, fluid_rows=None):
    """What a run's temperature and frequency make, from fluid-properties' measurements
    (IP4's fit for a law with dashpots): nu, Re, Ma, St and whether T is inside the fit."""
    rows, law = fluid_rows or fluid_properties.read_csv(), "ip4" if Z else "ip1"
    eta_at, span = fluid_properties.viscosity_fit(rows, law)
    nu = eta_at(temperature)   # rho 1
    return {"T": temperature, "Z": Z, "f": f, "D": D, "nu": nu, "Re": U * D / nu,
            "Ma": U / fluid_properties.sound_speed(rows, law, temperature), "St": f * D / U,
            "inside_fit": span[0] <= temperature <= span[1]}


def analyse(case, d, scale, T, law, dt, channel, duration, folder):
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
    f, resolution, share = spectral_line(t, vy)
    _, prominence, _, _ = shedding_spectrum(t, vy)
    return {**numbers(float(np.mean(temps)), law[2], f, D), "case": case, "d": d,
            "scale": scale, "inflow_T": T, "dt": dt, "channel": channel, "time": duration,
            "T_spread": float(np.std(temps)),
            "resolution": resolution, "line_share": share,
            "prominence": prominence, **envelope(t, vy, D),
            "amplitude": float(np.std(vy)),
            "vx_sides_correlation": float(np.corrcoef(up, down)[0, 1]),
            "vy_sides_correlation": float(np.corrcoef(probe[after, 5], probe[after, 7])[0, 1]),
            "wake_vx": float(probe[after, 2].mean()),
            "probe": np.column_stack([t, vy])}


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
                                           str(examples()), *args, "-log", "log.lammps",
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
    """What identifies a run: case, d, scale, inflow T, Z, dt, channel width, run time."""
    if isinstance(row_or_job, dict):
        r = row_or_job
        return (r["case"], r["d"], r["scale"], r["inflow_T"], r["Z"], r["dt"], r["channel"],
                r["time"])
    case, d, scale, T, law, dt, width, duration = row_or_job
    return (case, d, scale, T, law[2], dt, width, duration)


def same(a, b):
    return a[0] == b[0] and all(abs(x - y) < 1e-9 for x, y in zip(a[1:], b[1:]))


def save_probes(records):
    """Each run's (time, centre vy) record in PROBES: vy in single precision and the clock as
    its start and step (the probe samples at a fixed interval), all a redraw needs."""
    out = {}
    for k, record in enumerate(records):
        out[f"vy{k}"] = record[:, 1].astype(np.float32)
        out[f"clock{k}"] = np.array([record[0, 0], np.median(np.diff(record[:, 0]))])
    np.savez_compressed(PROBES, **out)


def read_with_probes():
    """The CSV's rows, each with its probe record (time, centre vy)."""
    rows, probes = read_csv(), np.load(PROBES)
    for k, r in enumerate(rows):
        vy = probes[f"vy{k}"].astype(float)
        start, step = probes[f"clock{k}"]
        r["probe"] = np.column_stack([start + step * np.arange(len(vy)), vy])
    return rows


COLUMNS = ["case", "d", "D", "scale", "inflow_T", "Z", "dt", "channel", "time", "T", "T_spread",
           "inside_fit", "nu", "Re", "Ma", "f", "St", "resolution", "line_share",
           "prominence", "half_width_st", "flatness", "flatness_error", "noise_share",
           "raw_flatness", "amplitude",
           "vx_sides_correlation", "vy_sides_correlation", "wake_vx", "wall_s"]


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


def onset_of(series_, resamples=2000):
    """The onset from the envelope of the long records (`series_`, sorted by Re): F above
    pi / 2 by twice its error is a noise-driven wake, below by as much one that oscillates by
    itself.  Near the onset F falls about linearly with the Stuart-Landau growth rate, itself
    linear in Re, so F = a + b Re is fitted (weights 1 / error^2) and Re_c is where the line
    reaches pi / 2, with a 95% interval from resampling the runs (a bootstrap)."""
    out = {"noise_driven": [r for r in series_ if r["flatness"] - 2 * r["flatness_error"]
                            > ONSET_FLATNESS],
           "self_sustained": [r for r in series_ if r["flatness"] + 2 * r["flatness_error"]
                              < ONSET_FLATNESS],
           "crossing": None, "interval": None, "fit": None}
    re = np.array([r["Re"] for r in series_])
    flat = np.array([r["flatness"] for r in series_])
    weight = np.array([1 / r["flatness_error"] for r in series_])

    def crossing(pick):
        slope, intercept = np.polyfit(re[pick], flat[pick], 1, w=weight[pick])
        return (ONSET_FLATNESS - intercept) / slope if slope < 0 else np.nan, slope, intercept

    if len(series_) >= 3:
        out["crossing"], slope, intercept = crossing(np.arange(len(re)))
        out["fit"] = (slope, intercept)
        rng = np.random.default_rng(7)
        samples = [crossing(rng.integers(len(re), size=len(re)))[0] for _ in range(resamples)]
        falling = np.array(samples)[np.isfinite(samples)]
        out["falling_share"] = len(falling) / resamples
        if len(falling) > resamples / 2 and np.isfinite(out["crossing"]):
            # the resampled lines that do not fall have no crossing: the interval is the
            # others', so read it with the share that fall
            out["interval"] = tuple(float(v) for v in np.percentile(falling, [2.5, 97.5]))
        if not np.isfinite(out["crossing"]):
            out["crossing"] = None
    return out


def verdicts(rows):
    """Which runs shed (a line LINE times as prominent as the control's); the sweep and the
    onset series sorted by Re; and the onset (onset_of the onset series)."""
    control = next(r for r in rows if r["case"] == "control")
    for r in rows:
        r["sheds"] = r["prominence"] >= LINE * control["prominence"]
    return control, series(rows, "sweep"), onset_of(series(rows, "onset"))


def above_onset(runs, onset):
    """The runs that shed clearly above the located onset: above its 95% interval's top (all
    that shed if it is not located)."""
    top = onset["interval"][1] if onset["interval"] else onset["crossing"]
    return [r for r in runs if r["sheds"] and (top is None or r["Re"] > top)]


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
                               ("wide", "C2", f"channel {WIDE} d"),
                               ("onset", "C0", f"channel {WIDTH} d, long records")):
        for n, r in enumerate(series(rows, case)):
            ax.errorbar(r["Re"], r["St"], yerr=r["half_width_st"], color=colour,
                        capsize=3, fmt="o" if r["sheds"] else "x",
                        mfc=colour if r in onset["self_sustained"] else "none",
                        label=name if n == 0 else None)
        mine = series(rows, case)
        if mine and case != "onset":
            ax.axhline(np.mean([acoustic_strouhal(r) for r in mine]), color=colour, ls="--",
                       lw=0.8, label=f"{name}: first transverse acoustic mode")
    ax.axvline(ONSET, color="gray", ls=":", label=f"onset Re {ONSET} (Provansal et al. 1987)")
    if onset["crossing"]:
        ax.axvline(onset["crossing"], color="C3", ls="-", lw=0.8, label="onset here")
    ax.set(xlabel="Re = U D / nu(T)", ylabel="St = f D / U", ylim=(0, 0.35),
           title="St against Re (filled: self-sustained; bars: the line's half width)")
    ax.legend(fontsize=7)
    ax = axes[1]
    for case, colour in (("onset", "C0"), ("sweep", "k")):
        mine = series(rows, case)
        ax.errorbar([r["Re"] for r in mine], [r["flatness"] for r in mine],
                    yerr=[2 * r["flatness_error"] for r in mine], fmt="o", color=colour,
                    capsize=3, label=f"{case}: {min(r['time'] for r in mine) - SETTLE:.0f}-"
                    f"{max(r['time'] for r in mine) - SETTLE:.0f} d/U records")
    for level, text in ((2, "Gaussian: noise-driven"), (ONSET_FLATNESS, "pi/2: the onset"),
                        (1, "limit cycle")):
        ax.axhline(level, color="gray", ls=":", lw=0.8)
        ax.text(ax.get_xlim()[1], level, text, fontsize=7, ha="right", va="bottom")
    if onset["crossing"]:
        ax.axvline(onset["crossing"], color="C3", lw=0.8)
        slope, intercept = onset["fit"]
        re = np.array([min(r["Re"] for r in series(rows, "onset")),
                       max(r["Re"] for r in series(rows, "onset"))])
        ax.plot(re, intercept + slope * re, color="C0", lw=1, label="F = a + b Re (onset runs)")
        if onset["interval"]:
            ax.axvspan(*onset["interval"], color="C3", alpha=0.12, label="Re_c, 95% interval")
    ax.set(xlabel="Re", ylabel="envelope flatness <|A|^4> / <|A|^2>^2 (+- 2 errors)",
           title=f"onset of shedding: Re_c {onset['crossing'] or float('nan'):.0f}")
    ax.legend(fontsize=7)
    ax = axes[2]
    picked = [control, *series(rows, "onset")[:1], sweep[0], sweep[-1]]
    for r in picked:
        if "probe" not in r:
            continue
        record = r["probe"]
        freqs, power = signal.periodogram(record[:, 1] - record[:, 1].mean(),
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


def onset_paragraph(onset, onset_series, sweep):
    """What the long records say about the onset, in words and numbers."""
    def listing(runs):
        return ", ".join(f"Re {r['Re']:.0f} (F {r['flatness']:.2f} +- "
                         f"{2 * r['flatness_error']:.2f})" for r in runs) or "none"

    text = [f"The onset, from {len(onset_series)} runs with records of "
            f"{min(r['time'] for r in onset_series) - SETTLE:g}-"
            f"{max(r['time'] for r in onset_series) - SETTLE:g} d/U "
            f"(disks d {min(r['d'] for r in onset_series):g}-"
            f"{max(r['d'] for r in onset_series):g}, Re "
            f"{onset_series[0]['Re']:.0f}-{onset_series[-1]['Re']:.0f}).  This fluid's "
            "thermal noise drives the wake all the time, so a line alone does not tell a "
            "stable wake from one that oscillates by itself: a stable wake rings at its own "
            "frequency with a line as wide as its damping rate / 2 pi.  What tells them apart is "
            "the envelope A of the centre probe's line (its band f +- 0.35 f): near a Hopf "
            "bifurcation A obeys the Stuart-Landau equation, and its flatness "
            "F = <|A|^4> / <|A|^2>^2 is 2 below the onset (A Gaussian), pi/2 at it and falls "
            "toward 1 above it (a limit cycle), whatever the noise's strength.  The probe's own "
            "noise under the line (the flat background of a Lorentzian fit by Whittle's "
            "likelihood) is removed from F; errors are jackknifed over 8 pieces of the "
            "record.  Noise-driven (F above pi/2 by two errors): "
            f"{listing(onset['noise_driven'])}; oscillating by itself (below by two errors): "
            f"{listing(onset['self_sustained'])}."]
    if onset["crossing"]:
        slope, _ = onset["fit"]
        interval = (f" (bootstrap 95% interval {onset['interval'][0]:.0f}-"
                    f"{onset['interval'][1]:.0f}; {onset['falling_share']:.0%} of the "
                    "resampled lines fall)" if onset["interval"] else
                    f" (no interval: only {onset['falling_share']:.0%} of the resampled "
                    "lines fall)")
        text.append(f"A straight line F(Re) through these runs (weights 1 / error^2) falls "
                    f"{-slope:.4f} per unit Re and reaches pi/2 at Re_c = "
                    f"{onset['crossing']:.0f}{interval}, where a cylinder's onset is {ONSET} "
                    "(Provansal, Mathis & Boyer 1987).")
    else:
        text.append("F does not fall through pi/2 within these runs, so the onset is not "
                    "located.")
    text.append("The analysis reads a Stuart-Landau record exactly at its onset about 0.06 "
                "below pi/2 (1.51 +- 0.03 over synthetic records of ~200 periods: the band "
                "cuts the envelope's fastest part; unittest test_wake_and_jet_studies), so "
                "the crossing lies a little below the true onset.  The sweep's own records "
                "(45 d/U) are too short for F: their errors are several times larger.")
    return "  ".join(text)


def gallery_lines(rows, elapsed=None):
    control, sweep, onset = verdicts(rows)
    step = {r["dt"]: r for r in rows if r["case"] == "step"}
    narrow = step[DT]
    zhigh = next(r for r in rows if r["case"] == "z-high")
    hot = next(r for r in sweep if r["d"] == zhigh["d"] and r["inflow_T"] == zhigh["inflow_T"])
    wide_series = series(rows, "wide")
    onset_series = series(rows, "onset")
    table = ["| channel / d | d | record (d/U) | inflow T | T at the disk | Re | Ma | St | St on "
             "the gap speed U / (1 - d / W) | Williamson | line half width (St) / resolution | "
             "power share of the line | prominence (control's) | envelope flatness F (+- 2 "
             "errors) | vx sides corr. | vy sides corr. | sheds |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sweep + wide_series + onset_series:
        ref = WILLIAMSON[2](r["Re"]) if WILLIAMSON[1][0] <= r["Re"] <= WILLIAMSON[1][1] else None
        table.append(
            f"| {r['channel']:g} | {r['d']:g} | {r['time'] - SETTLE:g} | {r['inflow_T']:g} | "
            f"{r['T']:.3f} | {r['Re']:.0f} | {r['Ma']:.2f} | "
            f"{r['St']:.3f} | {gap_strouhal(r):.3f} | "
            f"{f'{ref:.3f}' if ref else '-'} | {r['half_width_st']:.4f} / "
            f"{resolution_st(r):.4f} | {r['line_share']:.2f} | {r['prominence']:.0f} "
            f"({control['prominence']:.0f}) | {r['flatness']:.2f} +- "
            f"{2 * r['flatness_error']:.2f} | {r['vx_sides_correlation']:+.2f} | "
            f"{r['vy_sides_correlation']:+.2f} | {'yes' if r['sheds'] else 'no'} |")
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    onset_text = onset_paragraph(onset, onset_series, sweep)
    shedding = above_onset(sweep, onset)
    flat = (min(r["St"] for r in shedding), max(r["St"] for r in shedding)) if shedding else None

    def versus_williamson(rows_):
        ratios = [gap_strouhal(r) / WILLIAMSON[2](r["Re"]) for r in rows_
                  if WILLIAMSON[1][0] <= r["Re"] <= WILLIAMSON[1][1]]
        return f"{min(ratios):.2f}-{max(ratios):.2f}" if ratios else "-"

    channels = ""
    if flat and wide_series:
        channels = (
            f"Above the onset St is flat in the {WIDTH} d channel, {flat[0]:.3f}-{flat[1]:.3f} "
            f"from Re {shedding[0]['Re']:.0f} to {shedding[-1]['Re']:.0f}, where Williamson's and "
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
    return section("von-karman-strouhal", "python/meso_luciani/studies/von_karman.py", [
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
        f"{TIME - SETTLE} d/U (Hann window); the line's half width is that of a Lorentzian on a "
        "flat background fitted to the periodogram, the resolution 1 / record; the share is "
        "the part of the power between f/2 and 2f within 3 bins of the peak.  A run sheds when "
        f"its line stands out {LINE:g} times more than the same probe's largest bin without "
        "the disk.", "",
        "![St against Re](../examples/von-karman/strouhal.png)", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies von-karman` ({took}).", "",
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


class VonKarman(Study):
    """Its rows carry each run's probe record ("probe"), kept apart in PROBES."""
    name, missing = "von-karman-strouhal", True

    def jobs(self, args, done):
        """The indices into JOBS not in `done`, the longest runs first."""
        self.kept = {k: next(r for r in done if same(key(r), key(job)))
                     for k, job in enumerate(JOBS) if any(same(key(r), key(job)) for r in done)}
        self.todo = sorted((k for k in range(len(JOBS)) if k not in self.kept),
                           key=lambda k: -JOBS[k][2] ** 3 * JOBS[k][6] * JOBS[k][7] / JOBS[k][5])
        return self.todo

    def run(self, k):
        return run(JOBS[k], self.command, self.env)

    def report(self, count, total, k, row):
        print(f"{count}/{total} {JOBS[k]}: {dict((n, v) for n, v in row.items() if n != 'probe')}",
              flush=True)

    def rows(self, results, done, args):
        """Every job's row in JOBS's order, the probe records saved; read back as a redraw
        reads them."""
        ran = dict(zip(self.todo, results))
        rows = [self.kept[k] if k in self.kept else ran[k] for k in range(len(JOBS))]
        save_probes([r.pop("probe") for r in rows])
        write_csv(rows)
        return read_with_probes()

    def read(self):
        return read_with_probes()

    def write(self, rows):
        write_csv(rows)

    def redraw(self, rows, args):   # nu, Re and Ma again from the current fluid-properties measurements
        fluid_rows = fluid_properties.read_csv()
        rows = [{**r, **numbers(r["T"], r["Z"], r["f"], r["D"], fluid_rows),
                 **envelope(r["probe"][:, 0], r["probe"][:, 1], r["D"])} for r in rows]
        write_csv(rows)
        return rows

    def draw(self, rows):
        draw(rows)

    def section(self, rows, elapsed):
        return gallery_lines(rows, elapsed)


STUDY = VonKarman()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
