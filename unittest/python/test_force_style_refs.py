# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The reference values of our YAML cases for LAMMPS's style testers (unittest/force-styles:
mol-pair-meso_*.yaml for test_pair_style, bond-meso_*.yaml for test_bond_style and
fix-timestep-meso_*.yaml for test_fix_timestep), checked against something independent.

The testers' generator (`-g OUT`) printed those values from our styles; on its own that would
only prove that the code agrees with itself.  This test recomputes them from the testers' input
(in.fourmol and data.fourmol of the LAMMPS source tree):
  * pair and bond cases: with the laws written again here (conftest.py and the bond doc page),
    the energy, the virial and the forces of the first step and, after four velocity-Verlet
    steps integrated here in numpy, those of the last step;
  * fix meso/nve: its trajectory must be LAMMPS's own fix nve reference (fix-timestep-nve.yaml of
    the same tree), since no force of that test depends on velocity;
  * fix meso/ground: its energy, force on the ground, contact count and virial, from the law
    and the final positions of the reference itself.
"""

import os
import pathlib
import re

import numpy as np
import pytest
import yaml

from conftest import ROOT, four_parameter, laws_by_type_pair, pair_forces, reference_energy, reference_force

CASE_DIR = ROOT / "unittest" / "force-styles"
CASES = sorted(CASE_DIR.glob("mol-pair-meso_*.yaml"))
# Cases on in.empty whose pre_commands build their own atoms (atom_style sphere, "size radius").
SPHERE_CASES = sorted(CASE_DIR.glob("atomic-pair-meso_*.yaml"))
BOND_CASES = sorted(CASE_DIR.glob("bond-meso_*.yaml"))
LAMMPS_SRC = os.environ.get("MESO_LAMMPS_SOURCE_DIR")
TESTER_INPUTS = pathlib.Path(LAMMPS_SRC or ".").parent / "unittest" / "force-styles" / "tests"
# real units: force * time / mass -> velocity (kcal/mol/A * fs / (g/mol) -> A/fs)
FTM2V = 1.0 / 48.88821291 / 48.88821291

pytestmark = pytest.mark.skipif(not (TESTER_INPUTS / "data.fourmol").exists(),
                                reason="needs the LAMMPS source tree (MESO_LAMMPS_SOURCE_DIR)")


def read_fourmol():
    """Box, per-atom type/mass/x/v (ordered by ID) and bonds of data.fourmol."""
    lines = (TESTER_INPUTS / "data.fourmol").read_text().splitlines()
    box = np.array([[float(w) for w in l.split()[:2]] for l in lines
                    if re.search(r"\b[xyz]lo [xyz]hi\b", l)])

    def section(name):
        k = next(i for i, l in enumerate(lines) if l.split()[:1] == [name])
        rows, k = [], k + 2
        while k < len(lines) and lines[k].strip():
            rows.append(lines[k].split())
            k += 1
        return rows

    masses = {int(r[0]): float(r[1]) for r in section("Masses")}
    atoms = sorted(section("Atoms"), key=lambda r: int(r[0]))
    ids = [int(r[0]) for r in atoms]
    assert ids == list(range(1, len(ids) + 1))
    types = np.array([int(r[2]) for r in atoms])
    x = np.array([[float(w) for w in r[4:7]] for r in atoms])
    velocities = {int(r[0]): [float(w) for w in r[1:4]] for r in section("Velocities")}
    v = np.array([velocities[i] for i in ids])
    bonds = [(int(r[2]), int(r[3])) for r in section("Bonds")]
    return box, types, np.array([masses[t] for t in types]), x, v, bonds


def typed_bonds():
    """(bond type, atom index a, atom index b) of every bond of data.fourmol (0-based atoms)."""
    lines = (TESTER_INPUTS / "data.fourmol").read_text().splitlines()
    k = next(i for i, l in enumerate(lines) if l.split()[:1] == ["Bonds"]) + 2
    out = []
    while k < len(lines) and lines[k].strip():
        _, t, a, b = map(int, lines[k].split()[:4])
        out.append((t, a - 1, b - 1))
        k += 1
    return out


def special_factors(natoms, bonds):
    """LAMMPS's special_bonds from the bond graph: 1-2, 1-3, 1-4 neighbours get the factors
    in.fourmol sets (bond_factor, angle_factor, dihedral_factor); the closest relation wins."""
    script = (TESTER_INPUTS / "in.fourmol").read_text()
    factor = [float(re.search(rf"variable\s+{name}\s+index\s+(\S+)", script).group(1))
              for name in ("bond_factor", "angle_factor", "dihedral_factor")]
    neighbours = [set() for _ in range(natoms + 1)]
    for a, b in bonds:
        neighbours[a].add(b)
        neighbours[b].add(a)
    special = np.ones((natoms + 1, natoms + 1))
    for start in range(1, natoms + 1):
        seen, frontier = {start}, {start}
        for hops in range(3):
            frontier = {n for f in frontier for n in neighbours[f]} - seen
            for n in frontier:
                special[start, n] = factor[hops]
            seen |= frontier
    return special[1:, 1:]


def rows(block):
    return np.array([[float(w) for w in line.split()] for line in block.strip().splitlines()])


def fourmol_timestep():
    return float(re.search(r"^timestep\s+(\S+)", (TESTER_INPUTS / "in.fourmol").read_text(),
                           re.M).group(1))


def velocity_verlet(x, v, mass, forces, steps, dt, ftm2v=FTM2V):
    """LAMMPS's Verlet with fix nve: the forces (and the dashpots in them) see the half-step
    velocities.  Returns the final positions, velocities and the last force evaluation."""
    kick = 0.5 * dt * ftm2v / mass[:, None]
    result = forces(x, v)
    for _ in range(steps):
        v = v + kick * result[0]
        x = x + dt * v
        result = forces(x, v)
        v = v + kick * result[0]
    return x, v, result

@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_tester_reference_matches_the_law(case):
    ref = yaml.safe_load(case.read_text())
    for key in ("init_forces", "run_forces", "init_vdwl", "run_vdwl", "init_stress", "run_stress"):
        assert key in ref, f"{case.name} has no {key}: regenerate it with test_pair_style -g"
    box, types, mass, x, v, bonds = read_fourmol()
    special = special_factors(len(x), bonds)
    laws = laws_by_type_pair(ref["pair_coeff"], int(types.max()))

    f, energy, virial = pair_forces(box, types, x, v, laws, special)
    init_forces = rows(ref["init_forces"])
    assert np.array_equal(init_forces[:, 0], np.arange(1, len(x) + 1))
    scale = np.abs(f).max()
    assert scale > 1.0, "the case must exercise the law"
    np.testing.assert_allclose(init_forces[:, 1:], f, rtol=1e-10, atol=1e-12 * scale)
    assert ref["init_vdwl"] == pytest.approx(energy, rel=1e-10)
    np.testing.assert_allclose(rows(ref["init_stress"])[0], virial, rtol=1e-10,
                               atol=1e-12 * np.abs(virial).max())
    assert ref["init_coul"] == 0

    # The tester's run: fix nve, timestep 0.1 fs, 4 steps.
    x, v, (f, energy, virial) = velocity_verlet(
        x, v, mass, lambda x, v: pair_forces(box, types, x, v, laws, special), 4, fourmol_timestep())
    np.testing.assert_allclose(rows(ref["run_forces"])[:, 1:], f, rtol=1e-9, atol=1e-11 * scale)
    assert ref["run_vdwl"] == pytest.approx(energy, rel=1e-9)
    np.testing.assert_allclose(rows(ref["run_stress"])[0], virial, rtol=1e-9,
                               atol=1e-11 * np.abs(virial).max())


def sphere_case_atoms(ref):
    """Box, types, per-atom masses, radii, positions and velocities (by ID) that a case's
    pre_commands make: LAMMPS's own lattice, set and velocity commands, run here through the
    Python module with no pair style, so nothing of ours computes them."""
    from conftest import gathered, open_lammps
    lmp = open_lammps()
    lmp.commands_string(ref["pre_commands"])
    lo, hi = lmp.extract_box()[:2]
    atoms = {name: gathered(lmp, name, 1)[:, 0] for name in ("type", "rmass", "radius")}
    x, v = gathered(lmp, "x"), gathered(lmp, "v")
    lmp.close()
    return (np.array([lo, hi]).T, atoms["type"].astype(int), atoms["rmass"], atoms["radius"], x,
            v)


@pytest.mark.parametrize("case", SPHERE_CASES, ids=[c.stem for c in SPHERE_CASES])
def test_sphere_tester_reference_matches_the_scaled_law(case):
    ref = yaml.safe_load(case.read_text())
    for key in ("init_forces", "run_forces", "init_vdwl", "run_vdwl", "init_stress", "run_stress"):
        assert key in ref, f"{case.name} has no {key}: regenerate it with test_pair_style -g"
    assert "size radius" in ref["pair_style"]
    box, types, mass, radius, x, v = sphere_case_atoms(ref)
    assert radius.max() / radius.min() > 1.5, "the case must be polydisperse"
    laws = laws_by_type_pair(ref["pair_coeff"], int(types.max()))
    forces = lambda x, v: pair_forces(box, types, x, v, laws, radius=radius)
    f, energy, virial = forces(x, v)
    scale = np.abs(f).max()
    assert scale > 1.0, "the case must exercise the law"
    np.testing.assert_allclose(rows(ref["init_forces"])[:, 1:], f, rtol=1e-10, atol=1e-12 * scale)
    assert ref["init_vdwl"] == pytest.approx(energy, rel=1e-10)
    np.testing.assert_allclose(rows(ref["init_stress"])[0], virial, rtol=1e-10,
                               atol=1e-12 * np.abs(virial).max())
    dt = float(re.search(r"^timestep\s+(\S+)", (TESTER_INPUTS / ref["input_file"]).read_text(),
                         re.M).group(1))
    x, v, (f, energy, virial) = velocity_verlet(x, v, mass, forces, 4, dt, ftm2v=1.0)  # lj units
    np.testing.assert_allclose(rows(ref["run_forces"])[:, 1:], f, rtol=1e-9, atol=1e-11 * scale)
    assert ref["run_vdwl"] == pytest.approx(energy, rel=1e-9)
    np.testing.assert_allclose(rows(ref["run_stress"])[0], virial, rtol=1e-9,
                               atol=1e-11 * np.abs(virial).max())


def bond_coeffs(block):
    """{type: (K, D0, Z, Dbreak)} from the bond_coeff lines of a case (Dbreak inf if none)."""
    coeffs = {}
    for line in block.strip().splitlines():
        words = line.split()
        K, D0, Z = map(float, words[1:4])
        extra = dict(zip(words[4::2], words[5::2]))
        assert set(extra) <= {"break"}, f"the oracle knows K D0 Z [break Dbreak], not {extra}"
        coeffs[int(words[0])] = (K, D0, Z, float(extra.get("break", "inf")))
    return coeffs


def bond_forces(box, x, v, bonds, coeffs):
    """F = K (D - D0) + Z dD/dt along n = (x_a - x_b)/D, force -F n on a and +F n on b,
    U = K (D - D0)^2 / 2 (doc/bond_meso_visco_elastic.rst); the bond virial; the longest
    stretch over Dbreak (a case whose bond would break is beyond this oracle)."""
    length = box[:, 1] - box[:, 0]
    f = np.zeros_like(x)
    energy, virial, worst = 0.0, np.zeros(6), -np.inf
    for t, a, b in bonds:
        K, D0, Z, Dbreak = coeffs[t]
        d = x[a] - x[b]
        d -= length * np.round(d / length)
        r = np.linalg.norm(d)
        n = d / r
        F = K * (r - D0) + Z * np.dot(v[a] - v[b], n)
        energy += 0.5 * K * (r - D0) ** 2
        f[a] -= F * n
        f[b] += F * n
        virial += -F / r * np.array([d[0] * d[0], d[1] * d[1], d[2] * d[2],
                                     d[0] * d[1], d[0] * d[2], d[1] * d[2]])
        worst = max(worst, r / Dbreak)
    return f, energy, virial, worst


@pytest.mark.parametrize("case", BOND_CASES, ids=[c.stem for c in BOND_CASES])
def test_bond_tester_reference_matches_the_law(case):
    ref = yaml.safe_load(case.read_text())
    for key in ("init_forces", "run_forces", "init_energy", "run_energy", "init_stress",
                "run_stress"):
        assert key in ref, f"{case.name} has no {key}: regenerate it with test_bond_style -g"
    box, types, mass, x, v, _ = read_fourmol()
    bonds = typed_bonds()
    coeffs = bond_coeffs(ref["bond_coeff"])
    np.testing.assert_allclose([float(w) for w in ref["equilibrium"].split()[1:]],
                               [coeffs[t][1] for t in sorted(coeffs)], rtol=1e-12)

    f, energy, virial, worst = bond_forces(box, x, v, bonds, coeffs)
    scale = np.abs(f).max()
    assert scale > 1.0, "the case must exercise the law"
    assert worst < 1.0
    np.testing.assert_allclose(rows(ref["init_forces"])[:, 1:], f, rtol=1e-10, atol=1e-12 * scale)
    assert ref["init_energy"] == pytest.approx(energy, rel=1e-10)
    np.testing.assert_allclose(rows(ref["init_stress"])[0], virial, rtol=1e-10,
                               atol=1e-12 * np.abs(virial).max())

    x, v, (f, energy, virial, worst) = velocity_verlet(
        x, v, mass, lambda x, v: bond_forces(box, x, v, bonds, coeffs), 4, fourmol_timestep())
    assert worst < 1.0
    np.testing.assert_allclose(rows(ref["run_forces"])[:, 1:], f, rtol=1e-9, atol=1e-11 * scale)
    assert ref["run_energy"] == pytest.approx(energy, rel=1e-9)
    np.testing.assert_allclose(rows(ref["run_stress"])[0], virial, rtol=1e-9,
                               atol=1e-11 * np.abs(virial).max())


def test_meso_nve_follows_lammps_own_nve_reference():
    """No force of the fix tester's set-up (lj/cut, harmonic bonds and angles) depends on
    velocity, so fix meso/nve must give fix nve's trajectory: LAMMPS's own reference for it."""
    ours = yaml.safe_load((CASE_DIR / "fix-timestep-meso_nve.yaml").read_text())
    theirs = yaml.safe_load((TESTER_INPUTS / "fix-timestep-nve.yaml").read_text())
    assert ours["post_commands"].replace("meso/nve", "nve") == theirs["post_commands"]
    for key in ("run_pos", "run_vel"):
        a, b = rows(ours[key]), rows(theirs[key])
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14)
        assert np.abs(b[:, 1:]).max() > 0


def ground_contacts(box, x, group, plane_y, spacing, law):
    """The ground of fix meso/ground (axis y, square lattice at the integer multiples of
    `spacing` in x and z, periodic box lengths that are multiples of it) acting on the atoms of
    `group` through an elastic law: energy, force on the ground, contacts, virial (as a floor of
    frozen atoms would have it: the pair virial of each atom-point contact)."""
    cut = max(p[4] for p in law)
    energy, on_ground, contacts, virial = 0.0, np.zeros(3), 0, np.zeros(6)
    for i in group:
        lo = np.floor((x[i, [0, 2]] - cut) / spacing).astype(int)
        hi = np.ceil((x[i, [0, 2]] + cut) / spacing).astype(int)
        for a in range(lo[0], hi[0] + 1):
            for b in range(lo[1], hi[1] + 1):
                d = x[i] - np.array([a * spacing, plane_y, b * spacing])
                r = np.linalg.norm(d)
                if r >= cut:
                    continue
                F = reference_force(law, r)
                contacts += 1
                energy += reference_energy(law, r)
                on_ground += F * d / r
                virial += -F / r * np.array([d[0] * d[0], d[1] * d[1], d[2] * d[2],
                                             d[0] * d[1], d[0] * d[2], d[1] * d[2]])
    return energy, on_ground, contacts, virial


def test_meso_ground_reference_matches_the_law():
    ref = yaml.safe_load((CASE_DIR / "fix-timestep-meso_ground.yaml").read_text())
    for key in ("run_pos", "global_scalar", "global_vector", "run_stress"):
        assert key in ref, f"fix-timestep-meso_ground.yaml has no {key}: regenerate it"
    words = next(l for l in ref["post_commands"].splitlines() if "meso/ground" in l).split()
    assert words[3:5] == ["meso/ground", "y"] and len(words) == 11, words
    plane_y, spacing = float(words[5]), float(words[6])
    K, De, Z, Dv = map(float, words[7:11])
    assert Z == 0 and Dv == 0, "the final positions fix only an elastic ground's values"
    box, types, _, _, _, _ = read_fourmol()
    length = box[[0, 2], 1] - box[[0, 2], 0]
    assert np.allclose(np.round(length / spacing) * spacing, length)
    # group solute = molecules 1 and 2 (in.fourmol's tester set-up), read from data.fourmol
    lines = (TESTER_INPUTS / "data.fourmol").read_text().splitlines()
    k = next(i for i, l in enumerate(lines) if l.split()[:1] == ["Atoms"]) + 2
    molecule = {}
    while lines[k].strip():
        w = lines[k].split()
        molecule[int(w[0])] = int(w[1])
        k += 1
    pos = rows(ref["run_pos"])
    group = [int(i) - 1 for i in pos[:, 0] if molecule[int(i)] in (1, 2)]
    x = pos[np.argsort(pos[:, 0]), 1:]
    energy, on_ground, contacts, virial = ground_contacts(box, x, group, plane_y, spacing,
                                                          four_parameter(K, De, Z, Dv))
    assert contacts >= 3, "the case must put atoms on the ground"
    assert ref["global_scalar"] == pytest.approx(energy, rel=1e-9)
    vector = [float(w) for w in str(ref["global_vector"]).split()]
    np.testing.assert_allclose(vector[1:4], on_ground, rtol=1e-9, atol=1e-11 * np.abs(on_ground).max())
    assert vector[4] == contacts
    np.testing.assert_allclose(rows(ref["run_stress"])[0], virial, rtol=1e-9,
                               atol=1e-11 * np.abs(virial).max())


def test_every_case_the_issue_names_is_there():
    names = {c.stem.removeprefix("mol-pair-meso_") for c in CASES}
    assert {"ip1", "ip3", "ip5_rs4", "lj_linearised", "two_kinds_mixed"} <= names
    assert {c.stem for c in SPHERE_CASES} == {"atomic-pair-meso_size_radius"}
    assert {c.stem for c in BOND_CASES} == {"bond-meso_elastic", "bond-meso_viscous_breakable"}
    assert {c.stem for c in CASE_DIR.glob("fix-timestep-meso_*.yaml")} == {
        "fix-timestep-meso_nve", "fix-timestep-meso_ground"}
