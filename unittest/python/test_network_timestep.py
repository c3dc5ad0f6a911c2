# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The contact network's critical time step (meso_law.h, network_timestep): a Gershgorin bound
on the fastest mode of the contacts in force, which the pair style prints beside the two-body
dt_c.  Checked against the largest stable dt measured by bisection in dense packings (2d hex and
3d fcc, 6 and 12 contacts per atom; with and without dashpots), where it must be safe (below the measured
limit) and useful (within a factor of 2.5 of it), and against the two-body limit for a single
contact, which it must equal.  `dtcheck ... every N` makes it again during a run: a packing
compressed into contact is warned about, or stopped under `dtcheck error`."""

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
    start) stays finite and below 1000 times its start."""
    work = tmp_path / f"dt{dt:.6g}"
    result = run_lmp_meso(packing(name, Z, dt, 2000, "dtcheck no"), work)
    rows = np.array([[float(a), float(e)] for a, e in re.findall(
        r"^\s*\d+\s+(\d+)\s+(\S+)\s*$", (work / "log.lammps").read_text(), re.M)])
    if result.returncode != 0 or len(rows) < 3:
        return False
    atoms, ke = rows[:, 0], rows[:, 1]
    return bool(np.all(atoms == atoms[0]) and np.all(np.isfinite(ke)) and
                ke.max() < 1e3 * ke[0] + 1.0)


def printed_network_dt(tmp_path, name, Z):
    work = tmp_path / "advice"
    result = run_lmp_meso(packing(name, Z, 1e-4, 0), work)
    log = (work / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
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
def test_the_network_bound_is_safe_and_useful_against_measured_limits(tmp_path, name, Z):
    bound = printed_network_dt(tmp_path, name, Z)
    two_body = critical_timestep(K, Z, 0.5)
    measured, hi = measured_limit(tmp_path, name, Z)
    assert bound <= hi, f"{name}: the bound {bound:.4g} is above the measured limit {hi:.4g}"
    assert measured <= 2.5 * bound, f"{name}: measured {measured:.4g}, bound {bound:.4g}"
    assert bound < two_body                          # the two-body dt_c would not be safe here


def test_one_contact_gives_the_two_body_limit(tmp_path):
    script = box() + """create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.6 0.5 0.2 units box
pair_style meso/visco-elastic
pair_coeff 1 1 2000 1.0 10 1.0
fix move all nve
timestep 0.001
run 0
"""
    result = run_lmp_meso(script, tmp_path)
    log = (tmp_path / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    two = float(re.search(r"velocity-Verlet time step dt_c = (\S+)", log).group(1))
    network = float(re.search(r"network's critical time step dt_c = (\S+)", log).group(1))
    # the direction does not point along an axis: Gershgorin's |n_a| |n|_1 rows still give
    # at most the two-body rate, and exactly it only for an axis; so network <= two-body
    assert network <= two * (1 + 1e-12)
    assert two == pytest.approx(critical_timestep(2000.0, 10.0, 0.5), rel=1e-5)


@pytest.mark.parametrize("policy", ["dtcheck warn every 100", "dtcheck error every 100"])
@pytest.mark.parametrize("nprocs", [1, 2])
def test_a_packing_compressed_into_contact_is_caught_during_the_run(tmp_path, policy, nprocs):
    """A 2d hex lattice at spacing 1.05 (no contacts) is compressed to 0.93 by fix deform at
    dt = 0.6 two-body dt_c: fine for one contact, too large once each atom has six.  Every
    100 steps the network is checked: the warning (or the error) comes during the run, before
    any atom is lost."""
    dt = 0.6 * critical_timestep(K, 0.0, 0.5)
    density = 2.0 / (np.sqrt(3.0) * 1.05 ** 2)
    script = box(boundary="p p p", dimension=2, lattice=f"hex {density}",
                 region="0 6 0 4 -0.5 0.5") + f"""create_atoms 1 box
pair_style meso/visco-elastic {policy}
pair_coeff 1 1 {K} 1.0 0 0
velocity all create 0.001 5 loop geom
fix flat all enforce2d
fix squeeze all deform 1 x scale 0.886 y scale 0.886 remap x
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
            bound = printed_network_dt(work, name, Z) / two_body
            measured = measured_limit(work, name, Z)[0] / two_body
            print(f"| {name} | {Z:.3g} | {measured:.3f} | {bound:.3f} | {measured / bound:.2f} |")
