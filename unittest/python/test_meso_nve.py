# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""fix meso/nve: lambda = 0 is fix nve, lambda = 1/2 makes dashpots second order, and its
half-step velocities travel with migrating atoms."""

import numpy as np
import pytest

from conftest import gathered, open_lammps, read_dump, run_failing, run_lmp_meso

K, MU, ZETA, A = 2000.0, 0.5, 0.3, 0.2
Z = ZETA * 2 * np.sqrt(K * MU)


def linked_pair_error(integrator, dt, T=0.3):
    steps = int(round(T / dt))
    dt = T / steps
    lmp = open_lammps()
    lmp.commands_string(f"""
        units lj
        atom_style atomic
        atom_modify map array
        boundary f f f
        comm_modify vel yes
        region box block -50 50 -5 5 -5 5
        create_box 1 box
        create_atoms 1 single -0.6 0 0 units box
        create_atoms 1 single 0.6 0 0 units box
        mass 1 1.0
        pair_style meso/visco-elastic dtcheck no
        pair_coeff 1 1 elastic {K} 1.0 0 3 viscous {Z} 0 3
        fix move all {integrator}
        timestep {dt}
        run {steps}
        """)
    x = gathered(lmp, "x")
    lmp.close()
    w = np.sqrt(K / MU)
    wd = w * np.sqrt(1 - ZETA ** 2)
    exact = A * np.exp(-ZETA * w * T) * (np.cos(wd * T) + ZETA / np.sqrt(1 - ZETA ** 2) * np.sin(wd * T))
    return abs(x[1, 0] - x[0, 0] - 1.0 - exact) / A


def test_dashpot_is_second_order_with_meso_nve_and_first_order_with_nve():
    dt = 0.0279 / 16
    nve = [linked_pair_error("nve", dt / 2 ** k) for k in range(3)]
    meso = [linked_pair_error("meso/nve", dt / 2 ** k) for k in range(3)]
    nve_order = np.log2(nve[1] / nve[2])
    meso_order = np.log2(meso[1] / meso[2])
    assert 0.7 < nve_order < 1.3, nve
    assert 1.7 < meso_order < 2.3, meso
    assert meso[2] < 0.1 * nve[2]


def cluster_trajectory(tmp_path, integrator, nprocs, run_style="verlet"):
    script = f"""
units lj
atom_style atomic
atom_modify map array
boundary p p p
comm_modify vel yes
lattice sc 0.5
region box block 0 6 0 6 0 6
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 3.0 9 loop geom
pair_style meso/visco-elastic dtcheck no
pair_coeff 1 1 200 1.3 5 1.5
neigh_modify delay 0 every 1 check yes
fix move all {integrator}
run_style {run_style}
timestep 0.002
dump out all custom 500 dump.lammpstrj id x y z vx vy vz
dump_modify out format float %.17g
run 500
"""
    name = (integrator + " " + run_style).replace("/", "_").replace(" ", "_") + f"_np{nprocs}"
    result = run_lmp_meso(script, tmp_path / name, nprocs=nprocs)
    assert result.returncode == 0, result.stdout[-2000:]
    return read_dump(tmp_path / name / "dump.lammpstrj")[500]


def test_lambda_zero_is_fix_nve(tmp_path):
    np.testing.assert_allclose(cluster_trajectory(tmp_path, "meso/nve lambda 0", 1),
                               cluster_trajectory(tmp_path, "nve", 1), atol=1e-12)


def test_two_ranks_match_one_rank_across_migrations(tmp_path):
    one = cluster_trajectory(tmp_path, "meso/nve", 1)
    two = cluster_trajectory(tmp_path, "meso/nve", 2)
    np.testing.assert_allclose(two, one, atol=1e-8)
    # and it differs from fix nve, so the prediction is really in use
    assert np.abs(one - cluster_trajectory(tmp_path, "nve", 1)).max() > 1e-6


ONE_ATOM = """
units lj
atom_style atomic
region box block 0 4 0 4 0 4
create_box 1 box
create_atoms 1 single 1 1 1
mass 1 1.0
"""


@pytest.mark.parametrize("args,expected", [
    ("lambda 1.5", "lambda must be in [0, 1]"),
    ("lambda x", "'lambda' needs a number, got 'x'"),
    ("tau 1", "unknown keyword 'tau'"),
])
def test_bad_input(tmp_path, args, expected):
    script = ONE_ATOM + f"""
fix move all meso/nve {args}
run 1
"""
    stopped, out = run_failing(script, tmp_path)
    errors = [line for line in out.splitlines() if line.startswith("ERROR")]
    assert stopped and errors and expected in errors[0], out[-1000:]


def test_respa_gives_the_verlet_trajectory(tmp_path):
    """With every force at the outermost rRESPA level, rRESPA is velocity Verlet whatever the
    inner loop, so fix meso/nve must predict the dashpots' velocity there exactly as it does
    under Verlet (and differ from fix nve, whose dashpots see the half-step velocity)."""
    verlet = cluster_trajectory(tmp_path, "meso/nve", 1)
    respa = cluster_trajectory(tmp_path, "meso/nve", 1, run_style="respa 2 3 pair 2")
    np.testing.assert_allclose(respa, verlet, atol=1e-9)
    nve_respa = cluster_trajectory(tmp_path, "nve", 1, run_style="respa 2 3 pair 2")
    assert np.abs(respa - nve_respa).max() > 1e-6
