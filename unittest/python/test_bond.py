# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""bond_style meso/visco-elastic: forces and energy against the formula and finite
differences, single(), breaking, plastic creep, restart and data files, 1 against 2 ranks,
fix adapt, special_bonds, and bad input.

The reference law is written again here from the issue's text:
F = K (D - D0) + Z Ddot along the bond (the force on i is -F n, n = (x_i - x_j)/D),
U = K (D - D0)^2 / 2; it breaks for good once D > Dbreak; its rest length creeps as
dD0/dt = rate (D - D0) while |D - D0| > Dyield.
"""

import math

import numpy as np
import pytest

from conftest import (compute_vector, gathered, open_lammps, read_dump, run_failing, run_lmp_meso,
                      thermo_blocks)


def bonded_box(ntypes=1, bond_types=1, size=10.0, boundary="f f f", newton="on",
               special="lj 0 1 1", dimension=3):
    lo, hi = -size / 2, size / 2
    zlo, zhi = (lo, hi) if dimension == 3 else (-0.5, 0.5)
    return f"""
units lj
atom_style bond
atom_modify map array
dimension {dimension}
boundary {boundary}
newton {newton}
comm_modify vel yes
region box block {lo} {hi} {lo} {hi} {zlo} {zhi}
create_box {ntypes} box bond/types {bond_types} extra/bond/per/atom 12 extra/special/per/atom 40
mass * 1.0
special_bonds {special}
"""


NO_PAIR = "pair_style zero 3.0\npair_coeff * *"
CONTACTS = "pair_style meso/visco-elastic\npair_coeff * * 50 1.2 0 0"     # repulsion within 1.2


def bonded_pair(D, coeff, pair=NO_PAIR, **box_options):
    """Two atoms D apart along x (IDs 1 at the origin and 2), joined by one bond of type 1 with
    `coeff` (what follows 'bond_coeff 1'), with the `pair` style lines."""
    return bonded_box(**box_options) + f"""
create_atoms 1 single 0 0 0 units box
create_atoms 1 single {D} 0 0 units box
{pair}
bond_style meso/visco-elastic
bond_coeff 1 {coeff}
create_bonds single/bond 1 1 2
"""


def reference_forces(x, v, bonds, K, D0, Z):
    """Forces on every atom from the bonds (list of (i, j) indices) and the total energy."""
    f = np.zeros_like(x)
    energy = 0.0
    for i, j in bonds:
        d = x[i] - x[j]
        D = np.linalg.norm(d)
        n = d / D
        Ddot = np.dot(v[i] - v[j], n)
        F = K * (D - D0) + Z * Ddot
        f[i] -= F * n
        f[j] += F * n
        energy += 0.5 * K * (D - D0) ** 2
    return f, energy


TRIANGLE = [(0, 1), (1, 2), (0, 2), (2, 3)]
TRIANGLE_X = np.array([[0, 0, 0], [1.3, 0.1, 0], [0.4, 0.9, 0.2], [0.9, 1.8, -0.5]])


def triangle_lammps(x, v, K=30.0, D0=1.1, Z=0.7, extra=""):
    lmp = open_lammps()
    lmp.commands_string(bonded_box())
    for p in x:
        lmp.command(f"create_atoms 1 single {p[0]!r} {p[1]!r} {p[2]!r} units box")
    lmp.commands_string(f"""
pair_style zero 3.0
pair_coeff * *
bond_style meso/visco-elastic
bond_coeff 1 {K} {D0} {Z} {extra}
""")
    for i, j in TRIANGLE:
        lmp.command(f"create_bonds single/bond 1 {i + 1} {j + 1}")
    for k, u in enumerate(v):
        lmp.command(f"set atom {k + 1} vx {u[0]!r} vy {u[1]!r} vz {u[2]!r}")
    lmp.command("thermo_style custom step ebond")
    lmp.command("thermo_modify norm no")
    lmp.command("run 0")
    return lmp


def test_forces_and_energy_match_the_formula():
    rng = np.random.default_rng(4)
    x = TRIANGLE_X + rng.normal(0, 0.05, (4, 3))
    v = rng.normal(0, 0.5, (4, 3))
    lmp = triangle_lammps(x, v, extra="")
    lmp.commands_string("compute bond_virial all pressure NULL bond\n"
                        "thermo_style custom step ebond c_bond_virial[*]\n"
                        "thermo_modify norm no\nrun 0")
    f_ref, e_ref = reference_forces(x, v, TRIANGLE, 30.0, 1.1, 0.7)
    np.testing.assert_allclose(gathered(lmp, "f"), f_ref, rtol=1e-12, atol=1e-12)
    assert lmp.get_thermo("ebond") == pytest.approx(e_ref, rel=1e-12)
    assert np.abs(f_ref).max() > 1.0
    # the virial, sum over bonds of (x_i - x_j) (x) F_i, over the box volume (10^3)
    w = np.zeros((3, 3))
    for i, j in TRIANGLE:
        d = x[i] - x[j]
        D = np.linalg.norm(d)
        F = 30.0 * (D - 1.1) + 0.7 * np.dot(v[i] - v[j], d / D)
        w += np.outer(d, -F * d / D)
    tensor = compute_vector(lmp, "bond_virial", 6)
    expected = np.array([w[0, 0], w[1, 1], w[2, 2], w[0, 1], w[0, 2], w[1, 2]]) / 1000.0
    np.testing.assert_allclose(tensor, expected, rtol=1e-10, atol=1e-14)
    lmp.close()


def test_conservative_force_is_minus_the_energy_gradient():
    rng = np.random.default_rng(5)
    x = TRIANGLE_X + rng.normal(0, 0.05, (4, 3))
    v = np.zeros((4, 3))
    lmp = triangle_lammps(x, v, Z=0.0)
    force = gathered(lmp, "f")
    h = 1e-6
    for atom in range(4):
        for axis in range(3):
            energies = []
            for sign in (1, -1):
                moved = x.copy()
                moved[atom, axis] += sign * h
                for k, p in enumerate(moved):
                    lmp.command(f"set atom {k + 1} x {p[0]!r} y {p[1]!r} z {p[2]!r}")
                lmp.command("run 0")
                energies.append(lmp.get_thermo("ebond"))
            fd = -(energies[0] - energies[1]) / (2 * h)
            assert force[atom, axis] == pytest.approx(fd, rel=1e-6, abs=1e-6)
    lmp.close()


def test_single_gives_the_conservative_force_and_energy():
    x = np.array([[0, 0, 0], [1.45, 0, 0], [0.4, 0.9, 0.0], [0.9, 1.8, 0.0]])
    v = np.array([[0.3, 0, 0], [-0.2, 0, 0], [0, 0, 0], [0, 0, 0]])
    lmp = triangle_lammps(x, v)
    lmp.commands_string("compute b all bond/local dist engpot force\n"
                        "dump b all local 1 /dev/null c_b[1]\nrun 0")
    from lammps import LMP_STYLE_LOCAL, LMP_TYPE_ARRAY
    rows = lmp.extract_compute("b", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY)
    seen = 0
    for k in range(len(TRIANGLE)):
        D, energy, force = rows[k][0], rows[k][1], rows[k][2]
        assert energy == pytest.approx(0.5 * 30.0 * (D - 1.1) ** 2, rel=1e-12)
        # compute bond/local's force: the conservative part, positive when repulsive
        assert force == pytest.approx(-30.0 * (D - 1.1), rel=1e-12)
        seen += 1
    assert seen == 4
    lmp.close()


def test_a_bond_breaks_when_it_passes_Dbreak_and_never_heals(tmp_path):
    lmp = open_lammps(log=tmp_path / "log.lammps")
    lmp.commands_string(bonded_pair(1.0, "10.0 1.0 0.5 break 1.2345") + """
group one id 1
group two id 2
fix hold one move linear 0 0 0
fix pull two move linear 0.1 0 0
variable D equal x[2]-x[1]
variable f1 equal fx[1]
thermo_style custom step v_D ebond bonds f_MESO_BOND_STATE v_f1
thermo_modify norm no format float %.15g
thermo 1
timestep 0.01
run 400
unfix pull
fix back two move linear -0.1 0 0
run 400
""")
    lmp.close()
    out, back = thermo_blocks((tmp_path / "log.lammps").read_text())
    D, broken, bonds, f1 = out["v_D"], out["f_MESO_BOND_STATE"], out["Bonds"], out["v_f1"]
    intact = D <= 1.2345
    assert intact.any() and (~intact).any()
    # intact up to the last step at or below Dbreak, broken from the first step beyond it
    assert np.all(broken[intact] == 0) and np.all(bonds[intact] == 1)
    assert np.all(broken[~intact] == 1) and np.all(bonds[~intact] == 0)
    np.testing.assert_allclose(f1[intact][1:], 10.0 * (D[intact][1:] - 1.0) + 0.5 * 0.1, rtol=1e-9)
    assert np.all(f1[~intact] == 0) and np.all(out["E_bond"][~intact] == 0)
    # pushed back to D = 1 the two atoms stay unbonded
    assert back["v_D"].min() < 1.01
    assert np.all(back["Bonds"] == 0) and np.all(back["f_MESO_BOND_STATE"] == 1)
    assert np.all(back["v_f1"] == 0) and np.all(back["E_bond"] == 0)


def test_plastic_rest_length_creeps_at_the_stated_rate(tmp_path):
    """Held at D = 1.5 from D0 = 1: the rest length follows D - (D - D0) exp(-rate t) until
    D - D0 <= Dyield, then stays; the energy K (D - D0)^2 / 2 shows it step by step."""
    K, D, D0, Dyield, rate, dt = 10.0, 1.5, 1.0, 0.1, 0.2, 0.01
    lmp = open_lammps(log=tmp_path / "log.lammps")
    lmp.commands_string(bonded_pair(D, f"{K} {D0} 0.0 plastic {Dyield} {rate}") + f"""
fix hold all move linear 0 0 0
thermo_style custom step ebond
thermo_modify norm no format float %.15g
thermo 1
timestep {dt}
run 1500
""")
    lmp.close()
    table = thermo_blocks((tmp_path / "log.lammps").read_text())[0]
    # the reference, applied step by step: the force at step n uses the rest length left by
    # n - 1 creeps (none in the setup at step 0)
    rest, expected = D0, []
    for step in table["Step"]:
        expected.append(0.5 * K * (D - rest) ** 2)
        if step >= 1 and abs(D - rest) > Dyield:
            rest = D - (D - rest) * math.exp(-rate * dt)
    np.testing.assert_allclose(table["E_bond"], expected, rtol=1e-9)
    # it crept (half-life ln 2 / rate = 3.5) and then stopped at the yield stretch
    stretch = np.sqrt(2 * table["E_bond"] / K)
    assert stretch[0] == pytest.approx(0.5)
    assert stretch[int(round(math.log(2) / rate / dt)) + 1] == pytest.approx(0.25, rel=0.01)
    assert stretch[-1] == pytest.approx(stretch[-200]) and Dyield - 0.002 < stretch[-1] <= Dyield


def test_below_yield_a_plastic_bond_is_elastic(tmp_path):
    lmp = open_lammps(log=tmp_path / "log.lammps")
    lmp.commands_string(bonded_pair(1.05, "10.0 1.0 0.0 plastic 0.1 0.2") + """
fix hold all move linear 0 0 0
thermo_style custom step ebond
thermo_modify norm no
thermo 50
run 500
""")
    lmp.close()
    energy = thermo_blocks((tmp_path / "log.lammps").read_text())[0]["E_bond"]
    np.testing.assert_allclose(energy, 0.5 * 10.0 * 0.05 ** 2, rtol=1e-12)


def lattice_solid(nx=8, ny=6, pull=0.0, newton="on", plastic=True, breakable=True):
    """A 2d triangular block bonded to its nearest neighbours, its two ends pulled apart at
    `pull` each (fix move) until it tears."""
    extra = ("break 1.25 " if breakable else "") + ("plastic 0.05 0.5" if plastic else "")
    return bonded_box(size=40.0, boundary="f f p", newton=newton, dimension=2) + f"""
lattice hex 1.1547
region block block {-nx / 2} {nx / 2} 0 {ny} -0.5 0.5
create_atoms 1 region block
reset_atom_ids sort yes        # IDs by position, the same on any number of ranks
pair_style meso/visco-elastic
pair_coeff * * 200 1.0 1.0 1.0
bond_style meso/visco-elastic
bond_coeff 1 300 1.0 2.0 {extra}
create_bonds many all all 1 0.9 1.1
# create_bonds needs the 1-2 weight 0; a breakable solid then wants its broken atoms to collide
special_bonds lj 1 1 1
region left block INF $(bound(all,xmin)+1.5) INF INF INF INF units box
region right block $(bound(all,xmax)-1.5) INF INF INF INF INF units box
group left region left
group right region right
group ends union left right
group inside subtract all ends
comm_modify vel yes cutoff 2.0
fix pull_left left move linear -{pull} 0 0
fix pull_right right move linear {pull} 0 0
fix move inside nve
fix flat all enforce2d
timestep 0.002
thermo_style custom step pe ebond bonds f_MESO_BOND_STATE
thermo_modify norm no format float %.15g
thermo 50
"""


def test_restart_continues_the_same_trajectory_with_broken_and_crept_bonds(tmp_path):
    script = lattice_solid(pull=2.0)
    lmp = open_lammps()
    lmp.commands_string(script + "thermo_modify norm no\nrun 300\n")
    broken_before = lmp.extract_fix("MESO_BOND_STATE", 0, 0)
    assert broken_before > 0
    lmp.command("run 0")       # the energy at the rest lengths the restart file will hold
    energy_before = lmp.get_thermo("ebond")
    lmp.command(f"write_restart {tmp_path}/state.restart")
    lmp.command("run 300")
    reference = gathered(lmp, "x")
    broken = lmp.extract_fix("MESO_BOND_STATE", 0, 0)
    nbonds = lmp.extract_global("nbonds")
    lmp.close()

    lmp = open_lammps()
    lmp.command(f"read_restart {tmp_path}/state.restart")
    lmp.commands_string("fix pull_left left move linear -2.0 0 0\n"
                        "fix pull_right right move linear 2.0 0 0\n"
                        "fix move inside nve\nfix flat all enforce2d\nrun 0")
    assert lmp.extract_fix("MESO_BOND_STATE", 0, 0) == broken_before
    # the crept rest lengths came back: the bond energy is the same to round-off
    lmp.commands_string("thermo_style custom step ebond\nthermo_modify norm no\nrun 0")
    assert lmp.get_thermo("ebond") == pytest.approx(energy_before, rel=1e-11)
    lmp.command("run 300")
    # the same trajectory, up to the round-off of a new summation order, grown by 300 steps
    # of tearing
    np.testing.assert_allclose(gathered(lmp, "x"), reference, atol=1e-5)
    assert lmp.extract_fix("MESO_BOND_STATE", 0, 0) == broken
    assert lmp.extract_global("nbonds") == nbonds
    lmp.close()


def test_data_file_keeps_the_coefficients_and_only_the_intact_bonds(tmp_path):
    lmp = open_lammps()
    lmp.commands_string(lattice_solid(pull=2.0) + "run 300\n")
    total = lmp.extract_global("nbonds")
    broken = lmp.extract_fix("MESO_BOND_STATE", 0, 0)
    assert broken > 0
    lmp.command(f"write_data {tmp_path}/state.data")
    lmp.close()
    text = (tmp_path / "state.data").read_text()
    assert f"{total} bonds" in text
    assert "break 1.25 plastic 0.05 0.5" in text
    lmp = open_lammps()
    lmp.commands_string(f"""
units lj
atom_style bond
atom_modify map array
dimension 2
boundary f f p
comm_modify vel yes
special_bonds lj 1 1 1
pair_style meso/visco-elastic
bond_style meso/visco-elastic
read_data {tmp_path}/state.data
run 0
""")
    assert lmp.extract_global("nbonds") == total
    lmp.command(f"write_data {tmp_path}/again.data")
    lmp.close()
    coeffs = lambda t: t[t.index("Bond Coeffs"):t.index("Atoms")]
    assert coeffs((tmp_path / "again.data").read_text()) == coeffs(text)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_two_ranks_match_one_rank_with_bonds_across_them(tmp_path, newton):
    """Pulled apart until bonds break: the same trajectory and the same broken count on 1 and
    2 ranks (the block spans the rank boundary), with newton_bond on and off."""
    script = lattice_solid(nx=10, ny=6, pull=2.0, newton=newton) + """
dump d all custom 100 dump.lammpstrj id x y vx vy
dump_modify d sort id format float %.17g
run 300
"""
    runs = {}
    for nprocs in (1, 2):
        result = run_lmp_meso(script, tmp_path / f"np{nprocs}", nprocs=nprocs)
        log = (tmp_path / f"np{nprocs}" / "log.lammps").read_text()
        assert result.returncode == 0, log[-2000:]
        assert f"{nprocs} by 1 by 1 MPI processor grid" in log
        runs[nprocs] = (read_dump(tmp_path / f"np{nprocs}" / "dump.lammpstrj"),
                        thermo_blocks(log)[-1])
    (one, t1), (two, t2) = runs[1], runs[2]
    # the block straddles x = 0, where the two ranks meet
    assert (one[0][:, 1] < -1).sum() > 20 and (one[0][:, 1] > 1).sum() > 20
    assert t1["f_MESO_BOND_STATE"][-1] > 0
    np.testing.assert_array_equal(t1["f_MESO_BOND_STATE"], t2["f_MESO_BOND_STATE"])
    np.testing.assert_array_equal(t1["Bonds"], t2["Bonds"])
    np.testing.assert_allclose(two[300], one[300], atol=1e-8)


def test_fix_adapt_ramps_the_bond_stiffness(tmp_path):
    lmp = open_lammps(log=tmp_path / "log.lammps")
    lmp.commands_string(bonded_pair(1.2, "10.0 1.0 0.0") + """
fix hold all move linear 0 0 0
variable k equal 10+step
fix soften all adapt 1 bond meso/visco-elastic K 1 v_k
thermo_style custom step ebond
thermo_modify norm no format float %.15g
thermo 10
run 50
""")
    lmp.close()
    table = thermo_blocks((tmp_path / "log.lammps").read_text())[0]
    np.testing.assert_allclose(table["E_bond"], 0.5 * (10 + table["Step"]) * 0.2 ** 2, rtol=1e-12)


@pytest.mark.parametrize("factor", [0.0, 1.0])
def test_special_bonds_set_the_pair_force_between_bonded_atoms(factor):
    """Bonded at rest length 1.0 but closer than the pair's De = 1.2: the pair's repulsion
    between them is scaled by special_bonds lj (as for every LAMMPS bond)."""
    lmp = open_lammps()
    lmp.commands_string(bonded_pair(1.0, "10.0 1.0 0.0", pair=CONTACTS,
                                    special=f"lj {factor} 1 1") + """
run 0
""")
    assert gathered(lmp, "f")[0, 0] == pytest.approx(-factor * 50 * 0.2, abs=1e-12)
    lmp.close()


def test_broken_atoms_collide_again_after_the_next_run_rebuilds_the_special_list(tmp_path):
    """special_bonds lj 0: a broken bond's atoms ignore each other for the rest of the run
    (29Sep2021 updates no special list mid-run); the next run rebuilds it."""
    lmp = open_lammps()
    lmp.commands_string(bonded_pair(1.0, "10.0 1.0 0.0 break 1.1", pair=CONTACTS) + """
set atom 2 x 1.15
run 0
""")
    assert lmp.extract_fix("MESO_BOND_STATE", 0, 0) == 1
    assert gathered(lmp, "f")[0, 0] == 0.0          # broken, and still special: no force
    lmp.command("run 0")                              # the next run rebuilds the special list
    assert gathered(lmp, "f")[0, 0] == pytest.approx(-50 * (1.2 - 1.15), rel=1e-12)
    lmp.close()


BAD = [
    ("bond_coeff 1 10 1.0", "expected 'K D0 Z"),
    ("bond_coeff 1 -1 1.0 0", "K must be >= 0"),
    ("bond_coeff 1 10 -1.0 0", "rest length D0 must be >= 0"),
    ("bond_coeff 1 10 1.0 -0.5", "Z must be >= 0"),
    ("bond_coeff 1 10 1.0 0 break 0.9", "break needs Dbreak > D0"),
    ("bond_coeff 1 10 1.0 0 break", "missing value for break Dbreak"),
    ("bond_coeff 1 10 1.0 0 plastic 0.1 0", "plastic rate must be > 0"),
    ("bond_coeff 1 10 1.0 0 plastic 0.1", "missing value for plastic rate"),
    ("bond_coeff 1 10 1.0 0 elastic", "unknown keyword 'elastic'"),
    ("bond_coeff 1 10 one 0", "expected a finite decimal number for D0, got 'one'"),
    ("bond_coeff 3 10 1.0 0", "Numeric index 3 is out of bounds"),
]


@pytest.mark.parametrize("line,message", BAD)
def test_bad_bond_coeff_is_a_clear_error(tmp_path, line, message):
    stopped, out = run_failing(bonded_box() + f"""
create_atoms 1 single 0 0 0 units box
bond_style meso/visco-elastic
{line}
""", tmp_path)
    assert stopped and message in out, out[-1500:]
    if "Numeric index" not in message:
        assert "bond_coeff 1 for meso/visco-elastic" in out


def test_viscous_bond_without_ghost_velocities_is_a_clear_error(tmp_path):
    script = bonded_box().replace("comm_modify vel yes", "") + """
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1.0 0 0 units box
pair_style zero 3.0
pair_coeff * *
bond_style meso/visco-elastic
bond_coeff 1 10 1.0 0.5
create_bonds single/bond 1 1 2
run 0
"""
    stopped, out = run_failing(script, tmp_path)
    assert stopped and "bond_style meso/visco-elastic: Z > 0 needs the velocities of ghost" in out


def test_bond_solid_bonds_every_neighbour_pair_in_range():
    """A triangular block: the bonds are exactly the pairs a numpy search finds at spacing 1,
    and the special weights end as asked."""
    import meso_luciani
    lmp = open_lammps()
    lmp.commands_string(bonded_box(size=30.0, boundary="f f p", dimension=2) + """
lattice hex 1.1547
region block block -4 4 0 4 -0.5 0.5
create_atoms 1 region block
pair_style meso/visco-elastic
pair_coeff * * 200 1.0 1.0 1.0
bond_style meso/visco-elastic
bond_coeff 1 300 1.0 2.0
""")
    x = gathered(lmp, "x")
    gaps = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    expected = int(((gaps > 0.9) & (gaps < 1.1)).sum() // 2)
    assert expected > 2 * len(x)                      # a real 2d solid: about 3 bonds per atom
    assert meso_luciani.bond_solid(lmp, "all", 1, 1.1, 0.9) == expected
    lmp.command("run 0")
    assert lmp.extract_global("nbonds") == expected
    assert abs(lmp.get_thermo("ebond")) < 1e-9     # at rest (the spacing is 1 to 1e-6)
    # special lj 1: the pair's repulsion acts between bonded neighbours (at De = 1.0 it is 0
    # at spacing 1, so press the block: the pair must then push back)
    lmp.commands_string("change_box all x scale 0.95 y scale 0.95 remap\nrun 0")
    assert lmp.get_thermo("evdwl") > 0
    lmp.close()
    with pytest.raises(ValueError):
        meso_luciani.solid_commands("all", 1, 0.5, 0.9)
