# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""single() through pair_write and compute pair/local, and extract() through fix adapt."""

import numpy as np
import pytest

from conftest import box, coeff_args, compute_scalar, gathered, reference_energy, reference_force

LJLIN = [("elastic", 10.0, 1.0, 0.0, 1.5), ("elastic", -10.0, 2.0, 1.5, 2.0),
         ("viscous", 0.5, 0.0, 1.5)]
IP5 = [("elastic", 40.0, 0.8, 0.0, 0.8), ("viscous", 3.0, 0.0, 1.6)]


def two_type_box(lmp, extra=""):
    lmp.commands_string(box(2) + f"""
        pair_style meso/visco-elastic
        pair_coeff 1 1 {coeff_args(LJLIN)}
        pair_coeff 2 2 40 0.8 3 1.6
        pair_coeff 1 2 {coeff_args(LJLIN)}
        {extra}
        """)


@pytest.mark.parametrize("types,pieces", [((1, 1), LJLIN), ((2, 2), IP5)])
def test_pair_write_tabulates_the_conservative_law(lmp, tmp_path, types, pieces):
    two_type_box(lmp)
    table = tmp_path / "table.txt"
    lmp.command(f"pair_write {types[0]} {types[1]} 500 r 0.01 2.4 {table} MESO")
    rows = np.array([[float(w) for w in line.split()] for line in table.read_text().splitlines()
                     if len(line.split()) == 4 and line.split()[0].isdigit()])
    assert len(rows) == 500
    for _, r, energy, force in rows:
        assert energy == pytest.approx(reference_energy(pieces, r), abs=1e-12)
        # pair_write's force is -dU/dr, positive when repulsive: -F in the law's sign.
        assert force == pytest.approx(-reference_force(pieces, r, 0.0), abs=1e-10)


def test_compute_pair_local_uses_single(lmp, tmp_path):
    two_type_box(lmp)
    rng = np.random.default_rng(5)
    for k, p in enumerate(rng.uniform(-1.2, 1.2, (30, 3))):
        lmp.command(f"create_atoms {1 + k % 2} single {p[0]!r} {p[1]!r} {p[2]!r} units box")
    lmp.commands_string(f"""
        compute pl all pair/local dist eng force
        compute pt all property/local patom1 patom2
        dump pairs all local 1 {tmp_path}/pairs.txt c_pl[1] c_pl[2] c_pl[3] c_pt[1] c_pt[2]
        dump_modify pairs format float %.17g
        run 0
        """)
    types = gathered(lmp, "type", 1).astype(int).ravel()
    lines = (tmp_path / "pairs.txt").read_text().splitlines()
    rows = np.array([[float(w) for w in line.split()] for line in lines[9:]])
    assert len(rows) > 50
    for dist, eng, force, a, b in rows:
        pieces = IP5 if types[int(a) - 1] == types[int(b) - 1] == 2 else LJLIN
        assert eng == pytest.approx(reference_energy(pieces, dist), abs=1e-12)
        assert force == pytest.approx(-reference_force(pieces, dist, 0.0), abs=1e-10)


def adapt_box(lmp, D, extra):
    lmp.commands_string(box(2) + f"""
        create_atoms 1 single 0 0 0 units box
        create_atoms 2 single {D} 0 0 units box
        pair_style meso/visco-elastic
        pair_coeff 1 1 40 1.0 0 1.0
        pair_coeff 2 2 10 1.0 0 1.0
        {extra}
        thermo_style custom step pe
        run 20
        """)


def test_fix_adapt_ramps_K_and_mixed_pairs_follow(lmp):
    # K11 ramps 40 -> 160; the unset 1-2 pair mixes K12 = sqrt(K11 K22) = 20 -> 40.
    adapt_box(lmp, 0.8, "variable k equal ramp(40,160)\n"
                        "fix ad all adapt 1 pair meso/visco-elastic K 1 1 v_k reset no")
    assert compute_scalar(lmp, "thermo_pe") == pytest.approx(0.5 * 40 * 0.2 ** 2, rel=1e-12)
    f = gathered(lmp, "f")
    assert f[1][0] == pytest.approx(40 * 0.2, rel=1e-12)


def test_fix_adapt_shrinks_De_and_the_cutoff_follows(lmp):
    # Mixed De12 = (De11 + De22)/2 shrinks from 1.0 to 0.7 < D = 0.8: the pair lets go.
    adapt_box(lmp, 0.8, "variable de equal ramp(1.0,0.4)\n"
                        "fix ad all adapt 1 pair meso/visco-elastic De 1 1 v_de reset no")
    assert compute_scalar(lmp, "thermo_pe") == 0.0
    np.testing.assert_array_equal(gathered(lmp, "f"), 0.0)
    lmp.command("pair_write 1 2 10 r 0.05 0.95 /dev/null MIX")    # still consistent after adapt


def test_fix_adapt_ramps_Z_and_Dv(lmp):
    # Z and Dv of 1 1 and 2 2 both ramp; at the end Z12 = 2 and Dv12 = 1.0 > D act on Ddot.
    adapt_box(lmp, 0.8, "variable z equal ramp(0,2)\nvariable dv equal ramp(0.1,1.0)\n"
                        "fix ad all adapt 1 pair meso/visco-elastic Z * * v_z pair "
                        "meso/visco-elastic Dv * * v_dv reset no\nvelocity all set 0 0 0\n"
                        "set atom 2 vx -0.5")
    f = gathered(lmp, "f")
    # Ddot = (v1 - v2).n = (0 - (-0.5)) * (-1) = -0.5; F = K (D - De) + Z Ddot
    # The force on atom 2 is +F n with n = (x1 - x2)/D = -x.
    F = 20 * (0.8 - 1.0) + 2 * -0.5
    assert f[1][0] == pytest.approx(-F, rel=1e-12)
