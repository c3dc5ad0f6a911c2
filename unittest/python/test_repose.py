# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The angle of repose (examples/repose, issue 17): the fit, the rest criterion, and what the
study measured, on short seeded piles (150 grains in 2d, three seeds a point).

The paper says the material sets a pile's base angle, high K giving sand.  The study
(python/meso_luciani/studies/repose.py, doc/gallery.md) finds that the size dispersity sets it (monodisperse
discs stand on their crystal facets) and that K at a fixed damping ratio does not: these tests
assert both facts, so a change of the model that moved either would show."""

import math

import numpy as np
import pytest

from meso_luciani import repose
from meso_luciani.granular import repose_angle
from meso_luciani.uncertainty import confidence_interval, difference_interval

from conftest import measurement, open_lammps, version_independent

pytestmark = version_independent

SHORT = {"dim": 2, "grains": 150, "pour_time": 75}
SEEDS = (4767, 5113, 6271)


def lammps_with(args):
    return open_lammps(args=args)


def piles(**change):
    return [repose.run_pile(dict(SHORT, seed=s, **change), open_lammps=lammps_with)
            for s in SEEDS]


def test_the_fit_recovers_the_slope_of_a_drawn_heap():
    """Discs stacked on a triangle of known slope (both flanks, with a rounded apex and a
    spread toe): the fitted angle is that of the triangle."""
    rng = np.random.default_rng(3)
    slope = math.tan(math.radians(20.0))
    x = rng.uniform(-30, 30, 4000)
    surface = np.minimum(8.0, np.maximum(0.3, 10.0 - slope * np.abs(x)))
    y = rng.uniform(0, 1, 4000) * surface
    pts = np.column_stack([x, y, np.zeros_like(x)])
    result = repose_angle(pts, np.full(len(x), 0.02), dim=2)
    assert result["angle"] == pytest.approx(20.0, abs=1.0)
    assert min(result["points"]) >= 10
    # 3d: a cone of the same slope, radial profile
    r, phi = rng.uniform(0, 30, 20000), rng.uniform(0, 2 * math.pi, 20000)
    height = rng.uniform(0, 1, 20000) * np.maximum(0.3, 10.0 - slope * r)
    cone = np.column_stack([r * np.cos(phi), r * np.sin(phi), height])
    assert repose_angle(cone, np.full(len(r), 0.02), dim=3)["angle"] == pytest.approx(20.0, abs=1.0)


def test_piles_come_to_rest_by_the_stated_criterion():
    pile = repose.run_pile(dict(SHORT, seed=SEEDS[0]), open_lammps=lammps_with)
    assert pile["at_rest"]
    assert pile["ke_per_grain"] < repose.REST_ENERGY and pile["max_move"] < repose.REST_MOVE
    assert pile["grains"] == SHORT["grains"]
    assert pile["angle"] > 3.0


def test_a_settling_pile_is_not_called_at_rest():
    """Looked at once, right after the pour, the last grains still move: the criterion must
    say so rather than report an angle at rest."""
    pile = repose.run_pile(dict(SHORT, seed=SEEDS[0]), max_settle=repose.REST_STRETCH,
                           open_lammps=lammps_with)
    assert not pile["at_rest"]
    assert pile["ke_per_grain"] > repose.REST_ENERGY or pile["max_move"] > repose.REST_MOVE


def test_lammps_frictional_grains_stand_steeper_than_the_frictionless_model():
    """Side by side on the same pour: LAMMPS's gran/hooke/history with friction 0.5 (on a floor
    of frozen grains) against the meso base pile; both at rest."""
    gran = repose.run_pile(dict(SHORT, seed=SEEDS[0], style="gran"), open_lammps=lammps_with)
    meso = repose.run_pile(dict(SHORT, seed=SEEDS[0]), open_lammps=lammps_with)
    assert gran["at_rest"] and meso["at_rest"]
    assert gran["grains"] == meso["grains"] == SHORT["grains"]
    assert gran["angle"] > meso["angle"] + 5.0


def interval(results):
    assert all(r["at_rest"] for r in results)
    return confidence_interval([r["angle"] for r in results])


@measurement
def test_size_dispersity_sets_the_angle():
    """Measured: monodisperse discs crystallise and stand steeply; a wide size mix flattens the
    pile.  Every monodisperse pile stands steeper than every mixed one, and the means differ by
    several degrees (with three seeds the t interval of the steep, scattered crystals is wide;
    the study's five seeds resolve it)."""
    mono, mixed = piles(dispersity=0.0), piles(dispersity=0.3)
    interval(mono), interval(mixed)   # all at rest
    steep, flat = [p["angle"] for p in mono], [p["angle"] for p in mixed]
    assert min(steep) > max(flat) + 3.0
    assert np.mean(steep) > np.mean(flat) + 8.0


EQUIVALENCE_SEEDS = (4767, 5113, 6271, 7919, 8629, 9311, 1013, 2357)
MARGIN = 3.0    # degrees: a K that moved the angle by less is "does not set it"


@measurement
def test_K_at_a_fixed_damping_ratio_does_not_set_the_angle():
    """The paper's map has sand at high K and fluid at low K.  At a fixed damping ratio, a
    hundredfold K (300 against 30000) changes the angle of a pile at rest by less than 3
    degrees: an equivalence test, two one-sided Welch tests at 5% each over 8 seeds a K (the
    90% interval of the difference inside +-3 degrees).  Measured (29Aug2024): soft minus
    stiff -0.9 degrees, 90% interval -2.4 to +0.6, standard deviations 1.3 and 2.0 degrees a
    pile (0.83 for the difference): 2 degrees is not established by 8 seeds, 3 is.  Power
    with that spread: a true difference of 0 passes with a probability of about 0.94, one of
    0.9 (the measured one) about 0.78, one of 3 degrees 5% at most.  Fails for a model in
    which K sets the angle by 3 degrees or more (Z held at the stiff K's value for both, which
    overdamps the soft piles)."""
    soft = [repose.run_pile(dict(SHORT, seed=s, K=300), open_lammps=lammps_with)
            for s in EQUIVALENCE_SEEDS]
    stiff = [repose.run_pile(dict(SHORT, seed=s, K=30000), open_lammps=lammps_with)
             for s in EQUIVALENCE_SEEDS]
    assert all(r["at_rest"] for r in soft + stiff)
    # the two one-sided tests at 5% each: the 90% Welch interval inside (-MARGIN, MARGIN)
    difference, half = difference_interval([r["angle"] for r in soft],
                                           [r["angle"] for r in stiff], level=0.90)
    assert -MARGIN < difference - half and difference + half < MARGIN, (difference, half)
    assert min(r["angle"] for r in soft + stiff) > 3.0


@measurement
def test_in_3d_a_surrounding_fluid_sets_the_angle():
    """Measured in 3d: dry frictionless piles spread nearly flat, and fix viscous 2 holds them
    up steeply (the study: 0.5 +- 0.3 against 17.3 +- 1.4 degrees)."""
    short3d = {"dim": 3, "grains": 300, "pour_time": 75}
    dry, damped = ([repose.run_pile(dict(short3d, seed=s, ambient=a), open_lammps=lammps_with)
                    for s in SEEDS[:2]] for a in (0.0, 2.0))
    assert all(p["at_rest"] for p in dry + damped)
    assert max(p["angle"] for p in dry) < 3.0
    assert min(p["angle"] for p in damped) > 10.0
