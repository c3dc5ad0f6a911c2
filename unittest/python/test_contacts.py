# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""compute meso/contacts: per-atom elastic contacts and viscous links, against a count made
here with numpy from the documented definition (a neighbour within an acting elastic piece,
D < De; within an acting viscous piece, D < Dv), on 1 and 2 ranks."""

import numpy as np
import pytest

from conftest import open_lammps, read_dump, run_failing, run_lmp_meso

L = 6.0
LAWS = {  # type pair -> (K, De, Z, Dv); 1-2 is mixed: K, Z geometric, De, Dv arithmetic
    (1, 1): (100.0, 1.0, 2.0, 1.5),
    (2, 2): (50.0, 0.6, 0.0, 0.6),
}


def mixed(a, b):
    (Ka, Dea, Za, Dva), (Kb, Deb, Zb, Dvb) = LAWS[(a, a)], LAWS[(b, b)]
    return np.sqrt(Ka * Kb), (Dea + Deb) / 2, np.sqrt(Za * Zb), (Dva + Dvb) / 2


def configuration(n=80, seed=7):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, L, size=(n, 3)), 1 + (rng.random(n) < 0.4).astype(int)


def expected_counts(x, types, group_types=(1, 2), laws=None):
    laws = laws or {}
    d = x[:, None, :] - x[None, :, :]
    d -= L * np.round(d / L)
    r = np.linalg.norm(d, axis=2)
    counts = np.zeros((len(x), 2))
    for i in range(len(x)):
        if types[i] not in group_types:
            continue
        for j in range(len(x)):
            if i == j:
                continue
            K, De, Z, Dv = laws.get((types[i], types[j])) or mixed(types[i], types[j])
            counts[i, 0] += K != 0 and r[i, j] < De
            counts[i, 1] += Z != 0 and r[i, j] < Dv
    return counts


def script(x, types, extra="", newton="on"):
    atoms = "\n".join(f"create_atoms {t} single {p[0]!r} {p[1]!r} {p[2]!r} units box"
                      for p, t in zip(x, types))
    coeffs = "\n".join(f"pair_coeff {i} {j} " + " ".join(map(repr, law))
                       for (i, j), law in LAWS.items())
    return f"""
units lj
atom_style atomic
atom_modify map array
boundary p p p
newton {newton}
comm_modify vel yes
region box block 0 {L} 0 {L} 0 {L}
create_box 2 box
mass * 1.0
{atoms}
pair_style meso/visco-elastic dtcheck no
{coeffs}
compute cnt all meso/contacts
{extra}
"""


def test_counts_match_the_definition_in_process():
    x, types = configuration()
    lmp = open_lammps()
    try:
        lmp.commands_string(script(x, types) + "run 0\n")
        got = lmp.numpy.extract_compute("cnt", 1, 2)[: lmp.extract_global("nlocal")]
        ids = lmp.numpy.extract_atom("id")[: lmp.extract_global("nlocal")]
        got = got[np.argsort(ids)]
    finally:
        lmp.close()
    want = expected_counts(x, types)
    assert want[:, 0].sum() > 20 and want[:, 1].sum() > 20, "the configuration must have contacts"
    # Z = 0 for 2-2 and, mixed geometrically, for 1-2: type-2 atoms have no viscous links
    assert np.all(want[types == 2, 1] == 0)
    np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("nprocs,newton", [(1, "on"), (2, "on"), (2, "off")])
def test_counts_on_ranks_in_a_group_and_after_new_coefficients(tmp_path, nprocs, newton):
    x, types = configuration()
    extra = """
group ones type 1
compute cnt1 ones meso/contacts
dump d all custom 1 counts.dump id c_cnt[1] c_cnt[2] c_cnt1[1] c_cnt1[2]
dump_modify d sort id
run 0
pair_coeff 1 1 100.0 1.3 2.0 0.9
run 1
"""
    result = run_lmp_meso(script(x, types, extra, newton), tmp_path, nprocs=nprocs)
    assert result.returncode == 0, result.stdout[-2000:]
    frames = read_dump(tmp_path / "counts.dump")
    first, second = frames[0], frames[1]    # no integrator: the atoms stay put
    np.testing.assert_array_equal(first[:, 1:3], expected_counts(x, types))
    np.testing.assert_array_equal(first[:, 3:5], expected_counts(x, types, group_types=(1,)))
    # after re-issued pair_coeff the counts follow the law in force, mixing included
    new = {(1, 1): (100.0, 1.3, 2.0, 0.9)}
    mixed_12 = (np.sqrt(100.0 * 50.0), (1.3 + 0.6) / 2, 0.0, (0.9 + 0.6) / 2)
    new.update({(1, 2): mixed_12, (2, 1): mixed_12, (2, 2): LAWS[(2, 2)]})
    np.testing.assert_array_equal(second[:, 1:3], expected_counts(x, types, laws=new))


BAD = {
    "no pair style": ("units lj\nregion box block 0 2 0 2 0 2\ncreate_box 1 box\nmass 1 1\n"
                      "create_atoms 1 single 1 1 1\npair_style zero 1.0\npair_coeff * *\n"
                      "compute c all meso/contacts\nrun 0\n",
                      "needs pair_style meso/visco-elastic"),
    "arguments": ("units lj\nregion box block 0 2 0 2 0 2\ncreate_box 1 box\n"
                  "compute c all meso/contacts 1.5\n", "takes no arguments"),
}


def test_a_second_run_at_the_same_timestep_with_new_cutoffs():
    """New coefficients change the cutoffs and the ghost atoms while the timestep stays 0: the
    counts must follow (an occasional neighbour list of our own would not, in 29Sep2021)."""
    x, types = configuration()
    lmp = open_lammps()
    try:
        lmp.commands_string(script(x, types) + "run 0\npair_coeff 1 1 100.0 1.3 2.0 0.9\nrun 0\n")
        n = lmp.extract_global("nlocal")
        got = lmp.numpy.extract_compute("cnt", 1, 2)[:n]
        got = got[np.argsort(lmp.numpy.extract_atom("id")[:n])]
    finally:
        lmp.close()
    m = (np.sqrt(100.0 * 50.0), (1.3 + 0.6) / 2, 0.0, (0.9 + 0.6) / 2)
    new = {(1, 1): (100.0, 1.3, 2.0, 0.9), (1, 2): m, (2, 1): m, (2, 2): LAWS[(2, 2)]}
    np.testing.assert_array_equal(got, expected_counts(x, types, laws=new))


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_is_a_clear_error(tmp_path, case):
    text, expected = BAD[case]
    stopped, out = run_failing(text, tmp_path)
    errors = [line for line in out.splitlines() if line.startswith("ERROR")]
    assert stopped and errors and expected in errors[0], out[-1500:]
