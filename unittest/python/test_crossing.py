# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""`crossing resolved` (pair style, ground fix, bond break): each piece averaged over the
distances a pair sweeps in a step, so that a threshold crossed inside a step no longer rounds
its switching time to a whole step.

Measured against closed forms, over four phases of the crossing within a step (the start gap
shifted by quarters of a step): the restitution of a linear spring-dashpot contact,
exp(-zeta pi / sqrt(1 - zeta^2)), for a pair and for a grain on the ground; the speed after a
breaking bond, from energy conservation; and the energy drift of a gas whose force jumps at a
threshold.  `crossing resolved` must converge at second order (the error falls by at least 3
per halving of dt), `crossing off` does not, and both tend to the same law as dt -> 0.
"""

import numpy as np
import pytest

from conftest import box, gathered, open_lammps, run_lmp_meso, thermo_blocks
from meso_luciani.timestep import critical_timestep

PHASES = (0.0, 0.25, 0.5, 0.75)
DIVISORS = (4, 8, 16, 32)
ZETA = 0.3


def restitution_theory(zeta):
    return np.exp(-zeta * np.pi / np.sqrt(1.0 - zeta ** 2))


def preamble(boundary="f f f", atom_style="atomic", region="-5 5 -5 5 -5 5", box_extra=""):
    return box(boundary=boundary, atom_style=atom_style, region=region, box_extra=box_extra)


def run_lines(text):
    lmp = open_lammps()
    lmp.commands_string(text)
    v = gathered(lmp, "v")
    lmp.close()
    return v


def pair_collision(dt, phase, crossing, integrator="meso/nve"):
    """Two unit masses meet head on at relative speed 1 (IP3, K 2000, zeta 0.3, De = Dv = 1);
    returns the restitution coefficient.  crossing None: no keyword at all."""
    K, mu = 2000.0, 0.5
    Z = ZETA * 2.0 * np.sqrt(K * mu)
    v = run_lines(preamble() + f"""create_atoms 1 single 0 0 0 units box
create_atoms 1 single {1.05 + phase * dt} 0 0 units box
pair_style meso/visco-elastic{f" crossing {crossing}" if crossing else ""}
pair_coeff 1 1 {K} 1.0 {Z} 1.0
neigh_modify delay 0 every 1 check yes
group a id 1
group b id 2
velocity a set 0.5 0 0
velocity b set -0.5 0 0
fix move all {integrator}
timestep {dt}
run {int(np.ceil(0.25 / dt))}
""")
    return v[1, 0] - v[0, 0]


def ground_collision(dt, phase, crossing):
    """A unit mass falls at speed 1 straight onto one ground point (IP3 ground law, K 2000,
    zeta 0.3, the ground's mass infinite); returns the restitution coefficient."""
    K, m = 2000.0, 1.0
    Z = ZETA * 2.0 * np.sqrt(K * m)
    v = run_lines(preamble("p p f", region="-5 5 -5 5 -1 5") + f"""create_atoms 1 single 0 0 {1.05 + phase * dt} units box
pair_style zero 1.0
pair_coeff * *
fix floor all meso/ground z 0 10 {K} 1.0 {Z} 1.0 crossing {crossing}
velocity all set 0 0 -1
fix move all meso/nve
timestep {dt}
run {int(np.ceil(0.3 / dt))}
""")
    return v[0, 2]


def worst_errors(collide, dt_c, crossing):
    theory = restitution_theory(ZETA)
    return np.array([max(abs(collide(dt_c / n, phase, crossing) / theory - 1.0)
                         for phase in PHASES) for n in DIVISORS])


def assert_second_order(errors, what):
    ratios = errors[:-1] / errors[1:]
    assert np.all(ratios >= 3.0), f"{what}: error ratios per halving {ratios} (errors {errors})"


@pytest.mark.parametrize("collide,mu", [(pair_collision, 0.5), (ground_collision, 1.0)],
                         ids=["pair", "ground"])
def test_resolved_crossings_converge_at_second_order(collide, mu):
    """fix meso/nve (second-order dashpots) with crossing resolved: the worst error over the
    phases falls by about 4 per halving from dt_c/4 to dt_c/32; with crossing off it falls by
    about 2 at best and depends on the phase, so at dt_c/32 it is several times larger."""
    K = 2000.0
    dt_c = critical_timestep(K, ZETA * 2.0 * np.sqrt(K * mu), mu)
    resolved = worst_errors(collide, dt_c, "resolved")
    off = worst_errors(collide, dt_c, "off")
    assert_second_order(resolved, "crossing resolved")
    assert not np.all(off[:-1] / off[1:] >= 3.0), f"crossing off converged at second order: {off}"
    assert resolved[-1] < 0.2 * off[-1], (resolved, off)


def test_both_settings_tend_to_the_same_law():
    """The continuum limit is the same law.  At dt_c/256 and dt_c/1024, over three phases,
    the resolved restitution is within 1e-4 of the closed form, and the error of crossing off
    shrinks towards it (0.3% at most at dt_c/256, 0.05% at dt_c/1024)."""
    K, mu = 2000.0, 0.5
    dt_c = critical_timestep(K, ZETA * 2.0 * np.sqrt(K * mu), mu)
    theory = restitution_theory(ZETA)
    for divisor, off_bound in ((256, 3e-3), (1024, 5e-4)):
        for phase in (0.0, 0.3, 0.6):
            resolved = pair_collision(dt_c / divisor, phase, "resolved") / theory - 1.0
            off = pair_collision(dt_c / divisor, phase, "off") / theory - 1.0
            assert abs(resolved) < 1e-4, (divisor, phase, resolved)
            assert abs(off) < off_bound, (divisor, phase, off)


def breaking_bond(dt, phase, crossing):
    """Two unit masses bonded (K 2000, D0 1, no dashpot, break 1.1) fly apart at relative
    speed 8 from a length D0 + phase x 8 dt; returns the relative speed after the break over
    its value from energy conservation."""
    K, mu, v0 = 2000.0, 0.5, 8.0
    d = phase * v0 * dt
    v = run_lines(preamble(atom_style="bond", box_extra=" bond/types 1 extra/bond/per/atom 1") +
                  f"""create_atoms 1 single 0 0 0 units box
create_atoms 1 single {1.0 + d} 0 0 units box
pair_style zero 2.0
pair_coeff * *
bond_style meso/visco-elastic crossing {crossing}
bond_coeff 1 {K} 1.0 0 break 1.1
create_bonds single/bond 1 1 2
group a id 1
group b id 2
velocity a set {-v0 / 2} 0 0
velocity b set {v0 / 2} 0 0
fix move all nve
timestep {dt}
run {int(np.ceil(0.2 / dt))}
""")
    exact = np.sqrt(v0 ** 2 + K * d * d / mu - K * 0.1 ** 2 / mu)
    return (v[1, 0] - v[0, 0]) / exact


def test_a_bond_that_breaks_inside_a_step_converges_at_second_order():
    dt_c = critical_timestep(2000.0, 0.0, 0.5)
    errors = {crossing: np.array([max(abs(breaking_bond(dt_c / n, phase, crossing) - 1.0)
                                      for phase in PHASES) for n in (8, 16, 32, 64)])
              for crossing in ("off", "resolved")}
    # the breaking step's sweep is second order; allow the phase-to-phase wobble of one
    # halving, but the error must fall by 16 over two halvings
    resolved = errors["resolved"]
    assert np.all(resolved[:-2] / resolved[2:] >= 10.0), resolved
    assert resolved[-1] < 0.2 * errors["off"][-1], errors


def gas_energy_drift(tmp_path, divisor, crossing, nprocs=1):
    """64 atoms of a gas whose force jumps from 50 to 0 at D = 1; the largest relative change
    of the total energy over 40 x divisor steps."""
    dt = critical_timestep(100.0, 0.0, 0.5) / divisor
    script = preamble("p p p", region="0 8 0 8 0 8") + f"""lattice sc 0.125
create_atoms 1 box
velocity all create 1.0 11 loop geom
pair_style meso/visco-elastic crossing {crossing}
pair_coeff 1 1 elastic 100 0.5 0 1.0
neigh_modify delay 0 every 1 check yes
fix move all nve
timestep {dt}
thermo_style custom step etotal
thermo_modify norm no
thermo {divisor}
run {40 * divisor}
"""
    work = tmp_path / f"{crossing}-{divisor}-{nprocs}"
    result = run_lmp_meso(script, work, nprocs=nprocs)
    log = (work / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    e = thermo_blocks(log)[-1]["TotEng"]
    return np.abs(e - e[0]).max() / e[0], e


def test_a_force_jump_costs_energy_at_second_order_when_resolved(tmp_path):
    """The energy error of each crossing of a force jump is first order with crossing off and
    second order resolved."""
    drifts = {c: np.array([gas_energy_drift(tmp_path, d, c)[0] for d in (20, 40, 80)])
              for c in ("off", "resolved")}
    # a chaotic gas: one halving may wobble, two must give at least 10 (16 at second order,
    # 4 at first)
    assert drifts["resolved"][0] / drifts["resolved"][2] >= 10.0, drifts
    assert drifts["off"][0] / drifts["off"][2] < 10.0, drifts
    assert np.all(drifts["resolved"] < drifts["off"]), drifts


def test_resolved_runs_the_same_on_1_and_2_ranks(tmp_path):
    _, one = gas_energy_drift(tmp_path, 20, "resolved", nprocs=1)
    _, two = gas_energy_drift(tmp_path, 20, "resolved", nprocs=2)
    np.testing.assert_allclose(two, one, rtol=1e-9)


def test_crossing_off_is_the_default_bit_for_bit():
    """`crossing off` compiles the same kernels as no keyword at all."""
    K, mu = 2000.0, 0.5
    dt = critical_timestep(K, ZETA * 2.0 * np.sqrt(K * mu), mu) / 8
    assert pair_collision(dt, 0.3, "off") == pair_collision(dt, 0.3, None)


def test_an_atom_faster_than_the_margin_is_warned_about(tmp_path):
    script = preamble("p p p", region="0 10 0 10 0 10") + """create_atoms 1 single 2 5 5 units box
create_atoms 1 single 8 5 5 units box
pair_style meso/visco-elastic crossing resolved
pair_coeff 1 1 2000 1.0 10 1.0
neighbor 0.3 bin
velocity all set 100 0 0
fix move all nve
timestep 0.002
run 5
"""
    result = run_lmp_meso(script, tmp_path)
    log = (tmp_path / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    # 100 x 0.002 = 0.2 per step, more than half the skin (0.15)
    assert "crossing resolved: an atom moves 0.2 in one step, more than the 0.15" in log


def test_restart_files_keep_crossing_resolved(tmp_path):
    """The pair style stores its settings in restart files: after read_restart the margin
    warning (which only crossing resolved gives) still comes, and dtcheck no still holds."""
    fast = preamble("p p p", "bond", "0 10 0 10 0 10", " bond/types 1 extra/bond/per/atom 1") + """create_atoms 1 single 2 5 5 units box
create_atoms 1 single 8 5 5 units box
pair_style meso/visco-elastic crossing resolved dtcheck no
pair_coeff 1 1 2000 1.0 10 1.0
bond_style meso/visco-elastic crossing resolved
bond_coeff 1 100 6.0 0 break 7.0
create_bonds single/bond 1 1 2
velocity all set 100 0 0
fix move all nve
timestep 0.002
run 1
write_restart meso.restart
"""
    first = run_lmp_meso(fast, tmp_path)
    assert first.returncode == 0, (tmp_path / "log.lammps").read_text()[-2000:]
    again = run_lmp_meso("read_restart meso.restart\ncomm_modify vel yes\nfix move all nve\n"
                         "run 2\n", tmp_path)
    log = (tmp_path / "log.lammps").read_text()
    assert again.returncode == 0, log[-2000:]
    assert "crossing resolved: an atom moves" in log
    # and the pair style's dtcheck setting with it: no advice after the restart either
    assert "pair_style meso/visco-elastic: critical velocity-Verlet" not in log


if __name__ == "__main__":
    # The tables the doc pages quote: PYTHONPATH=python:unittest/python /usr/bin/python3
    # unittest/python/test_crossing.py   (about a minute)
    K = 2000.0
    for name, collide, mu, divisors in (("pair collision", pair_collision, 0.5, DIVISORS),
                                        ("ground collision", ground_collision, 1.0, DIVISORS)):
        dt_c = critical_timestep(K, ZETA * 2.0 * np.sqrt(K * mu), mu)
        for crossing in ("off", "resolved"):
            errors = worst_errors(collide, dt_c, crossing)
            print(f"{name:17s} fix meso/nve, crossing {crossing:8s}: " +
                  ", ".join(f"dt_c/{n} {e:.2e}" for n, e in zip(divisors, errors)))
    dt_c = critical_timestep(2000.0, 0.0, 0.5)
    for crossing in ("off", "resolved"):
        errors = [max(abs(breaking_bond(dt_c / n, phase, crossing) - 1.0) for phase in PHASES)
                  for n in (4, 8, 16, 32, 64)]
        print(f"{'breaking bond':17s} fix nve, crossing {crossing:8s}: " +
              ", ".join(f"dt_c/{n} {e:.2e}" for n, e in zip((4, 8, 16, 32, 64), errors)))
