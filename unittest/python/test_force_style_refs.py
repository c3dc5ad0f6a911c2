"""The reference values of our YAML cases for LAMMPS's force-style tester
(unittest/force-styles/mol-pair-meso_*.yaml), checked against the law written again here.

The tester's generator (`test_pair_style FILE -g OUT`) printed those values from our pair style;
on its own that would only prove that the code agrees with itself.  This test recomputes them
from the tester's input (in.fourmol and data.fourmol of the LAMMPS source tree) with the
reference law of conftest.py: the energy, the virial and the forces of the first step, and,
after four velocity-Verlet steps integrated here in numpy, those of the last step.
"""

import os
import pathlib
import re

import numpy as np
import pytest
import yaml

from conftest import ROOT, four_parameter, reference_energy, reference_force

CASES = sorted((ROOT / "unittest" / "force-styles").glob("mol-pair-meso_*.yaml"))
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


def parse_law(words):
    """pieces (conftest form) from the words of a pair_coeff after I J."""
    if words[0] not in ("elastic", "viscous"):
        return four_parameter(*map(float, words))
    pieces, k = [], 0
    while k < len(words):
        n = 4 if words[k] == "elastic" else 3
        pieces.append((words[k], *map(float, words[k + 1:k + 1 + n])))
        k += 1 + n
    return pieces


def laws_by_type_pair(pair_coeff, ntypes):
    """Explicit pairs as given (later lines win), the rest mixed as documented: K and Z
    geometric, De and Dv arithmetic."""
    given, four = {}, {}
    for line in pair_coeff.strip().splitlines():
        words = line.split()
        ti = range(1, ntypes + 1) if words[0] == "*" else [int(words[0])]
        tj = range(1, ntypes + 1) if words[1] == "*" else [int(words[1])]
        for i in ti:
            for j in tj:
                key = (min(i, j), max(i, j))
                given[key] = parse_law(words[2:])
                four[key] = [float(w) for w in words[2:]] if words[2] not in ("elastic", "viscous") else None
    laws = {}
    for i in range(1, ntypes + 1):
        for j in range(i, ntypes + 1):
            if (i, j) in given:
                laws[(i, j)] = laws[(j, i)] = given[(i, j)]
                continue
            (Ki, Dei, Zi, Dvi), (Kj, Dej, Zj, Dvj) = four[(i, i)], four[(j, j)]
            laws[(i, j)] = laws[(j, i)] = four_parameter(np.sqrt(Ki * Kj), (Dei + Dej) / 2,
                                                         np.sqrt(Zi * Zj), (Dvi + Dvj) / 2)
    return laws


def pair_forces(box, types, x, v, laws, special):
    """Forces, energy and the pair virial (xx yy zz xy xz yz) with minimum images."""
    length = box[:, 1] - box[:, 0]
    natoms = len(x)
    f = np.zeros_like(x)
    energy, virial = 0.0, np.zeros(6)
    for i in range(natoms):
        for j in range(i + 1, natoms):
            d = x[i] - x[j]
            d -= length * np.round(d / length)
            r = np.linalg.norm(d)
            n = d / r
            law = laws[(types[i], types[j])]
            s = special[i, j]
            F = s * reference_force(law, r, np.dot(v[i] - v[j], n))
            energy += s * reference_energy(law, r)
            f[i] -= F * n
            f[j] += F * n
            fpair = -F / r
            virial += fpair * np.array([d[0] * d[0], d[1] * d[1], d[2] * d[2],
                                        d[0] * d[1], d[0] * d[2], d[1] * d[2]])
    return f, energy, virial


def rows(block):
    return np.array([[float(w) for w in line.split()] for line in block.strip().splitlines()])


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

    # The tester's run: fix nve, timestep 0.1 fs, 4 steps; the viscous forces see the
    # half-step velocities, as in LAMMPS's Verlet.
    dt = float(re.search(r"^timestep\s+(\S+)", (TESTER_INPUTS / "in.fourmol").read_text(),
                         re.M).group(1))
    kick = 0.5 * dt * FTM2V / mass[:, None]
    for _ in range(4):
        v = v + kick * f
        x = x + dt * v
        f, energy, virial = pair_forces(box, types, x, v, laws, special)
        v = v + kick * f
    np.testing.assert_allclose(rows(ref["run_forces"])[:, 1:], f, rtol=1e-9, atol=1e-11 * scale)
    assert ref["run_vdwl"] == pytest.approx(energy, rel=1e-9)
    np.testing.assert_allclose(rows(ref["run_stress"])[0], virial, rtol=1e-9,
                               atol=1e-11 * np.abs(virial).max())


def test_every_case_the_issue_names_is_there():
    names = {c.stem.removeprefix("mol-pair-meso_") for c in CASES}
    assert {"ip1", "ip3", "ip5_rs4", "lj_linearised", "two_kinds_mixed"} <= names
