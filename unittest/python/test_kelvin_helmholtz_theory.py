# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""python/meso_luciani/studies/kelvin_helmholtz.py (issue 18, part 3): the growth-rate fit on a series of
known rate, the held base flow of in.kelvin-helmholtz-linear in a short run, the fit's floor
in a fluid at rest (a short run), and what the committed study measured."""

import math

import numpy as np
import pytest

from conftest import lammps_command, measurement, version_independent

pytestmark = version_independent

from meso_luciani.studies import kelvin_helmholtz as STUDY


def test_growth_fit_on_a_known_exponential(tmp_path):
    """A displacement mode that rises fast at first (the kick's transient), then grows as
    exp(sigma t) with noise, then saturates beyond the linear range: the fit takes the middle
    part alone and recovers sigma."""
    rng = np.random.default_rng(5)
    k, t = 0.03, np.arange(0, 900, 5.0)
    sigma = {"lower": 0.005, "upper": 0.004}
    start = 0.02 / k                   # k |Y| = 0.02 at t = 100, below EARLY
    columns = [t]
    for layer in ("lower", "upper"):
        Y = np.where(t < 100, start * (t / 100) ** 3, start * np.exp(sigma[layer] * (t - 100)))
        Y = Y * (1 + rng.normal(0, 0.01, len(t)))
        Y = np.minimum(Y, 2 * STUDY.LINEAR / k)          # saturated, beyond the fit
        phase = 0.3
        columns += [Y * math.cos(phase), Y * math.sin(phase)]
    np.savetxt(tmp_path / "x.modes", np.column_stack(columns))
    (lower, err, begin, end), (upper, *_) = STUDY.measured_growth(tmp_path / "x.modes", k)
    assert lower == pytest.approx(sigma["lower"], rel=0.02) and err < 1e-4
    assert upper == pytest.approx(sigma["upper"], rel=0.02)
    assert begin > 100 and k * start * math.exp(sigma["lower"] * (end - 100)) <= STUDY.LINEAR


def held_thickness(tmp_path, nu):
    command, env = lammps_command()
    # no mode is kicked, so k only sets the box's length (2 pi delta / k): 0.6, half the
    # study's box, holds (seed 7, 29Aug2024) 1.07 with nu and spreads to 1.63 without, as the
    # study's length did (1.11, 1.75) at twice the cost
    variables = {"law": "ip1", "delta": 8, "k": 0.6, "nu": nu, "time": 100, "settle": 20,
                 "amplitude": 0.0, "seed": 7}
    return STUDY.run_scene("in.kelvin-helmholtz-linear", variables, command, env,
                           lambda folder, out: STUDY.read_profile(
                               folder / "kelvin-helmholtz-linear.profile", delta=8))


def test_the_seeds_mean_mode_recovers_a_rate_that_single_runs_scatter_about(tmp_path):
    """coherent_growth on synthetic mode series: a kicked mode of one phase growing at sigma,
    plus thermal waves that are excited all the time (complex noise of random phase) and
    amplified at the same rate.  Single runs' fits scatter by more than 15%; the fit of the 16
    seeds' mean complex mode is within 10% of sigma, and a bootstrap over seeds brackets it."""
    sigma, k, seeds, step = 0.01, 0.031, range(16), 5.0
    t = np.arange(0, 500, step)
    rng = np.random.default_rng(11)
    singles = []
    for seed in seeds:
        columns = [t]
        for _ in range(2):   # the two layers
            mode = (0.01 / k) * np.exp(sigma * t) * (1 + 0.5j)
            waves = np.zeros(len(t), complex)
            for j in range(1, len(t)):
                waves[j] = waves[j - 1] * np.exp(sigma * step) + 0.004 / k * np.sqrt(step) * (
                    rng.standard_normal() + 1j * rng.standard_normal())
            columns += [(mode + waves).real, (mode + waves).imag]
        np.savetxt(tmp_path / f"ip1-{seed}.modes", np.column_stack(columns))
        singles += [r for r, *_ in STUDY.measured_growth(tmp_path / f"ip1-{seed}.modes", k)]
    assert np.nanstd(singles) > 0.15 * sigma
    coherent = STUDY.coherent_growth("ip1", k * STUDY.DELTA, seeds, folder=tmp_path)
    assert all(abs(r / sigma - 1) < 0.1 for r in coherent), coherent
    boot = [np.nanmean(STUDY.coherent_growth("ip1", k * STUDY.DELTA, seeds,
                                             np.random.default_rng(n), tmp_path))
            for n in range(50)]
    assert np.percentile(boot, 2.5) <= sigma <= np.percentile(boot, 97.5)


@measurement
def test_the_measured_viscosity_holds_the_base_flow(tmp_path):
    """The body force -m nu u'' cancels the layer's viscous spreading when nu is the fluid's:
    with the viscosity fluid-properties measured, the tanh layer keeps its thickness over
    100 time units (within 15%); without the force it spreads by more than 40%."""
    nu = STUDY.kinematic_viscosity("ip1")
    assert held_thickness(tmp_path, nu) == pytest.approx(1.0, abs=0.15)
    assert held_thickness(tmp_path, 0.0) > 1.4


@measurement
def test_a_fresh_fluid_at_rest_gives_the_growth_fit_a_rate_of_the_theorys_size(tmp_path):
    """The growth study's at-rest control on fresh output, at half its layer (delta 5, a box
    101 x 80, 400 time units, seed 2024; about 40 s): the IP1 fluid kicked as the study kicks
    it, in antithetic pairs, but with the base flow off (shear 0), where no instability can
    grow.  The study's fit still finds a positive rate in both layers, on average more than a
    quarter of the Orr-Sommerfeld rate the sheared layer would have (measured, Debian's LAMMPS:
    0.39 of it for seed 2024 and 0.81 for 2025, where the sheared layer's own fits give 0.80 and
    0.54): the fit does not measure the instability alone, as the gallery says.  Fails for the
    same run frozen to T 0.001, where the displacement mode never reaches k |Y| 0.03 and the fit
    finds nothing (checked)."""
    command, env = lammps_command()
    rows = STUDY.growth_run("ip1", 2024, command, env, time_=400, delta=5, folder=tmp_path,
                            shear=0)
    rates = [r["rate"] for r in rows]
    assert all(math.isfinite(r) and r > 0 for r in rates), rows
    assert np.mean(rates) > 0.25 * rows[0]["theory"], rows


def test_the_committed_growth_rates_are_modal_growth():
    """(A test of the analysis of the committed CSV.)  The committed runs, refitted from their mode series: every law's mean growth rate is
    positive and below the inviscid tanh layer's 0.19 U / delta, which no modal growth can
    exceed; the Orr-Sommerfeld rate at each run's Re is below that bound too."""
    summary = STUDY.growth_summary(STUDY.refit(STUDY.read(STUDY.GROWTH_CSV)))
    for law, s in summary.items():
        assert 0 < s["rate"][0] < s["michalke"], (law, s)
        assert 0 < s["theory"] < s["michalke"]


def test_the_committed_growth_rates_agree_with_orr_sommerfeld():
    """(A test of the analysis of the committed CSV.)  The committed runs (kicked at KICK U, both layers of every seed): for each law the 95%
    interval of the runs' growth rates includes the Orr-Sommerfeld rate of the tanh layer at
    the run's Re, and it is narrower than the theory itself (a test that could fail)."""
    summary = STUDY.growth_summary(STUDY.refit(STUDY.read(STUDY.GROWTH_CSV)))
    for law, s in summary.items():
        mean, half = s["rate"]
        assert half < 0.5 * s["theory"], (law, s)
        assert mean - half <= s["theory"] <= mean + half, (law, s)


@measurement
def test_a_fresh_ip2_layer_cools_to_hypersonic_and_does_not_roll_up():
    """The IP2 question on fresh output, not the CSV: one periodic layer of the sweep's first
    point (rho 1, T0 0.01, Z 0.1, Dv 1.5; about 20 s) beside its IP1 control.  The IP2 gas's
    dashpots take its thermal energy: it ends colder than 0.005 (Mach above 10 against its
    sqrt(T)); the IP1 control, whose collisions keep theirs, ends warmer than 0.1 and rolls
    up, the IP2 layer's wave ending at less than half of the control's.  Fails for an IP2
    law whose dashpots did not dissipate (it would stay warm and roll up like IP1)."""
    command, env = lammps_command()
    ip2 = STUDY.layer_run("ip2", 1.0, 0.01, 0.1, 1.5, command, env)
    ip1 = STUDY.layer_run("ip1", 1.0, 0.01, 0.0, 0.0, command, env)
    assert ip2["T_end"] < 0.005 and ip2["Ma"] > 10, ip2
    assert ip1["T_end"] > 0.1, ip1
    assert ip2["wave"] < 0.5 * ip1["wave"], (ip2, ip1)


def test_the_ip2_sweep_ends_hypersonic():
    """(A test of the analysis of the committed CSV.)  The committed IP2 sweep: every IP2 layer ends colder than 0.005 (Mach above 10 against
    its sqrt(T)), while the IP1 controls end warmer than 0.1; IP2 passes the roll-up
    criterion at no more than one point in eight."""
    rows = STUDY.read(STUDY.IP2_CSV)
    verdicts, control = STUDY.ip2_verdict(rows)
    assert all(r["T_end"] < 0.005 and r["Ma"] > 10 for r, _ in verdicts)
    assert all(r["T_end"] > 0.1 for r in control.values())
    assert sum(rolls for _, rolls in verdicts) <= len(verdicts) / 8


@measurement
def test_a_sheared_gas_mixes_far_more_than_a_fluid_or_grains(tmp_path):
    """The mixing-layer study's established fact on fresh short runs (80 x 40, 40 time units):
    the dilute IP1 gas spreads the marker over most of the box (over 0.7 of an even spread;
    the study, 160 x 80 for 160: 0.94), while the IP4 fluid and the stiff grains mix less than
    half as far as the gas (the study: 0.34 and 0.28 +- 0.30).  Fails when the gas is not
    dilute: the same IP1 at density 1 (-var density 1.0) spreads it to 12.0 of 20 (measured),
    under 0.7 of an even spread."""
    from meso_luciani.flow import marker_mixing
    from meso_luciani.readers import read_dump
    from meso_luciani.scenes.common import run_example
    from meso_luciani.studies import mixing_layer
    thickness = {}
    for state, (_, variables) in mixing_layer.STATES.items():
        run_example("kelvin-helmholtz", tmp_path / state, *variables, "-var", "image", "no",
                    "-var", "short", "1", "-var", "dump_count", "4")
        frames = read_dump(tmp_path / state / "kelvin-helmholtz.dump")
        last = frames[max(frames)]
        thickness[state] = marker_mixing(last["type"], last["y"], 40.0)
    assert thickness["gas"] > 0.7 * 20.0, thickness
    assert max(thickness["fluid"], thickness["grains"]) < 0.5 * thickness["gas"], thickness
