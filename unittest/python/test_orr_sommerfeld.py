# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""meso_luciani.stability, the Orr-Sommerfeld solver of the Kelvin-Helmholtz study, against
the tanh layer's known results."""

import math

import pytest

from meso_luciani.stability import fastest_mode, growth_rate
from conftest import version_independent

pytestmark = version_independent


def test_inviscid_fastest_mode_is_michalke_s():
    """Michalke (1964): the largest growth rate 0.1897 U / delta at k delta 0.4446."""
    k, rate = fastest_mode(points=160)
    assert rate == pytest.approx(0.1897, abs=5e-4)
    assert k == pytest.approx(0.4446, abs=5e-3)


def test_waves_shorter_than_the_neutral_one_do_not_grow():
    """k delta = 1 is the tanh layer's neutral mode (phi = sech y, exactly): beyond it
    nothing grows, below it the waves do."""
    assert growth_rate(0.6, points=160) > 0.1
    assert abs(growth_rate(1.2, points=160)) < 2e-3
    assert growth_rate(1.2, 50.0, points=160) < 0.0  # viscous: it decays


def test_viscosity_slows_every_mode_and_the_limit_is_inviscid():
    rates = [fastest_mode(re)[1] for re in (5, 20, 100, 1000)]
    assert all(a < b for a, b in zip(rates, rates[1:]))
    assert rates[-1] == pytest.approx(0.1897, abs=0.01) and rates[0] < 0.1
    assert growth_rate(0.4446, math.inf) > growth_rate(0.4446, 1000.0)
