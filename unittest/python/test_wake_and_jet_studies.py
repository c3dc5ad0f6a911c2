# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Issue 18, parts 4 and 5: the von Karman street swept in Re (python/meso_luciani/studies/von_karman.py)
and the jet into a medium against the plane-jet similarity laws
(python/meso_luciani/studies/jet_into_medium.py).  Short seeded cases run here; the full studies' committed
CSVs are checked for what they established."""

import math

import numpy as np

from conftest import lammps_command, version_independent

pytestmark = version_independent

from meso_luciani.studies import jet_into_medium as JET
from meso_luciani.studies import von_karman as KARMAN
def test_a_disk_at_re_near_50_sheds_a_street_that_the_empty_channel_does_not():
    """The smallest geometry of the sweep's design (d 12, inflow T 0.2: Re ~46 at the disk's
    temperature): the centre probe's transverse velocity has a spectral peak far above the empty
    channel's, at a cylinder-like Strouhal number, and the wake is a street: the side probes'
    vx in opposition, their vy together.  Runs in both lanes; in Debian's 29Sep2021 it fails
    without examples/channel's per-step neighbour check (its default delay 10 lets grains into
    the disk unseen: the wake heats to T 30, St 3.1)."""
    command, env = lammps_command()
    wake = KARMAN.run(("sweep", 12, 12, 0.2, KARMAN.IP1, KARMAN.DT, KARMAN.WIDTH, KARMAN.TIME),
                      command, env)
    control = KARMAN.run(("control", 0, 12, 0.2, KARMAN.IP1, KARMAN.DT, KARMAN.WIDTH,
                          KARMAN.CONTROL_TIME), command, env)
    assert 35 < wake["Re"] < 60 and 0.4 < wake["Ma"] < 0.6, wake
    assert wake["prominence"] > 4 * control["prominence"], (wake, control)
    assert wake["amplitude"] > 2 * control["amplitude"], (wake, control)
    assert 0.12 < wake["St"] < 0.3, wake
    assert wake["vx_sides_correlation"] < -0.4 < control["vx_sides_correlation"], (wake, control)
    assert wake["vy_sides_correlation"] > 0.3, wake
    # the disk slows the stream behind it; the empty channel's probe sees the stream
    assert wake["wake_vx"] < 0.3 * KARMAN.U < control["wake_vx"], (wake, control)
    # the inlet is a thermostat: the empty channel stays near its inflow temperature
    assert abs(control["T"] / 0.2 - 1) < 0.15, control


def test_spectral_line_tells_a_line_from_a_broad_hump():
    """spectral_line on synthetic signals: a sine of known frequency in noise is found to a
    tenth of the resolution, with nearly all the power near its peak; an oscillator whose phase
    diffuses (a Lorentzian of full width D / pi, 13 bins here) keeps far less of it there."""
    rng = np.random.default_rng(3)
    t = np.arange(0, 2000, 0.4)
    f, resolution, share = KARMAN.spectral_line(
        t, np.sin(2 * np.pi * 0.0123 * t) + 0.3 * rng.standard_normal(len(t)))
    assert abs(f - 0.0123) < 0.1 * resolution
    assert share > 0.95
    for seed in range(4):
        rng = np.random.default_rng(seed)
        phase = np.cumsum(math.sqrt(2 * 0.02 * 0.4) * rng.standard_normal(len(t)))
        _, _, broad = KARMAN.spectral_line(t, np.sin(2 * np.pi * 0.0123 * t + phase))
        assert broad < 0.7, (seed, broad)


def stuart_landau(a, seed, steps=20000, dt=0.4, frequency=0.03, g=0.5, noise=0.0005):
    """The real part of a Stuart-Landau oscillator dA = ((s + i w) A - g |A|^2 A) dt + noise
    whose stationary |A|^2 density is ~ exp(a y - y^2 / 2), y = |A|^2 sqrt(g / Q): a < 0 below
    the Hopf onset, a > 0 above.  g 0: a linear damped oscillator of damping rate -a.  The
    linear part is stepped exactly (an Euler step of the rotation would add growth)."""
    rng = np.random.default_rng(seed)
    s = a * math.sqrt(g * noise) if g else a
    turn = np.exp((s + 2j * math.pi * frequency) * dt)
    kicks = math.sqrt(noise * dt) * (rng.standard_normal(steps) + 1j * rng.standard_normal(steps))
    A, out = 0j, np.empty(steps)
    for n in range(steps):
        A = A * turn - dt * g * abs(A) ** 2 * A + kicks[n]
        out[n] = A.real
    return np.arange(steps) * dt, out


def test_the_envelope_tells_a_noise_driven_wake_from_one_that_oscillates_by_itself():
    """envelope_flatness on Stuart-Landau records: near 2 well below the onset (a Gaussian
    amplitude), near 1 well above it (a limit cycle), between the two at it (a little below
    pi/2, as the study states); the probe's own white noise, as strong as the signal, moves
    it by little once removed; and lorentzian_line finds a damped oscillator's damping rate
    / 2 pi as the line's half width."""
    flat = {}
    for a in (-3.0, 0.0, 3.0):
        t, x = stuart_landau(a, seed=4)
        flat[a] = KARMAN.envelope_flatness(t, x, 0.03)
        noisy = x + x.std() * np.random.default_rng(5).standard_normal(len(x))
        assert abs(KARMAN.envelope_flatness(t, noisy, 0.03)[0] - flat[a][0]) < 0.1, a
    assert flat[-3.0][0] > 1.7 and flat[3.0][0] < 1.15, flat
    assert flat[3.0][0] + 2 * flat[3.0][1] < flat[0.0][0] < flat[-3.0][0] - 2 * flat[-3.0][1]
    # exactly at the onset the band's limit lowers it a little (the study's stated bias)
    at_onset = [KARMAN.envelope_flatness(*stuart_landau(0.0, seed), 0.03)[0]
                for seed in range(1, 7)]
    assert 1.45 < np.mean(at_onset) < math.pi / 2 - 0.02, at_onset
    t, x = stuart_landau(-0.02, seed=6, steps=40000, g=0.0)
    _, half_width, _, _ = KARMAN.lorentzian_line(t, x, 0.03)
    assert abs(2 * math.pi * half_width / 0.02 - 1) < 0.2, half_width


def test_the_strouhal_sweep_established_its_numbers():
    """The committed sweep (strouhal.csv): every Re from a measured viscosity, Re 23-148 at
    Ma 0.5; every run sheds a street; in the 5 d channel St is flat above the onset and above
    the unconfined cylinder's curve, in the 8 d channel lower; the time step moves St by less
    than the record resolves; Z high cools the stream out of shedding."""
    rows = KARMAN.read_csv()
    control, sweep, onset = KARMAN.verdicts(rows)
    res = [r["Re"] for r in sweep]
    assert min(res) < 25 and max(res) > 145, res
    assert all(r["inside_fit"] and 0.45 < r["Ma"] < 0.6 for r in sweep)
    assert all(r["sheds"] for r in sweep)
    for r in sweep:
        assert r["vx_sides_correlation"] < -0.3 < 0.3 < r["vy_sides_correlation"], r
        assert r["line_share"] > 0.9, r
    above = KARMAN.above_onset(sweep, onset)
    assert len(above) >= 5
    assert max(r["St"] for r in above) - min(r["St"] for r in above) < 0.02
    for r in above:
        if KARMAN.WILLIAMSON[1][0] <= r["Re"] <= KARMAN.WILLIAMSON[1][1]:
            assert r["St"] > KARMAN.WILLIAMSON[2](r["Re"]) + 0.02, r
    wide = KARMAN.series(rows, "wide")
    assert len(wide) >= 3
    assert np.mean([r["St"] for r in wide]) < np.mean([r["St"] for r in above]) - 0.03
    for r in wide:   # on the speed past the disk, near an unconfined cylinder's
        if KARMAN.WILLIAMSON[1][0] <= r["Re"] <= KARMAN.WILLIAMSON[1][1]:
            assert abs(KARMAN.gap_strouhal(r) / KARMAN.WILLIAMSON[2](r["Re"]) - 1) < 0.15, r
    step = {r["dt"]: r for r in rows if r["case"] == "step"}
    assert abs(step[KARMAN.DT]["St"] - step[KARMAN.DT / 2]["St"]) < \
        KARMAN.resolution_st(step[KARMAN.DT])
    zhigh = next(r for r in rows if r["case"] == "z-high")
    twin = next(r for r in sweep if r["d"] == zhigh["d"] and r["inflow_T"] == zhigh["inflow_T"])
    assert zhigh["T"] < 0.5 * twin["T"] and not zhigh["sheds"], (zhigh, twin)


def test_the_long_records_locate_the_onset_between_a_noise_driven_and_a_self_sustained_wake():
    """The committed onset series (strouhal.csv, records of hundreds of d/U): its lowest Re is
    a noise-driven wake (the envelope's flatness above pi/2 by two errors), its highest one that
    oscillates by itself (below by two errors), and the straight line through F(Re) reaches
    pi/2 between them, with a bootstrap interval."""
    rows = KARMAN.read_csv()
    control, sweep, onset = KARMAN.verdicts(rows)
    runs = KARMAN.series(rows, "onset")
    assert len(runs) >= 6 and min(r["time"] for r in runs) >= 5 * KARMAN.TIME
    assert runs[0] in onset["noise_driven"] and runs[-1] in onset["self_sustained"], runs
    assert runs[0]["Re"] < onset["crossing"] < runs[-1]["Re"], onset
    assert onset["interval"] and onset["interval"][0] < onset["crossing"] < onset["interval"][1]
    assert all(r["noise_share"] < 0.3 for r in runs), runs   # the wake, not the probe's noise


def test_an_equilibrated_medium_takes_a_jet_that_spreads_slows_and_loses_momentum():
    """A short jet (box 144 x 96, t 800): the medium settles at the thermostat's temperature
    before the jet starts; over its first 10 widths the jet widens while its centreline excess
    speed falls, and by 15 widths its mean flow's momentum flux int U_excess^2 dy has fallen
    to below half, far beyond the study's 25% (in the full study's three seeds it is 0.79 -
    0.91 of the first station's at 5 widths and 0.28 - 0.45 at 15: within 10 widths one seed's
    fall is chance, so the test reads it further on).  Runs in both lanes."""
    command, env = lammps_command()
    row, st = JET.run(5, command, env, time_=800, Lx=144, Ly=96)
    assert abs(row["settle_T"] / JET.T - 1) < 0.05, row
    near = st[:, 0] <= 10 * JET.W
    x, uc, b = st[near, 0], st[near, 1], st[near, 2]
    assert len(x) >= 5, st
    assert np.polyfit(x, b, 1)[0] > 0 and np.polyfit(x, uc, 1)[0] < 0, st
    assert b[-1] > 2 * b[0] and uc[-1] < 0.5 * uc[0], st
    flux = st[st[:, 0] <= 15 * JET.W, 3]
    assert flux[-1] < 0.5 * flux[0], st


def test_the_jet_study_established_which_similarity_law_holds():
    """The committed jet study (jet-spreading.csv): the medium was settled at its temperature
    when the jet started, the jet's Re is that of a laminar jet, and neither similarity law
    applies, because the momentum flux both conserve falls along the jet in every seed."""
    rows, profiles = JET.read_csv()
    assert len(rows) == len(JET.SEEDS)
    assert all(abs(r["settle_T"] / JET.T - 1) < 0.05 for r in rows)
    assert all(r["inside_fit"] and r["Re"] < 30 for r in rows)
    n, m, law, distance = JET.verdict(rows)
    assert law == "neither", (n, m, distance)
    assert all(r["M_drift"] < -JET.MOMENTUM for r in rows), [r["M_drift"] for r in rows]


def test_the_jets_lost_mean_momentum_reappears_as_pressure_not_as_reynolds_stress():
    """The committed jet study's momentum budget (compute stress/atom and vx^2, vy^2 on the
    grid): along the fitted stations the mean flow loses more than half its flux; the whole
    flux through the channel changes by less than a third of that loss; the unsteady flow's
    Reynolds stress gains less than half of it and the pressure and viscous rest more than a
    third (the seeds' 95% intervals)."""
    rows, _ = JET.read_csv()
    interval = {k: JET.confidence_interval([r[k] for r in rows]) for k in
                ("flux_change", "mean_flow_change", "reynolds_change", "pressure_change")}
    lost = -interval["mean_flow_change"][0]
    assert lost > 0.5, interval
    assert abs(interval["flux_change"][0]) < lost / 3, interval
    assert sum(interval["reynolds_change"]) < lost / 2, interval
    assert interval["pressure_change"][0] - interval["pressure_change"][1] > lost / 3, interval
