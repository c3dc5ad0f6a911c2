# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Restart and data-file round trips, and 1 rank against 2 ranks."""

import numpy as np
import pytest

from conftest import box, data_file_round_trip, read_dump, restart_round_trip, run_lmp_meso

# Three types: 1 and 2 four-parameter (their 1-2 pair is mixed), 3 piecewise (set explicitly).
COEFFS = """
pair_style meso/visco-elastic
pair_coeff 1 1 40 1.0 2.0 1.3
pair_coeff 2 2 20 1.2 0.5 1.2
pair_coeff 3 3 elastic 10 1.0 0 1.5 elastic -10 2.0 1.5 2.0 viscous 0.5 0 1.5
pair_coeff 1 3 elastic 30 1.1 0 1.1 viscous 1.0 0 1.4
pair_coeff 2 3 25 1.1 1.0 1.1
"""


def placed_atoms(natoms, seed, size):
    """create_atoms lines with positions fixed here, so atom IDs do not depend on the rank count."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, size, (natoms, 3))
    return "\n".join(f"create_atoms {1 + k % 3} single {p[0]!r} {p[1]!r} {p[2]!r} units box"
                     for k, p in enumerate(x))


def box_script(natoms=240, seed=3, size=7.0, coincident=False, newton="on"):
    return box(3, 0.0, size, "p p p", newton) + f"""
{placed_atoms(natoms, seed, size)}
{"create_atoms 1 single 3.51 3.49 3.5 units box" if coincident else ""}
{"create_atoms 2 single 3.51 3.49 3.5 units box" if coincident else ""}
velocity all create 1.0 {seed} loop geom
{COEFFS}
neigh_modify delay 0 every 1 check yes
fix move all nve
timestep 0.002
"""


def test_restart_continues_the_same_trajectory(tmp_path):
    # No pair_style, pair_coeff or comm_modify after read_restart: all of it from the file.
    reference, continued, step = restart_round_trip(box_script(), tmp_path)
    assert step == 200
    np.testing.assert_allclose(continued, reference, atol=1e-9)


@pytest.mark.parametrize("pairflag", ["pair ij", "pair ii"])
def test_data_file_coefficients_read_back(tmp_path, pairflag):
    script = box_script()
    if pairflag == "pair ii":    # "Pair Coeffs" hold I,I only: every I,J must come from mixing
        script = script.replace("pair_coeff 1 3 elastic 30 1.1 0 1.1 viscous 1.0 0 1.4", "")
        script = script.replace("pair_coeff 2 3 25 1.1 1.0 1.1", "")
        script = script.replace("pair_coeff 3 3 elastic", "pair_coeff 3 3 15 0.9 0.3 1.4 #")
    f_before, f_after, text = data_file_round_trip(script, tmp_path, pairflag)
    assert ("PairIJ Coeffs" in text) == (pairflag == "pair ij")
    assert np.abs(f_before).max() > 1.0
    np.testing.assert_allclose(f_after, f_before, atol=1e-12)


def dumped_run(tmp_path, nprocs, steps=300):
    script = box_script(natoms=450, size=9.0, coincident=True) + f"""
dump forces all custom {steps} dump.lammpstrj id x y z fx fy fz
dump_modify forces format float %.17g
run {steps}
"""
    result = run_lmp_meso(script, tmp_path / f"np{nprocs}", nprocs=nprocs)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    log = (tmp_path / f"np{nprocs}" / "log.lammps").read_text()
    assert f"on {nprocs} procs" in log or f"{nprocs} by" in log
    return read_dump(tmp_path / f"np{nprocs}" / "dump.lammpstrj")


def test_two_ranks_match_one_rank(tmp_path):
    one = dumped_run(tmp_path, 1)
    two = dumped_run(tmp_path, 2)
    # Step 0: identical configuration, forces equal to round-off (the sum order differs).
    np.testing.assert_allclose(two[0][:, 4:7], one[0][:, 4:7], atol=1e-10)
    assert np.abs(one[0][:, 4:7]).max() > 1.0
    # A few hundred steps later the trajectories still agree within round-off growth.
    np.testing.assert_allclose(two[300][:, 1:4], one[300][:, 1:4], atol=1e-7)
    assert np.isfinite(one[300]).all()


@pytest.mark.parametrize("nprocs", [1, 2])
def test_newton_off_matches_newton_on_with_ghost_atoms(tmp_path, nprocs):
    """Periodic box: pairs across the boundary go through ghost atoms, where newton matters."""
    forces = {}
    for newton in ("on", "off"):
        script = box_script(natoms=300, size=7.0, newton=newton)
        script += """
dump forces all custom 1 dump.lammpstrj id fx fy fz
dump_modify forces format float %.17g
run 0
"""
        result = run_lmp_meso(script, tmp_path / newton, nprocs=nprocs)
        assert result.returncode == 0, result.stdout[-2000:]
        forces[newton] = read_dump(tmp_path / newton / "dump.lammpstrj")[0]
    np.testing.assert_allclose(forces["off"], forces["on"], atol=1e-11)
    assert np.abs(forces["on"][:, 1:]).max() > 1.0
