# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/fluid-properties (issue 18, first part): the analyses on inputs of known answer,
short runs against analytic values, and what the committed study measured."""

import math
import re

import numpy as np
import pytest

from conftest import ROOT, lammps_command, measurement, run_lmp_meso
from meso_luciani.fluid import (dashpot_viscosity, green_kubo_viscosity, isothermal_sound_speed,
                                muller_plathe_viscosity)

SCENE = ROOT / "examples" / "fluid-properties" / "in.fluid-properties"
from meso_luciani.studies import fluid_properties as STUDY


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


def test_green_kubo_of_an_exponential_autocorrelation(tmp_path):
    """C(t) = C0 exp(-t / tau) integrates to C0 tau: eta = A C0 tau / T once the plateau is
    reached (the window is 20 tau long)."""
    C0, tau, area, T, dt, every = 3e-6, 0.5, 1600.0, 0.1, 0.01, 2
    lags = np.arange(500)
    t = lags * every * dt
    with open(tmp_path / "gk.correlation", "w") as f:
        f.write("# c\n# c\n# c\n10000 500\n")
        for k, (lag, tt) in enumerate(zip(lags, t), start=1):
            value = C0 * math.exp(-tt / tau)
            f.write(f"{k} {lag * every} 100 {value} {2 * value}\n")
    eta, from_xy, from_diagonal = green_kubo_viscosity(tmp_path / "gk.correlation", area, T, dt)
    expected = area * C0 * tau / T
    assert from_xy == pytest.approx(expected, rel=2e-3)
    assert from_diagonal == pytest.approx(2 * expected, rel=2e-3)
    assert eta == pytest.approx(1.5 * expected, rel=2e-3)


def test_dashpot_share_of_an_ideal_gas(tmp_path):
    """g = 1: (pi / 8) rho^2 Z int_0^Dv r^3 dr = pi rho^2 Z Dv^4 / 32, also with a bin that
    straddles Dv."""
    rho, Z = 1.3, 0.3
    for cutoff, Dv in ((1.5, 1.5), (1.2, 0.8)):
        width = cutoff / 100
        r = (np.arange(100) + 0.5) * width
        with open(tmp_path / "shear.rdf", "w") as f:
            f.write("# r\n# r\n# r\n1000 100\n")
            for k, rr in enumerate(r, start=1):
                f.write(f"{k} {rr} 1.0 0.0\n")
        assert dashpot_viscosity(tmp_path / "shear.rdf", rho, Z, Dv) == \
            pytest.approx(math.pi * rho ** 2 * Z * Dv ** 4 / 32, rel=1e-3)


def test_ip2_pressure_is_the_ideal_gas_pressure(tmp_path):
    """No conservative force in IP2: P = rho T (the dashpots' virial averages to zero)."""
    out = run(tmp_path, "eos", law="ip2", method="eos", time=100, side=30, damp=0.1)
    P, T = map(float, re.search(r"^eos P (\S+) T (\S+)", out, re.M).groups())
    assert P == pytest.approx(1.0 * T, rel=0.05)
    assert T == pytest.approx(0.1, rel=0.1)  # a strong Langevin holds even IP2 at T


@measurement
def test_ip2_viscosity_is_its_dashpots_at_every_shear_rate():
    """IP2 in homogeneous shear: pi rho^2 Z Dv^4 / 32 (0.149), the affine dashpot stress of an
    ideal gas's pairs, at two shear rates: a Newtonian fluid of that viscosity."""
    command, env = lammps_command()
    expected = math.pi * 0.3 * 1.5 ** 4 / 32
    for rate in (0.03, 0.06):
        row = STUDY.measure("ip2", "shear", 4767, {"rate": rate}, command, env, duration=200)
        assert row["eta"] == pytest.approx(expected, rel=0.1), row


@measurement
def test_a_fresh_shear_run_gives_the_studys_viscosity_and_dashpot_share():
    """The study's key facts on fresh output, not its CSV: IP1 in homogeneous shear at
    T = 0.1 (400 time units, one seed) has the viscosity the committed study fitted at that
    temperature, within 10% (measured: 0.46 - 0.48 against 0.470); and IP4, whose dashpots
    reach only to Dv 0.8 inside its springs' 1.2, gets under 5% of its viscosity from them
    (measured: 0.3%).  Fails for a pair style whose force changed (the viscosity moves), or
    for a viscous piece acting beyond its Dv (the dashpots' share grows: Dv = 1.2 gives
    14%)."""
    command, env = lammps_command()
    committed = STUDY.summary(STUDY.read_csv())["ip1"]["eta_T"]
    ip1 = STUDY.measure("ip1", "shear", 4767, {"T": 0.1, "rate": STUDY.SHEAR_RATE}, command,
                        env, duration=400)
    assert ip1["T"] == pytest.approx(0.1, rel=0.05), ip1
    assert ip1["eta"] == pytest.approx(committed, rel=0.10), (ip1, committed)
    ip4 = STUDY.measure("ip4", "shear", 4767, {"T": 0.1, "rate": STUDY.SHEAR_RATE}, command,
                        env, duration=400)
    assert 0.0 < ip4["eta_dashpots"] < 0.05 * ip4["eta"], ip4


def test_the_study_shows_the_methods_agree():
    """(A test of the analysis of the committed CSV.)  The committed study: every Green-Kubo (IP1) and Muller-Plathe (IP1, IP4) viscosity
    within 15% of the homogeneous-shear viscosity at its own temperature; shear rate 0.01 to
    0.03 changes the Langevin-held viscosity by less than 15%; IP4's dashpots carry under 5%
    of its viscosity; IP2's viscosity is its g = 1 dashpots' within 10%."""
    summary = STUDY.summary(STUDY.read_csv())
    for law in ("ip1", "ip4"):
        assert "mp" in summary[law] and STUDY.agreement(summary[law]), summary[law]
        rates = [v[0] for v in summary[law]["rates"].values()]
        assert max(rates) / min(rates) < 1.15, rates
    assert "gk" in summary["ip1"]
    assert summary["ip4"]["dashpots"][0] < 0.05 * summary["ip4"]["eta_T"]
    assert summary["ip2"]["eta_T"] == pytest.approx(summary["ip2"]["eta_ideal"], rel=0.1)


def test_the_study_shows_why_not_nose_hoover():
    """Under fix nvt/sllod IP4's stress hardly changes with the shear rate (its 'viscosity'
    falls as 1/rate), while under the Langevin it does not."""
    rows = STUDY.read_csv()
    nvt = {r["rate"]: r["eta"] for r in STUDY.picked(rows, "ip4", "shear", thermostat="nvt")}
    assert nvt[0.01] / nvt[0.03] > 2.0, nvt
    langevin = STUDY.summary(rows)["ip4"]["rates"]
    assert langevin[0.01][0] / langevin[0.03][0] < 1.15


def test_sound_speed_of_the_dense_laws_is_their_springs():
    """IP1 and IP4 share their springs: the same c_T within 5%; IP2's is sqrt(T)."""
    summary = STUDY.summary(STUDY.read_csv())
    assert summary["ip1"]["c"] == pytest.approx(summary["ip4"]["c"], rel=0.05)
    assert summary["ip2"]["c"] == pytest.approx(math.sqrt(0.1), rel=0.1)


def test_thermal_temperature_of_a_moving_gas():
    """A uniform stream (1.5, -0.5) carrying thermal velocities at T 0.3: the stream is not
    heat, and the cells' means do not bias the estimate (16 particles a cell)."""
    from meso_luciani.flow import thermal_temperature
    rng = np.random.default_rng(3)
    n, Lx, Ly, T = 5000, 100.0, 50.0, 0.3
    x, y = rng.uniform(0, Lx, n), rng.uniform(0, Ly, n)
    vx, vy = 1.5 + rng.normal(0, math.sqrt(T), n), -0.5 + rng.normal(0, math.sqrt(T), n)
    assert thermal_temperature(x, y, vx, vy, Lx, Ly, cell=5.0) == pytest.approx(T, rel=0.04)


def test_the_flow_scenes_numbers():
    """The committed flow-numbers run: IP2's scenes end hypersonic (Mach above 10), and every
    flow scene as shipped runs above Ma 0.3 (they predate the measured sound speed); a scene
    inside the measured temperatures gets a finite Reynolds number."""
    from meso_luciani.studies import flow_numbers as flows
    rows, fluid_rows = flows.read_csv(), STUDY.read_csv()
    for row in rows:
        nu, c, re, ma, outside = flows.numbers(row, fluid_rows)
        assert ma > 0.3, row
        if row["family"] == "ip2":
            assert ma > 10, row
        assert outside or (math.isfinite(re) and re > 0), row

