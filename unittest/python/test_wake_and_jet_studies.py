# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Issue 18, parts 4 and 5: the von Karman street swept in Re (examples/von-karman/study.py)
and the jet into a medium against the plane-jet similarity laws
(examples/jet-into-medium/study.py).  Short seeded cases run here; the full studies' committed
CSVs are checked for what they established."""

import math

import numpy as np
import pytest

from conftest import TARGET, lammps_command, study_module

KARMAN = study_module("von-karman")
JET = study_module("jet-into-medium")
# The studies' inlet thermostat (examples/channel, inlet_T > 0) needs LAMMPS 29Aug2024: in
# Debian's 29Sep2021 its noise heats the fringe without bound
needs_2024 = pytest.mark.skipif(TARGET != "plugin", reason="the inlet thermostat needs the "
                                "29Aug2024 lane (Debian's 29Sep2021 heats without bound)")


@needs_2024
def test_a_disk_at_re_near_50_sheds_a_street_that_the_empty_channel_does_not():
    """The smallest geometry of the sweep's design (d 12, inflow T 0.2: Re ~46 at the disk's
    temperature): the centre probe's transverse velocity has a spectral peak far above the empty
    channel's, at a cylinder-like Strouhal number, and the wake is a street: the side probes'
    vx in opposition, their vy together."""
    command, env = lammps_command()
    wake = KARMAN.run(("sweep", 12, 12, 0.2, KARMAN.IP1, KARMAN.DT, KARMAN.WIDTH), command,
                      env)
    control = KARMAN.run(("control", 0, 12, 0.2, KARMAN.IP1, KARMAN.DT, KARMAN.WIDTH),
                         command, env)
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
    tenth of the resolution, with a width near the resolution and nearly all the power near its
    peak; an oscillator whose phase diffuses (a Lorentzian of full width D / pi, 13 bins here)
    keeps far less of it there."""
    rng = np.random.default_rng(3)
    t = np.arange(0, 2000, 0.4)
    f, width, resolution, share = KARMAN.spectral_line(
        t, np.sin(2 * np.pi * 0.0123 * t) + 0.3 * rng.standard_normal(len(t)))
    assert abs(f - 0.0123) < 0.1 * resolution
    assert width < 2.5 * resolution and share > 0.95
    for seed in range(4):
        rng = np.random.default_rng(seed)
        phase = np.cumsum(math.sqrt(2 * 0.02 * 0.4) * rng.standard_normal(len(t)))
        _, _, _, broad = KARMAN.spectral_line(t, np.sin(2 * np.pi * 0.0123 * t + phase))
        assert broad < 0.7, (seed, broad)


def test_the_strouhal_sweep_established_its_numbers():
    """The committed sweep (strouhal.csv): every Re from a measured viscosity, Re 23-148 at
    Ma 0.5; every run sheds a street, periodically already at the lowest Re, below a
    cylinder's onset; in the 5 d channel St is flat and above the unconfined cylinder's curve,
    in the 8 d channel lower; the time step moves St by less than the record resolves; Z high
    cools the stream out of shedding."""
    rows = KARMAN.read_csv()
    control, sweep, onset = KARMAN.verdicts(rows)
    res = [r["Re"] for r in sweep]
    assert min(res) < 25 and max(res) > 145, res
    assert all(r["inside_fit"] and 0.45 < r["Ma"] < 0.6 for r in sweep)
    assert all(r["sheds"] for r in sweep)
    for r in sweep:
        assert r["vx_sides_correlation"] < -0.3 < 0.3 < r["vy_sides_correlation"], r
        assert r["line_share"] > 0.9, r
    assert onset["bracket"][1] == min(res) < KARMAN.ONSET
    periodic = [r for r in sweep if r["periodic"]]
    assert len(periodic) >= 5
    assert max(r["St"] for r in periodic) - min(r["St"] for r in periodic) < 0.02
    for r in periodic:
        if KARMAN.WILLIAMSON[1][0] <= r["Re"] <= KARMAN.WILLIAMSON[1][1]:
            assert r["St"] > KARMAN.WILLIAMSON[2](r["Re"]) + 0.02, r
    wide = KARMAN.series(rows, "wide")
    assert len(wide) >= 3
    assert np.mean([r["St"] for r in wide]) < np.mean([r["St"] for r in periodic]) - 0.03
    for r in wide:   # on the speed past the disk, near an unconfined cylinder's
        if KARMAN.WILLIAMSON[1][0] <= r["Re"] <= KARMAN.WILLIAMSON[1][1]:
            assert abs(KARMAN.gap_strouhal(r) / KARMAN.WILLIAMSON[2](r["Re"]) - 1) < 0.15, r
    step = {r["dt"]: r for r in rows if r["case"] == "step"}
    assert abs(step[KARMAN.DT]["St"] - step[KARMAN.DT / 2]["St"]) < \
        KARMAN.resolution_st(step[KARMAN.DT])
    zhigh = next(r for r in rows if r["case"] == "z-high")
    twin = next(r for r in sweep if r["d"] == zhigh["d"] and r["inflow_T"] == zhigh["inflow_T"])
    assert zhigh["T"] < 0.5 * twin["T"] and not zhigh["sheds"], (zhigh, twin)


@needs_2024
def test_an_equilibrated_medium_takes_a_jet_that_spreads_slows_and_loses_momentum():
    """A short jet (box 144 x 96, t 800): the medium settles at the thermostat's temperature
    before the jet starts; over its first 10 widths the jet widens while its centreline excess
    speed falls, and its mean flow's momentum flux falls by more than the study's 25%, as in
    the full study (where neither similarity law applies for that reason)."""
    command, env = lammps_command()
    row, st = JET.run(5, command, env, time_=800, Lx=144, Ly=96)
    assert abs(row["settle_T"] / JET.T - 1) < 0.05, row
    near = st[:, 0] <= 10 * JET.W
    x, uc, b, flux = st[near, 0], st[near, 1], st[near, 2], st[near, 3]
    assert len(x) >= 5, st
    assert np.polyfit(x, b, 1)[0] > 0 and np.polyfit(x, uc, 1)[0] < 0, st
    assert b[-1] > 2 * b[0] and uc[-1] < 0.5 * uc[0], st
    assert flux[-1] < (1 - JET.MOMENTUM) * flux[0], st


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
