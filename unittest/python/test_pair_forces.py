# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Two- and three-particle runs: LAMMPS forces, energies and virials against the law."""

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_TYPE_VECTOR

from conftest import (box, coeff_args, compute_scalar, compute_vector, four_parameter, gathered,
                      open_lammps, reference_energy, reference_force)

PROFILES = {
    "IP1": four_parameter(40.0, 1.0, 0.0, 0.0),
    "IP2": four_parameter(0.0, 1.0, 3.0, 1.0),
    "IP3": four_parameter(40.0, 1.2, 3.0, 1.2),
    "IP4": four_parameter(5.0, 1.5, 3.0, 0.8),
    "IP5": four_parameter(40.0, 0.8, 3.0, 1.6),
    "IP5-Rs4": four_parameter(40.0, 0.8, 3.0, 3.2),
    "LJ-lin": [("elastic", 10.0, 1.0, 0.0, 1.5), ("elastic", -10.0, 2.0, 1.5, 2.0),
               ("viscous", 0.5, 0.0, 1.5)],
}
FOUR = {"IP1": "40 1.0 0 0", "IP2": "0 1.0 3 1.0", "IP3": "40 1.2 3 1.2", "IP4": "5 1.5 3 0.8",
        "IP5": "40 0.8 3 1.6", "IP5-Rs4": "40 0.8 3 3.2"}
U = np.array([0.48, -0.6, 0.64])          # unit vector from atom 1 to atom 2
TANGENT = np.array([0.8, 0.64, 0.0])       # perpendicular to U: must not change the force


def coeff(name):
    return FOUR.get(name) or coeff_args(PROFILES[name])


def setup_atoms(lmp, positions, velocities, pair_coeff, newton="on", extra=""):
    lmp.commands_string(box(1, -6.0, 6.0, "f f f", newton) + f"""
        pair_style meso/visco-elastic
        pair_coeff 1 1 {pair_coeff}
        """)
    for k, (x, v) in enumerate(zip(positions, velocities), start=1):
        lmp.command("create_atoms 1 single {} {} {} units box".format(*x))
        lmp.command("set atom {} vx {} vy {} vz {}".format(k, *v))
    lmp.commands_string(f"""
        compute vir all pressure NULL virial
        compute pea all pe/atom
        compute sa all stress/atom NULL virial
        compute sumpe all reduce sum c_pea
        compute sums all reduce sum c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]
        thermo_style custom step pe c_vir[1] c_sumpe c_sums[1]
        {extra}
        run 0
        """)


def pair_state(name, D, Ddot, newton="on"):
    lmp = open_lammps()
    x2 = D * U
    setup_atoms(lmp, [np.zeros(3), x2], [np.zeros(3), Ddot * U + 0.7 * TANGENT], coeff(name),
                newton)
    state = {
        "f": gathered(lmp, "f"),
        "pe": compute_scalar(lmp, "thermo_pe"),
        "virial": compute_vector(lmp, "vir", 6) * 12.0 ** 3,
        "sumpe": compute_scalar(lmp, "sumpe"),
        "sums": compute_vector(lmp, "sums", 6),
        "eatom": np.array(lmp.numpy.extract_compute("pea", LMP_STYLE_ATOM, LMP_TYPE_VECTOR)),
    }
    lmp.close()
    return state


DISTANCES = [0.0, 0.35, 0.79, 0.81, 1.0, 1.19, 1.21, 1.49, 1.51, 1.7, 2.5, 3.1, 3.3]


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_two_particle_forces_follow_the_law(name):
    pieces = PROFILES[name]
    for D in DISTANCES[1:]:
        for Ddot in (-0.9, 0.0, 0.6):
            s = pair_state(name, D, Ddot)
            # Ddot = (v1 - v2).n with n = (x1 - x2)/D = -U, and v1 = 0: Ddot as set.
            F = reference_force(pieces, D, Ddot)
            n = -U
            np.testing.assert_allclose(s["f"][0], -F * n, atol=1e-12, err_msg=f"{name} D={D}")
            np.testing.assert_allclose(s["f"][1], +F * n, atol=1e-12)
            assert s["pe"] == pytest.approx(reference_energy(pieces, D), abs=1e-12)


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_force_is_minus_energy_gradient(name):
    pieces = PROFILES[name]
    h = 1e-6
    for D in (0.3, 0.7, 0.95, 1.1, 1.3, 1.6, 1.8, 2.2):
        edges = {p[-2] for p in pieces} | {p[-1] for p in pieces}
        if any(abs(D - e) < 10 * h for e in edges):
            continue
        up, down, mid = (pair_state(name, D + d, 0.0) for d in (h, -h, 0.0))
        dU = (up["pe"] - down["pe"]) / (2 * h)
        # force on atom 2 along U is +F = dU/dD... and F_2 = -dU/dx_2 = -dU/dD * U
        np.testing.assert_allclose(mid["f"][1], -dU * U, atol=1e-6, err_msg=f"{name} D={D}")


def three_particle_state(name, newton="on"):
    lmp = open_lammps()
    x = [np.array([0.0, 0.0, 0.0]), np.array([0.7, 0.3, -0.2]), np.array([0.2, 0.9, 0.4])]
    v = [np.array([0.1, -0.3, 0.2]), np.array([-0.5, 0.2, 0.0]), np.array([0.3, 0.4, -0.6])]
    setup_atoms(lmp, x, v, coeff(name), newton)
    f = gathered(lmp, "f")
    out = {"f": f, "pe": compute_scalar(lmp, "thermo_pe"),
           "virial": compute_vector(lmp, "vir", 6) * 12.0 ** 3,
           "sumpe": compute_scalar(lmp, "sumpe"), "sums": compute_vector(lmp, "sums", 6)}
    lmp.close()
    return x, v, out


def hand_three_body(name, x, v):
    pieces = PROFILES[name]
    f = np.zeros((3, 3))
    pe = 0.0
    W = np.zeros(6)
    for i in range(3):
        for j in range(i + 1, 3):
            d = x[i] - x[j]
            D = np.linalg.norm(d)
            n = d / D
            F = reference_force(pieces, D, np.dot(v[i] - v[j], n))
            f[i] += -F * n
            f[j] += F * n
            pe += reference_energy(pieces, D)
            fi = -F * n
            W += [d[0] * fi[0], d[1] * fi[1], d[2] * fi[2], d[0] * fi[1], d[0] * fi[2], d[1] * fi[2]]
    return f, pe, W


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_three_particles_energy_virial_and_sums(name):
    x, v, s = three_particle_state(name)
    f, pe, W = hand_three_body(name, x, v)
    np.testing.assert_allclose(s["f"], f, atol=1e-12)
    np.testing.assert_allclose(s["f"].sum(axis=0), 0.0, atol=1e-13)
    assert s["pe"] == pytest.approx(pe, abs=1e-12)
    np.testing.assert_allclose(s["virial"], W, atol=1e-10)
    assert s["sumpe"] == pytest.approx(pe, abs=1e-12)
    # compute stress/atom sums to minus the virial.
    np.testing.assert_allclose(s["sums"], -W, atol=1e-10)


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_newton_off_gives_the_same_result(name):
    _, _, on = three_particle_state(name, "on")
    _, _, off = three_particle_state(name, "off")
    np.testing.assert_allclose(off["f"], on["f"], atol=1e-13)
    assert off["pe"] == pytest.approx(on["pe"], abs=1e-13)
    np.testing.assert_allclose(off["virial"], on["virial"], atol=1e-11)
    np.testing.assert_allclose(off["sums"], on["sums"], atol=1e-11)


def test_per_atom_energy_splits_each_pair_in_halves():
    s = pair_state("IP3", 0.9, 0.0)
    expected = reference_energy(PROFILES["IP3"], 0.9)
    np.testing.assert_allclose(s["eatom"], [expected / 2, expected / 2], atol=1e-13)
    assert s["sumpe"] == pytest.approx(s["pe"], abs=1e-13)


def cluster_script(pair_coeff, n=40, seed=7):
    rng = np.random.default_rng(seed)
    lines = []
    for k in range(n):
        x = rng.uniform(-1.6, 1.6, 3)
        v = rng.normal(0, 1.0, 3)
        lines.append("create_atoms 1 single {} {} {} units box".format(*x))
        lines.append("set atom {} vx {} vy {} vz {}".format(k + 1, *v))
    return box(1, -3.0, 3.0, "p p p") + "\n".join(lines) + f"""
        pair_style meso/visco-elastic
        pair_coeff 1 1 {pair_coeff}
        neigh_modify delay 0 every 1 check yes
        fix move all nve
        timestep 0.002
        """


@pytest.mark.parametrize("name", ["IP3", "IP5-Rs4", "LJ-lin"])
def test_dissipative_run_conserves_momentum_and_loses_energy(lmp, name):
    lmp.commands_string(cluster_script(coeff(name)))
    lmp.commands_string("""
        variable px equal mass(all)*vcm(all,x)
        variable py equal mass(all)*vcm(all,y)
        variable pz equal mass(all)*vcm(all,z)
        compute ke all ke
        thermo_style custom step etotal ke v_px v_py v_pz
        run 0
        """)
    p0 = np.array([lmp.extract_variable(c, None, 0) for c in ("px", "py", "pz")])
    e0 = compute_scalar(lmp, "thermo_pe") + compute_scalar(lmp, "ke")
    lmp.command("run 500")
    p1 = np.array([lmp.extract_variable(c, None, 0) for c in ("px", "py", "pz")])
    e1 = compute_scalar(lmp, "thermo_pe") + compute_scalar(lmp, "ke")
    np.testing.assert_allclose(p1, p0, atol=1e-11)
    assert abs(p0).max() > 0.1, "the cluster should carry momentum for this to mean anything"
    assert e1 < e0, "viscous pieces must dissipate"


def test_elastic_only_run_conserves_energy(lmp):
    lmp.commands_string(cluster_script(FOUR["IP1"]))
    lmp.commands_string("compute ke all ke\nthermo_style custom step etotal\nrun 0")
    e0 = compute_scalar(lmp, "thermo_pe") + compute_scalar(lmp, "ke")
    lmp.command("timestep 0.0005")
    lmp.command("run 2000")
    e1 = compute_scalar(lmp, "thermo_pe") + compute_scalar(lmp, "ke")
    assert e1 == pytest.approx(e0, rel=2e-3)


def test_no_ghost_velocities_needed_without_viscous_pieces(lmp):
    lmp.commands_string(cluster_script(FOUR["IP1"]).replace("comm_modify vel yes", ""))
    lmp.command("run 10")
    assert np.isfinite(gathered(lmp, "x")).all()


KERNEL_CASES = {
    "elastic only (IP1)": ("40 1.0 0 0", "40 0.8 0 0", "30 0.9 0 0"),
    "viscous only (IP2)": ("0 1.0 3 1.0", "0 1.2 2 1.2", "0 1.1 1 1.1"),
    "both (IP3/IP5)": ("40 1.0 3 1.0", "40 0.8 3 1.6", "30 0.9 2 1.3"),
    "piecewise": ("elastic 10 1.0 0 1.5 elastic -10 2.0 1.5 2.0 viscous 0.5 0 1.5", "40 0.8 3 1.6",
                  "elastic 20 0.9 0 0.9"),
    "piecewise elastic only": ("elastic 10 1.0 0 1.5 elastic -10 2.0 1.5 2.0", "40 0.8 0 0",
                               "elastic 20 0.9 0 0.9"),
}


def kernel_state(kernel, coeffs, newton):
    lmp = open_lammps()
    lmp.commands_string(box(3, -3.0, 3.0, "p p p", newton))
    rng = np.random.default_rng(4)
    for k, p in enumerate(rng.uniform(-3, 3, (150, 3))):
        lmp.command(f"create_atoms {1 + k % 3} single {p[0]!r} {p[1]!r} {p[2]!r} units box")
    lmp.command("velocity all create 1.0 5 loop geom")
    lmp.command(f"pair_style meso/visco-elastic kernel {kernel}")
    for t, c in zip((1, 2, 3), coeffs):
        lmp.command(f"pair_coeff {t} {t} {c}")
    if any("elastic" in c for c in coeffs):    # piecewise laws do not mix
        lmp.commands_string("\n".join(f"pair_coeff {i} {j} {coeffs[1]}" for i, j in ((1, 2), (1, 3), (2, 3))))
    lmp.commands_string("""
        compute pea all pe/atom
        compute sa all stress/atom NULL virial
        compute sumpe all reduce sum c_pea
        compute vir all pressure NULL virial
        thermo_style custom step pe c_sumpe c_vir[1] c_vir[4]
        run 0
        """)
    out = (gathered(lmp, "f"), compute_scalar(lmp, "thermo_pe"), compute_vector(lmp, "vir", 6),
           np.array(lmp.numpy.extract_compute("pea", LMP_STYLE_ATOM, LMP_TYPE_VECTOR)).copy())
    lmp.commands_string("fix move all nve\nrun 50")
    out += (gathered(lmp, "x"),)
    lmp.close()
    return out


@pytest.mark.parametrize("case", sorted(KERNEL_CASES))
@pytest.mark.parametrize("newton", ["on", "off"])
def test_specialised_kernels_are_bit_identical_to_the_general_one(case, newton):
    auto = kernel_state("auto", KERNEL_CASES[case], newton)
    general = kernel_state("general", KERNEL_CASES[case], newton)
    assert np.abs(auto[0]).max() > 0.1
    for a, g in zip(auto, general):
        np.testing.assert_array_equal(a, g)


def test_pairs_without_interaction_are_not_in_the_neighbour_lists(tmp_path):
    from conftest import run_lmp_meso
    script = box(2, 0.0, 6.0, "p p p") + """
create_atoms 2 random 200 7 NULL
pair_style meso/visco-elastic
pair_coeff 1 1 40 1.0 0 0
pair_coeff 2 2 0 1.0 0 1.0
pair_coeff 1 2 40 1.0 0 0
run 0
"""
    result = run_lmp_meso(script, tmp_path)
    assert result.returncode == 0, result.stdout[-2000:]
    assert "Total # of neighbors = 0" in (tmp_path / "log.lammps").read_text()
