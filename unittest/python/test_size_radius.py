# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""pair_style meso/visco-elastic size radius: the radius of atom_style sphere sets an atom's
apparent size, and a pair's law is read as ratios of its contact distance R_i + R_j.

Checked as the per-type form is: against the law written again in conftest.py with every distance
multiplied by R_i + R_j (forces, energy, virial, single(), contact counts), against the per-type
form with those scaled laws given per type pair (every kernel, crossing off and resolved), 1 rank
against 2, restart and data files, fix pour's polydisperse grains, and the errors."""

import numpy as np
import pytest
from lammps import LMP_STYLE_LOCAL, LMP_TYPE_ARRAY, LMP_STYLE_ATOM

from conftest import (box, coeff_args, compute_vector, data_file_round_trip, gathered, laws_by_type_pair, open_lammps,
                      pair_forces, read_dump, reference_energy, reference_force,
                      restart_round_trip, run_failing, run_lmp_meso, scaled)

# Ratios of the contact distance: 1 touches at R_i + R_j.  Type 3 is piecewise (a cohesive
# shelf), 1-3 set on its own, 1-2 mixed.
COEFFS = """
pair_coeff 1 1 400 1.0 2.0 1.15
pair_coeff 2 2 250 1.0 1.0 1.3
pair_coeff 3 3 elastic 300 1.0 0 1.0 elastic -40 1.2 1.0 1.2 viscous 1.5 0 1.25
pair_coeff 1 3 elastic 350 0.95 0 0.95 viscous 0.5 0 1.1
pair_coeff 2 3 280 1.05 1.2 1.2
"""
SIZE = 6.0


def grains(natoms=160, seed=5):
    """Positions, velocities, diameters and types fixed here (IDs independent of rank count)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, SIZE, (natoms, 3))
    v = rng.normal(0.0, 0.5, (natoms, 3))
    diameter = rng.uniform(0.6, 1.2, natoms)
    types = 1 + np.arange(natoms) % 3
    return x, v, diameter, types


def script(size_setting="size radius", coeffs=COEFFS, natoms=160, seed=5, newton="on",
           crossing="off", radii=None):
    x, v, diameter, types = grains(natoms, seed)
    if radii is not None:   # one radius per type
        diameter = 2.0 * np.array([radii[t] for t in types])
    atoms = "\n".join(
        f"create_atoms {t} single {p[0]!r} {p[1]!r} {p[2]!r} units box\n"
        f"set atom {k} vx {u[0]!r} vy {u[1]!r} vz {u[2]!r} diameter {d!r}\n"
        f"set atom {k} mass {0.5 + d ** 3!r}"
        for k, (p, u, d, t) in enumerate(zip(x, v, diameter, types), start=1))
    return box(3, 0.0, SIZE, "p p p", newton, atom_style="sphere") + f"""
{atoms}
pair_style meso/visco-elastic {size_setting} crossing {crossing} dtcheck no
{coeffs}
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
timestep 0.001
"""


def reference(natoms=160, seed=5):
    x, v, diameter, types = grains(natoms, seed)
    laws = laws_by_type_pair(COEFFS, 3)
    boxes = np.array([[0.0, SIZE]] * 3)
    return pair_forces(boxes, types, x, v, laws, radius=diameter / 2.0), x, diameter, types, laws


@pytest.mark.parametrize("newton", ["on", "off"])
def test_forces_energy_virial_follow_the_law_scaled_by_the_radii(newton):
    f_ref, e_ref, virial_ref = reference()[0]
    lmp = open_lammps()
    lmp.commands_string(script(newton=newton) + """
        compute vir all pressure NULL virial
        thermo_style custom step pe c_vir[1]
        thermo_modify norm no
        run 0
        """)
    f = gathered(lmp, "f")
    pe = lmp.get_thermo("pe")
    virial = compute_vector(lmp, "vir", 6) * SIZE ** 3
    lmp.close()
    scale = np.abs(f_ref).max()
    assert scale > 10.0, "the grains must overlap"
    np.testing.assert_allclose(f, f_ref, rtol=1e-10, atol=1e-11 * scale)
    assert pe == pytest.approx(e_ref, rel=1e-10)
    np.testing.assert_allclose(virial, virial_ref, rtol=1e-9, atol=1e-10 * np.abs(virial_ref).max())


def test_the_per_type_form_would_give_other_forces():
    """The radii change the result: the same ratios read as absolute thresholds do not agree with
    the scaled reference (so the test above could fail)."""
    f_ref = reference()[0][0]
    lmp = open_lammps()
    lmp.commands_string(script(size_setting="size type") + "run 0")
    f = gathered(lmp, "f")
    lmp.close()
    assert np.abs(f - f_ref).max() > 0.1 * np.abs(f_ref).max()


def per_type_coeffs(radii):
    """The scaled laws written out per type pair, for the per-type form."""
    laws = laws_by_type_pair(COEFFS, 3)
    return "\n".join(f"pair_coeff {i} {j} {coeff_args(scaled(laws[(i, j)], radii[i] + radii[j]))}"
                     for i in range(1, 4) for j in range(i, 4))


@pytest.mark.parametrize("crossing", ["off", "resolved"])
@pytest.mark.parametrize("coeffs", ["all", "four-parameter", "elastic only"])
def test_radii_per_type_equal_the_scaled_laws_per_type_pair(tmp_path, crossing, coeffs):
    """Each kernel (four-parameter, elastic only, piecewise, crossing resolved) under size radius
    follows the same trajectory as the per-type form given the scaled laws."""
    radii = {1: 0.45, 2: 0.3, 3: 0.6}
    ratio_laws = {"all": COEFFS,
                  "four-parameter": "pair_coeff * * 300 1.0 2.0 1.2",
                  "elastic only": "pair_coeff * * 300 1.0 0 0"}[coeffs]
    ratios = laws_by_type_pair(ratio_laws, 3)
    scaled_laws = "\n".join(
        f"pair_coeff {i} {j} {coeff_args(scaled(ratios[(i, j)], radii[i] + radii[j]))}"
        for i in range(1, 4) for j in range(i, 4))
    positions = {}
    for name, setting, coeff_lines in (("sized", "size radius", ratio_laws),
                                       ("typed", "size type", scaled_laws)):
        lmp = open_lammps()
        lmp.commands_string(script(setting, coeff_lines, crossing=crossing, radii=radii) +
                            "fix move all nve\nrun 200")
        positions[name] = gathered(lmp, "x")
        lmp.close()
    start = grains()[0]
    assert np.abs(positions["typed"] - start).max() > 0.05
    np.testing.assert_allclose(positions["sized"], positions["typed"], atol=1e-9)


def test_single_gives_the_scaled_conservative_force():
    """compute pair/local calls single() for each pair in reach; its rows are matched to the
    reference's pairs by distance (all distinct in a random packing)."""
    (_, _, _), x, diameter, types, laws = reference()
    lmp = open_lammps()
    lmp.commands_string(script() + """
        compute pairs all pair/local dist eng force
        run 0
        """)
    local = np.array(lmp.numpy.extract_compute("pairs", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY))
    lmp.close()
    pairs = []
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            d = x[i] - x[j]
            d -= SIZE * np.round(d / SIZE)
            pairs.append((np.linalg.norm(d), i, j))
    pairs.sort()
    distances = np.array([p[0] for p in pairs])
    assert len(local) > 50
    touching = 0
    for dist, eng, force in local:
        k = np.argmin(np.abs(distances - dist))
        assert abs(distances[k] - dist) < 1e-12
        _, i, j = pairs[k]
        law = scaled(laws[(types[i], types[j])], (diameter[i] + diameter[j]) / 2.0)
        assert eng == pytest.approx(reference_energy(law, dist), rel=1e-10, abs=1e-12)
        # pair/local's force is D * fforce, with the force on i del * fforce: -F
        assert force == pytest.approx(-reference_force(law, dist), rel=1e-10, abs=1e-12)
        touching += abs(eng) > 1e-3
    assert touching > 20


def test_contacts_are_counted_at_the_scaled_thresholds():
    (_, _, _), x, diameter, types, laws = reference()
    lmp = open_lammps()
    lmp.commands_string(script() + "compute c all meso/contacts\nrun 0")
    counts = np.array(lmp.numpy.extract_compute("c", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))
    ids = np.array(lmp.numpy.extract_atom("id"))[:len(counts)]
    lmp.close()
    counts = counts[np.argsort(ids)]
    expected = np.zeros((len(x), 2))
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            d = x[i] - x[j]
            d -= SIZE * np.round(d / SIZE)
            r = np.linalg.norm(d)
            law = scaled(laws[(types[i], types[j])], (diameter[i] + diameter[j]) / 2.0)
            for col, kind in enumerate(("elastic", "viscous")):
                if any(p[0] == kind and p[1] != 0 and p[-2] <= r < p[-1] for p in law):
                    expected[[i, j], col] += 1
    assert expected[:, 0].sum() > 50
    np.testing.assert_array_equal(counts, expected)


def test_restart_keeps_the_setting_and_continues_the_trajectory(tmp_path):
    # no pair_style after read_restart: 'size radius' must come from the restart file
    reference_x, continued, _ = restart_round_trip(script(), tmp_path)
    np.testing.assert_allclose(continued, reference_x, atol=1e-9)
    assert np.abs(continued - grains()[0]).max() > 0.01


def test_data_file_keeps_the_radii_and_the_forces(tmp_path):
    before, after, _ = data_file_round_trip(script(), tmp_path, atom_style="sphere",
                                            pair_style="meso/visco-elastic size radius")
    assert np.abs(before).max() > 10.0
    np.testing.assert_allclose(after, before, atol=1e-10)


def dumped(tmp_path, nprocs):
    result = run_lmp_meso(script(natoms=400, seed=9) + """
fix move all nve
dump d all custom 200 dump.lammpstrj id x y z fx fy fz
dump_modify d format float %.17g
run 200
""", tmp_path / f"np{nprocs}", nprocs=nprocs)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    return read_dump(tmp_path / f"np{nprocs}" / "dump.lammpstrj")


def test_two_ranks_match_one_rank(tmp_path):
    one, two = dumped(tmp_path, 1), dumped(tmp_path, 2)
    assert np.abs(one[0][:, 4:7]).max() > 10.0
    np.testing.assert_allclose(two[0][:, 4:7], one[0][:, 4:7], atol=1e-9)
    np.testing.assert_allclose(two[200][:, 1:4], one[200][:, 1:4], atol=1e-7)


POUR = """
units lj
atom_style sphere
atom_modify map array
boundary p p f
comm_modify vel yes
region box block 0 8 0 8 0 20
create_box 1 box
pair_style meso/visco-elastic size radius
pair_coeff * * 20000 1.0 30 1.0
fix floor all meso/ground z 0.0 0.5 20000 0.5 30 0.5
fix g all gravity 1.0 vector 0 0 -1
region slab block 0 8 0 8 6 19
fix pour all pour 150 1 4767 region slab diam range 0.5 1.0 vel 0 0 0 0 -1
fix move all nve
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
timestep 0.001
"""


def test_poured_polydisperse_grains_touch_at_the_sum_of_their_radii():
    """fix pour's range of diameters makes a polydisperse pile; the neighbour lists reach the
    largest grain it inserts, and resting grains press together at about R_i + R_j."""
    lmp = open_lammps()
    lmp.commands_string(POUR + "run 18000")
    x, r = gathered(lmp, "x"), gathered(lmp, "radius", 1)[:, 0]
    v = gathered(lmp, "v")
    lmp.close()
    assert len(x) == 150
    assert r.max() / r.min() > 1.6   # diameters 0.5 to 1.0
    assert np.abs(v).max() < 0.2   # nearly at rest
    ratios = []
    for i in range(len(x)):
        d = x - x[i]
        d[:, :2] -= 8.0 * np.round(d[:, :2] / 8.0)
        dist = np.linalg.norm(d, axis=1)
        touching = (dist > 0) & (dist < 1.05 * (r + r[i]))
        ratios += list(dist[touching] / (r[touching] + r[i]))
    ratios = np.array(ratios)
    assert len(ratios) > 150
    # the gravity load compresses contacts by m g / K ~ 1e-4: within 2% of contact
    assert np.all(ratios > 0.97) and np.median(ratios) == pytest.approx(1.0, abs=0.02)


def test_a_grain_grown_beyond_the_lists_reach_is_an_error(tmp_path):
    # atom_style sphere 1: radii that may change during a run (fix adapt)
    stopped, out = run_failing(POUR.replace("atom_style sphere", "atom_style sphere 1") + """
run 500
variable d equal 2.5
fix grow all adapt 1 atom diameter v_d
run 100
""", tmp_path)
    assert stopped
    assert "size radius: an atom of type 1 has radius 1.25, larger than the 0.5" in out
