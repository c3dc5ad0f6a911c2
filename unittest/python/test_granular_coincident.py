# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Against LAMMPS's own gran/hooke, and coincident particles."""

import numpy as np
import pytest

from conftest import gathered, open_lammps, read_dump, run_lmp_meso

RADIUS = 0.5
KN, GAMMA_N = 200.0, 10.0
MASS = 1.0


def packing_script(pair_lines, seed=11, n=200, size=6.0):
    """An equal-mass, overlapping packing of spheres in a periodic box, integrated with fix nve."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, size, (n, 3))
    v = rng.normal(0, 0.5, (n, 3))
    atoms = "\n".join(f"create_atoms 1 single {p[0]!r} {p[1]!r} {p[2]!r} units box" for p in x)
    vels = "\n".join(f"set atom {k + 1} vx {w[0]!r} vy {w[1]!r} vz {w[2]!r}"
                     for k, w in enumerate(v))
    density = MASS / (4.0 / 3.0 * np.pi * RADIUS ** 3)
    return f"""
units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 {size} 0 {size} 0 {size}
create_box 1 box
{atoms}
set type 1 diameter {2 * RADIUS}
set type 1 density {density!r}
{vels}
{pair_lines}
neigh_modify delay 0 every 1 check yes
fix move all nve
timestep 0.001
"""


def granular_state(pair_lines, steps):
    lmp = open_lammps()
    lmp.commands_string(packing_script(pair_lines))
    lmp.command("run 0")
    f0 = gathered(lmp, "f")
    lmp.command(f"run {steps}")
    x1 = gathered(lmp, "x")
    v1 = gathered(lmp, "v")
    lmp.close()
    return f0, x1, v1


# LAMMPS's two granular styles with a linear normal spring, normal damping proportional to the
# effective mass and no tangential force: gran/hooke, and pair_style granular (hooke normal
# model, mass_velocity damping, linear_nohistory tangential with mu = 0).
GRANULAR_PEERS = {
    "gran/hooke": f"pair_style gran/hooke {KN} 0 {GAMMA_N} 0 0 0\npair_coeff * *",
    "granular": f"pair_style granular\npair_coeff * * hooke {KN} {GAMMA_N} "
                "tangential linear_nohistory 0 0 damping mass_velocity",
}


@pytest.mark.parametrize("peer", sorted(GRANULAR_PEERS))
def test_ip3_reproduces_lammps_granular_styles(peer):
    meff = MASS * MASS / (MASS + MASS)
    ours = granular_state(f"pair_style meso/visco-elastic\n"
                          f"pair_coeff 1 1 {KN} {2 * RADIUS} {meff * GAMMA_N} {2 * RADIUS}", 300)
    theirs = granular_state(GRANULAR_PEERS[peer], 300)
    assert np.abs(theirs[0]).max() > 10.0, "the packing must have contacts for this to mean anything"
    np.testing.assert_allclose(ours[0], theirs[0], atol=1e-10)
    np.testing.assert_allclose(ours[1], theirs[1], atol=1e-8)
    np.testing.assert_allclose(ours[2], theirs[2], atol=1e-7)


def coincident_script(dimension):
    z = "0.0" if dimension == 2 else "0.3"
    return f"""
units lj
dimension {dimension}
atom_style atomic
atom_modify map array
boundary p p {"p" if dimension == 2 else "p"}
comm_modify vel yes
region box block -3 3 -3 3 {"-0.5 0.5" if dimension == 2 else "-3 3"}
create_box 1 box
create_atoms 1 single 0.1 0.2 {z} units box
create_atoms 1 single 0.1 0.2 {z} units box
create_atoms 1 single 1.5 -1.0 {z} units box
create_atoms 1 single 1.5 -1.0 {z} units box
mass 1 1.0
pair_style meso/visco-elastic
pair_coeff 1 1 30 1.0 2.0 1.0
fix move all nve
{"fix flat all enforce2d" if dimension == 2 else ""}
timestep 0.002
"""


@pytest.mark.parametrize("dimension", [2, 3])
def test_coincident_particles_separate_symmetrically(lmp, dimension):
    lmp.commands_string(coincident_script(dimension))
    x0 = gathered(lmp, "x")
    lmp.command("run 0")
    f = gathered(lmp, "f")
    assert np.isfinite(f).all()
    for a, b in ((0, 1), (2, 3)):
        np.testing.assert_allclose(f[a], -f[b], atol=1e-14)
        # Full compression: |F| = K * De, along a unit direction.
        assert np.linalg.norm(f[a]) == pytest.approx(30.0, rel=1e-12)
    # Different pairs separate along different directions.
    assert abs(np.dot(f[0], f[2])) < 0.999 * 30.0 ** 2
    if dimension == 2:
        assert np.all(f[:, 2] == 0.0)
    lmp.command("run 200")
    x = gathered(lmp, "x")
    assert np.isfinite(x).all()
    for a, b in ((0, 1), (2, 3)):
        # Mirror images about the unchanged centre of the pair, now apart.
        np.testing.assert_allclose(x[a] + x[b], x0[a] + x0[b], atol=1e-12)
        assert np.linalg.norm(x[a] - x[b]) > 0.5


def test_coincident_forces_do_not_depend_on_the_rank_count(tmp_path):
    frames = {}
    for nprocs in (1, 2):
        script = coincident_script(3).replace("create_atoms 1 single 0.1 0.2 0.3",
                                              "create_atoms 1 single 0.0 0.2 0.3") + """
dump forces all custom 1 dump.lammpstrj id fx fy fz
dump_modify forces format float %.17g
run 0
"""
        result = run_lmp_meso(script, tmp_path / f"np{nprocs}", nprocs=nprocs)
        assert result.returncode == 0, result.stdout[-2000:]
        frames[nprocs] = read_dump(tmp_path / f"np{nprocs}" / "dump.lammpstrj")[0]
    # Atoms 1 and 2 sit on x = 0, the boundary between the two ranks' subdomains.
    np.testing.assert_array_equal(frames[2], frames[1])
