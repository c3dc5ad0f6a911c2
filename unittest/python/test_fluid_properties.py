# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/fluid-properties (issue 18, first part): the Muller-Plathe analysis and the sound
speed on inputs of known answer, and IP2's pressure against the ideal gas's.  The viscosity
methods do not agree yet (examples/fluid-properties/README.md): no test asserts an agreement
that was not measured."""

import re

import numpy as np
import pytest

from conftest import ROOT, run_lmp_meso
from meso_luciani.fluid import isothermal_sound_speed, muller_plathe_viscosity

SCENE = ROOT / "examples" / "fluid-properties" / "in.fluid-properties"


def run(tmp_path, name, **variables):
    args = ["-var", "out", "."]
    for key, value in variables.items():
        args += ["-var", key, str(value)]
    result = run_lmp_meso(SCENE.read_text(), tmp_path / name, args=args)
    assert result.returncode == 0, result.stdout[-2000:]
    return result.stdout


def test_muller_plathe_analysis_on_a_profile_of_known_slope(tmp_path):
    Lx, Ly, eta, J = 10.0, 20.0, 0.7, 0.05
    t = np.arange(0, 100, 1.0)
    np.savetxt(tmp_path / "mp.flux", np.column_stack([t, t, 2 * Lx * J * t]))
    y = (np.arange(20) + 0.5) / 20
    vx = np.where(y < 0.5, -J / eta * Ly * (y - 0.25), J / eta * Ly * (y - 0.75))
    with open(tmp_path / "mp.profile", "w") as f:
        f.write("# header\n# header\n# header\n100 20 2000\n")
        for k, (yy, v) in enumerate(zip(y, vx), start=1):
            f.write(f"{k} {yy} 100 {v}\n")
    found, flux, rate, r2 = muller_plathe_viscosity(tmp_path / "mp.flux", tmp_path / "mp.profile",
                                                    Lx, Ly)
    assert found == pytest.approx(eta, rel=1e-9) and flux == pytest.approx(J, rel=1e-9)
    assert r2 == pytest.approx(1.0)
    c, slope = isothermal_sound_speed([0.8, 0.9, 1.0, 1.1, 1.2], [1.6, 1.8, 2.0, 2.2, 2.4])
    assert slope == pytest.approx(2.0) and c == pytest.approx(np.sqrt(2.0))


def test_ip2_pressure_is_the_ideal_gas_pressure(tmp_path):
    """No conservative force in IP2: P = rho T (the dashpots' virial averages to zero)."""
    out = run(tmp_path, "eos", law="ip2", method="eos", time=100, side=30)
    P, T = map(float, re.search(r"^eos P (\S+) T (\S+)", out, re.M).groups())
    assert P == pytest.approx(1.0 * T, rel=0.05)
