# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The contact network's critical time step (meso_law.h, network_timestep): the fastest mode of
the contacts in force (Lanczos on the mass-scaled stiffness and damping matrices), which the
pair style prints beside the two-body dt_c.  Checked against the eigenvalues of the same
matrices assembled here from the atoms' positions, radii and masses with numpy (a polydisperse
packing with a frozen wall, on 1 and 2 ranks); against the largest stable dt measured by
bisection in dense packings (2d hex and 3d fcc, 6 and 12 contacts per atom; with and without
dashpots), which it must match; and against the two-body limit for a single contact, which it
must equal.  `dtcheck ... every N` makes it again during a run: a packing compressed into
contact is warned about, or stopped under `dtcheck error`.  The two-body advice leaves out the
pairs that cannot move: two frozen types, or types that neigh_modify exclude separates."""

import re

import numpy as np
import pytest

from conftest import box, run_lmp_meso
from meso_luciani.timestep import critical_timestep

K = 2000.0
Z_DAMPED = 0.3 * 2.0 * np.sqrt(K * 0.5)      # a two-body damping ratio of 0.3
PACKINGS = {  # dimension, lattice, reduced density for a spacing of 0.95 (De = 1)
    "2d hex": (2, "hex", 2.0 / (np.sqrt(3.0) * 0.95 ** 2)),
    "3d fcc": (3, "fcc", 4.0 / (0.95 * np.sqrt(2.0)) ** 3),
}
# No square or simple cubic packing: compressed, a lattice of repulsive springs on it buckles,
# a physical instability at every dt, which no time step cures.
CASES = [("2d hex", 0.0), ("2d hex", Z_DAMPED), ("3d fcc", 0.0), ("3d fcc", Z_DAMPED)]


def packing(name, Z, dt, steps, policy="dtcheck warn"):
    dim, lattice, density = PACKINGS[name]
    return box(boundary="p p p", dimension=dim, lattice=f"{lattice} {density}",
               region=f"0 4 0 4 {'0 4' if dim == 3 else '-0.5 0.5'}") + f"""create_atoms 1 box
pair_style meso/visco-elastic {policy}
pair_coeff 1 1 {K} 1.0 {Z} 1.0
velocity all create 0.001 5 loop geom
{'fix flat all enforce2d' if dim == 2 else ''}
fix move all nve
compute ke all ke
thermo_style custom step atoms c_ke
thermo_modify lost ignore norm no
thermo 100
timestep {dt}
run {steps}
"""


def stable(tmp_path, name, Z, dt):
    """Stable: over 2000 steps no atom is lost, and the kinetic energy (1e-3 per atom to
    start) stays finite and below 10 times its start.  (A loose ceiling passes runs past the
    linear limit: the growing mode opens the contacts it grows in, and with dashpots it then
    saturates instead of running away.)"""
    work = tmp_path / f"dt{dt:.6g}"
    result = run_lmp_meso(packing(name, Z, dt, 2000, "dtcheck no"), work)
    rows = np.array([[float(a), float(e)] for a, e in re.findall(
        r"^\s*\d+\s+(\d+)\s+(\S+)\s*$", (work / "log.lammps").read_text(), re.M)])
    if result.returncode != 0 or len(rows) < 3:
        return False
    atoms, ke = rows[:, 0], rows[:, 1]
    return bool(np.all(atoms == atoms[0]) and np.all(np.isfinite(ke)) and
                ke.max() < 10.0 * ke[0])


def advice_log(script, workdir, nprocs=1):
    """The log of a run that must succeed."""
    result = run_lmp_meso(script, workdir, nprocs=nprocs)
    log = (workdir / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    return log


def printed_network_dt(tmp_path, name, Z):
    work = tmp_path / "advice"
    log = advice_log(packing(name, Z, 1e-4, 0), work)
    return float(re.search(r"contact network's critical time step dt_c = (\S+)", log).group(1))


def measured_limit(tmp_path, name, Z):
    """The largest stable dt, bisected to within 0.2% of the two-body dt_c: (stable, not)."""
    two_body = critical_timestep(K, Z, 0.5)
    lo, hi = 0.05 * two_body, 1.2 * two_body
    assert stable(tmp_path, name, Z, lo) and not stable(tmp_path, name, Z, hi)
    for _ in range(9):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(tmp_path, name, Z, mid) else (lo, mid)
    return lo, hi


@pytest.mark.parametrize("name,Z", CASES, ids=[f"{n}-Z{z:.3g}" for n, z in CASES])
def test_the_network_limit_is_the_measured_limit(tmp_path, name, Z):
    """Safe (not above the bisected limit's unstable end) and within 2% of it; a Gershgorin
    bound (1.27 - 2.19 times lower in these packings) or the two-body dt_c fails it."""
    estimate = printed_network_dt(tmp_path, name, Z)
    measured, hi = measured_limit(tmp_path, name, Z)
    assert estimate <= hi, f"{name}: the estimate {estimate:.4g} is above the measured {hi:.4g}"
    assert measured <= 1.02 * estimate, f"{name}: measured {measured:.4g}, estimate {estimate:.4g}"


def polydisperse_packing(Z_wall, policy="dtcheck warn"):
    """Grains (type 1) of diameters 0.8 - 1.2 and frozen obstacles (type 2, about 15%) on a
    jittered simple cubic lattice of spacing 0.95 in a periodic box, in contact where their
    radii reach, thresholds ratios of R_i + R_j; the dashpots reach further than the springs,
    so the damping is not in proportion to the stiffness."""
    return box(ntypes=2, boundary="p p p", atom_style="sphere", lattice=f"sc {0.95 ** -3}",
               region="0 5 0 5 0 5") + f"""create_atoms 1 box
set type 1 type/fraction 2 0.15 4713
displace_atoms all random 0.12 0.12 0.12 4711 units box
variable d atom 0.8+0.4*random(0,1,91)
set group all diameter v_d
set group all density 1.0
group grains type 1
pair_style meso/visco-elastic size radius {policy}
pair_coeff * * 2000 1.0 10 1.15
pair_coeff 1 2 5000 1.0 {Z_wall} 1.15
fix move grains nve
write_dump all custom atoms.txt id type x y z radius mass modify sort id
timestep 1e-4
run 0
"""


def assembled_network_dt(atoms, box_length, De, Dv, K, Z, dims=3):
    """dt_c of the linearised network built here: the stiffness and damping matrices over the
    grains' coordinates (frozen obstacles are fixed ends), scaled by M^-1/2, their largest
    eigenvalues (numpy), and the two-body criterion with mu = 1."""
    ids, types, x, radius, mass = atoms
    moving = np.flatnonzero(types == 1)
    slot = {a: k for k, a in enumerate(moving)}
    size = dims * len(moving)
    S, C = np.zeros((size, size)), np.zeros((size, size))
    for i in range(len(ids)):
        for j in range(i + 1, len(ids)):
            if types[i] == 2 and types[j] == 2:
                continue
            d = x[i] - x[j]
            d -= box_length * np.round(d / box_length)
            r = np.linalg.norm(d)
            s = radius[i] + radius[j]
            pair = tuple(sorted((types[i], types[j])))
            n = d[:dims] / r
            block = np.outer(n, n)
            for matrix, slope, reach in ((S, K[pair], De), (C, Z[pair], Dv)):
                if r >= reach * s or slope == 0.0:
                    continue
                for a, b, sign in ((i, i, 1), (j, j, 1), (i, j, -1), (j, i, -1)):
                    if a in slot and b in slot:
                        ra, rb = dims * slot[a], dims * slot[b]
                        matrix[ra:ra + dims, rb:rb + dims] += sign * slope * block
    scale = 1.0 / np.sqrt(np.repeat(mass[moving], dims))
    lam = [np.linalg.eigvalsh(scale[:, None] * M * scale[None, :])[-1] for M in (S, C)]
    return critical_timestep(lam[0], lam[1], 1.0)


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("Z_wall", [0.0, 30.0])
def test_the_printed_limit_is_that_of_the_assembled_network(tmp_path, nprocs, Z_wall):
    """The printed network dt_c equals, to the Lanczos tolerance (1e-3 in the eigenvalue) and
    never above, the one computed from the eigenvalues of the matrices assembled here.
    Counting a frozen obstacle as a moving atom, dropping the damping, a wrong mass scaling or
    the Gershgorin bound each fail it."""
    log = advice_log(polydisperse_packing(Z_wall), tmp_path, nprocs=nprocs)
    lines = (tmp_path / "atoms.txt").read_text().splitlines()
    box_length = np.ptp([float(v) for v in lines[5].split()])
    rows = np.loadtxt(lines[9:])
    atoms = (rows[:, 0], rows[:, 1].astype(int), rows[:, 2:5], rows[:, 5], rows[:, 6])
    assert len(rows) == 125 and 5 < np.sum(rows[:, 1] == 2) < 40
    assert np.ptp(rows[:, 6]) > 0.5 * rows[:, 6].min()
    printed = float(re.search(r"contact network's critical time step dt_c = (\S+)", log).group(1))
    expected = assembled_network_dt(atoms, box_length, 1.0, 1.15,
                                    {(1, 1): 2000.0, (1, 2): 5000.0},
                                    {(1, 1): 10.0, (1, 2): Z_wall})
    assert printed <= expected * (1 + 1e-5)
    assert printed == pytest.approx(expected, rel=1e-3)


def test_frozen_and_excluded_pairs_set_no_two_body_limit(tmp_path):
    """Type 2 is a wall no integrator moves (fix move turns it) and type 3 grains that
    neigh_modify exclude keeps apart: the stiff 2-2 and 3-3 pairs, which the old advice named,
    set no limit; the grain against the wall has the grain's own mass, not a reduced mass."""
    script = box(ntypes=3) + """create_atoms 1 single 0 0 0 units box
create_atoms 2 single 0.9 0 0 units box
create_atoms 2 single 0.9 2 0 units box
create_atoms 3 single -3 0 0 units box
create_atoms 3 single -3 2 0 units box
mass 1 2.0
pair_style meso/visco-elastic
pair_coeff * * 2000 1.0 0 0
pair_coeff 1 2 8000 1.0 0 0
pair_coeff 2 2 1e6 1.0 0 0
pair_coeff 3 3 1e6 1.0 0 0
neigh_modify exclude type 3 3
group wall type 2
group grains type 1 3
fix turn wall move rotate 0 0 0 0 0 1 100
fix move grains nve
timestep 0.001
run 0
"""
    log = advice_log(script, tmp_path)
    line = re.search(r"velocity-Verlet time step dt_c = (\S+) \((.*)\)", log)
    assert float(line.group(1)) == pytest.approx(critical_timestep(8000.0, 0.0, 2.0), rel=1e-5)
    assert line.group(2).startswith("types 1 2:") and "against type 2, which no integrator" \
        in line.group(2), line.group(0)


def test_one_contact_gives_the_two_body_limit(tmp_path):
    script = box() + """create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.6 0.5 0.2 units box
pair_style meso/visco-elastic
pair_coeff 1 1 2000 1.0 10 1.0
fix move all nve
timestep 0.001
run 0
"""
    log = advice_log(script, tmp_path)
    two = float(re.search(r"velocity-Verlet time step dt_c = (\S+)", log).group(1))
    network = float(re.search(r"network's critical time step dt_c = (\S+)", log).group(1))
    # one contact, in any direction: the network's one mode is the two-body one
    assert network == pytest.approx(two, rel=1e-5)
    assert two == pytest.approx(critical_timestep(2000.0, 10.0, 0.5), rel=1e-5)


@pytest.mark.parametrize("policy", ["dtcheck warn every 20", "dtcheck error every 20"])
@pytest.mark.parametrize("nprocs", [1, 2])
def test_a_packing_compressed_into_contact_is_caught_during_the_run(tmp_path, policy, nprocs):
    """A 3d fcc lattice at spacing 1.05 (no contacts) is compressed to 0.93 by fix deform at
    dt = 0.55 two-body dt_c: fine for one contact (and below the gas's many-collision limit
    of 0.6), too large once each atom has twelve (the measured limit is 0.51).  Every 20
    steps the network is checked: the warning (or the error) comes during the run, before any
    atom is lost."""
    dt = 0.55 * critical_timestep(K, 0.0, 0.5)
    density = 4.0 / (1.05 * np.sqrt(2.0)) ** 3
    script = box(boundary="p p p", lattice=f"fcc {density}", region="0 3 0 3 0 3") + \
        f"""create_atoms 1 box
pair_style meso/visco-elastic {policy}
pair_coeff 1 1 {K} 1.0 0 0
neigh_modify delay 0 every 1 check yes
velocity all create 0.001 5 loop geom
fix squeeze all deform 1 x scale 0.886 y scale 0.886 z scale 0.886 remap x
fix move all nve
thermo 100
thermo_modify lost warn
timestep {dt}
run 3000
"""
    result = run_lmp_meso(script, tmp_path, nprocs=nprocs)
    log = (tmp_path / "log.lammps").read_text()
    out = log + result.stdout + result.stderr
    assert "pair_style meso/visco-elastic: no contacts now" in log    # at setup
    caught = re.search(r"(WARNING|ERROR).*pair_style meso/visco-elastic \(step (\d+)\): dt = \S+ "
                       r"is (\S+) dt_c, above (the error threshold )?1\b", out)
    assert caught, out[-3000:]
    lost = re.search(r"Lost atoms", out)
    assert not lost or out.index(lost.group(0)) > out.index(caught.group(0))
    if "error" in policy:
        assert result.returncode != 0 and caught.group(1) == "ERROR"


if __name__ == "__main__":
    # The table of doc/pair_meso_visco_elastic.rst: PYTHONPATH=python:unittest/python
    # /usr/bin/python3 unittest/python/test_network_timestep.py   (about a minute)
    import pathlib
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        for name, Z in CASES:
            work = pathlib.Path(tmp) / f"{name}-{Z:.3g}".replace(" ", "")
            work.mkdir()
            two_body = critical_timestep(K, Z, 0.5)
            estimate = printed_network_dt(work, name, Z) / two_body
            measured = measured_limit(work, name, Z)[0] / two_body
            print(f"| {name} | {Z:.3g} | {measured:.3f} | {estimate:.3f} | {measured / estimate:.3f} |")
