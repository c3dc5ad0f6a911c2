# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""fix meso/ground against the same floor built from real frozen atoms, and its behaviour."""

import pathlib
import re

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY

from conftest import (gathered, open_lammps, read_dump, run_failing, run_lmp_meso, compute_scalar,
                      compute_vector, thermo_blocks)

GRAIN = "2000 1.0 0 0"              # IP1 between grains
GROUND = "2000 0.75 5.0 0.75"       # IP3 between a grain and a ground point


def lattice_points(dim, spacing, lattice, lo, hi, origin=(0.0, 0.0)):
    """Ground points inside [lo, hi) of the in-plane box, written independently of the fix."""
    pts = []
    if dim == 2:
        i0, i1 = int(np.floor((lo[0] - origin[0]) / spacing)) - 1, int(np.ceil((hi[0] - origin[0]) / spacing)) + 1
        for i in range(i0, i1 + 1):
            a = origin[0] + i * spacing
            if lo[0] <= a < hi[0]:
                pts.append((a,))
        return pts
    row = spacing * np.sqrt(3) / 2 if lattice == "hex" else spacing
    for j in range(int(np.floor((lo[1] - origin[1]) / row)) - 1, int(np.ceil((hi[1] - origin[1]) / row)) + 2):
        b = origin[1] + j * row
        shift = 0.5 * spacing if lattice == "hex" and j % 2 else 0.0
        for i in range(int(np.floor((lo[0] - origin[0]) / spacing)) - 2, int(np.ceil((hi[0] - origin[0]) / spacing)) + 2):
            a = origin[0] + shift + i * spacing
            if lo[0] <= a < hi[0] and lo[1] <= b < hi[1]:
                pts.append((a, b))
    return pts


def grains(dim, n, seed, width):
    """n grains on a jittered grid of spacing 1.05 (touching neighbours barely), above the plane."""
    rng = np.random.default_rng(seed)
    per_row = int(width / 1.05)
    out = []
    for k in range(n):
        a, b = k % per_row, k // per_row
        if dim == 2:
            out.append((0.3 + 1.05 * a, 0.7 + 1.05 * b, 0.0))
        else:
            out.append((0.3 + 1.05 * a, 0.3 + 1.05 * (b % per_row), 0.7 + 1.05 * (b // per_row)))
    jitter = rng.uniform(-0.05, 0.05, (n, 3))
    if dim == 2:
        jitter[:, 2] = 0.0
    return np.array(out) + jitter


def scene(dim, lattice, spacing, frozen, width=7.3, n=60, seed=1):
    """A small pile falling onto the ground; the ground is the fix, or frozen type-2 atoms."""
    axis = "y" if dim == 2 else "z"
    bound = "p f p" if dim == 2 else "p p f"
    zlo, zhi = (-0.5, 0.5) if dim == 2 else (-1.0, 8.0)
    ylo, yhi = (-1.0, 14.0) if dim == 2 else (0.0, width)
    lines = ["units lj", f"dimension {dim}", "atom_style atomic", "atom_modify map array",
             f"boundary {bound}", "comm_modify vel yes",
             f"region box block 0 {width} {ylo} {yhi} {zlo} {zhi}", "create_box 2 box"]
    for p in grains(dim, n, seed, width):
        lines.append(f"create_atoms 1 single {p[0]!r} {p[1]!r} {p[2]!r} units box")
    if frozen:
        lo, hi = ((0.0,), (width,)) if dim == 2 else ((0.0, 0.0), (width, width))
        for q in lattice_points(dim, spacing, lattice, lo, hi, origin=(0.13, 0.21)):
            pos = (q[0], 0.0, 0.0) if dim == 2 else (q[0], q[1], 0.0)
            lines.append(f"create_atoms 2 single {pos[0]!r} {pos[1]!r} {pos[2]!r} units box")
    lines += ["mass * 1.0", "group grains type 1", "group ground type 2",
              "pair_style meso/visco-elastic", f"pair_coeff 1 1 {GRAIN}", f"pair_coeff 2 2 {GRAIN}",
              f"pair_coeff 1 2 {GROUND}" if frozen else f"pair_coeff 1 2 {GRAIN}",
              "neigh_modify delay 0 every 1 check yes exclude type 2 2",
              "fix move grains nve", f"fix fall grains gravity 1.0 vector 0 {-1 if dim == 2 else 0} {0 if dim == 2 else -1}",
              "compute vir all pressure NULL virial"]
    if frozen:
        lines.append("compute gg grains group/group ground")
    else:
        lines.append(f"fix floor grains meso/ground {axis} 0.0 {spacing} {GROUND} lattice {lattice} "
                     f"origin 0.13 0.21")
        lines.append("fix_modify floor energy yes virial yes")
    if dim == 2:
        lines.append("fix flat all enforce2d")
    lines += ["timestep 0.001", "thermo_style custom step pe c_vir[1] c_vir[2] c_vir[3]"]
    return "\n".join(lines) + "\n"


CASES = [(2, "square", 0.4), (3, "square", 0.45), (3, "hex", 0.5)]


@pytest.mark.parametrize("dim,lattice,spacing", CASES)
def test_ground_equals_frozen_atoms(dim, lattice, spacing):
    results = {}
    for frozen in (False, True):
        lmp = open_lammps()
        lmp.commands_string(scene(dim, lattice, spacing, frozen))
        lmp.command("run 0")
        ngrain = 60
        state = {"f0": gathered(lmp, "f")[:ngrain], "pe0": compute_scalar(lmp, "thermo_pe"),
                 "vir0": compute_vector(lmp, "vir", 3)}
        if frozen:
            state["ground_energy"] = compute_scalar(lmp, "gg")
            state["ground_force"] = -compute_vector(lmp, "gg", 3)
        else:
            state["ground_energy"] = lmp.extract_fix("floor", 0, 0)
            state["ground_force"] = np.array([lmp.extract_fix("floor", 0, 1, k) for k in range(3)])
            state["contacts"] = lmp.extract_fix("floor", 0, 1, 3)
        lmp.command("run 500")
        state["x"] = gathered(lmp, "x")[:ngrain]
        state["f"] = gathered(lmp, "f")[:ngrain]
        if not frozen:
            state["dissipated"] = lmp.extract_fix("floor", 0, 1, 4)
        lmp.close()
        results[frozen] = state
    fix, ref = results[False], results[True]
    assert fix["contacts"] > 0 and np.abs(fix["f0"]).max() > 1.0
    np.testing.assert_allclose(fix["f0"], ref["f0"], atol=1e-9)
    assert fix["pe0"] == pytest.approx(ref["pe0"], abs=1e-9)
    assert fix["ground_energy"] == pytest.approx(ref["ground_energy"], abs=1e-9)
    np.testing.assert_allclose(fix["vir0"], ref["vir0"], atol=1e-9)
    np.testing.assert_allclose(fix["x"], ref["x"], atol=1e-8)
    np.testing.assert_allclose(fix["f"], ref["f"], atol=1e-6)
    assert fix["dissipated"] > 0.0


def test_ground_force_mpi_matches_serial(tmp_path):
    frames = {}
    for nprocs in (1, 2):
        script = scene(3, "hex", 0.5, frozen=False) + """
dump forces all custom 100 dump.lammpstrj id fx fy fz
dump_modify forces format float %.17g
run 200
"""
        result = run_lmp_meso(script, tmp_path / f"np{nprocs}", nprocs=nprocs)
        assert result.returncode == 0, result.stdout[-2000:]
        frames[nprocs] = read_dump(tmp_path / f"np{nprocs}" / "dump.lammpstrj")
    np.testing.assert_allclose(frames[2][0], frames[1][0], atol=1e-10)
    np.testing.assert_allclose(frames[2][200], frames[1][200], atol=1e-6)


BAD_BASE = """
units lj
atom_style atomic
boundary p p f
region box block 0 4 0 4 -1 4
create_box 1 box
create_atoms 1 single 1.0 1.0 0.6
mass * 1.0
pair_style meso/visco-elastic
pair_coeff 1 1 10 1.0 0 0
fix floor all meso/ground {args}
run 1
"""

BAD_GROUND = {
    "zero spacing": ("z 0 0 10 1.0 0 0", "SPACING must be > 0"),
    "negative spacing": ("z 0 -1 10 1.0 0 0", "SPACING must be > 0"),
    "unknown axis": ("w 0 0.5 10 1.0 0 0", "unknown AXIS 'w'"),
    "negative threshold": ("z 0 0.5 10 -1.0 0 0", "De must be >= 0"),
    "negative piece threshold": ("z 0 0.5 elastic 10 1 -1 1", "Dlo must be >= 0"),
    "too fine": ("z 0 0.001 10 1.0 0 0", "ground points (at most 10000)"),
    "no region": ("z 0 0.5 10 1.0 0 0 region nowhere", "region 'nowhere' does not exist"),
    "unknown lattice": ("z 0 0.5 10 1.0 0 0 lattice fcc", "unknown lattice 'fcc'"),
    "unknown keyword": ("z 0 0.5 10 1.0 0 0 belt 1 2", "unknown keyword 'belt'"),
    "few arguments": ("z 0", "expected 'fix ID group meso/ground"),
    "non-numeric": ("z zero 0.5 10 1.0 0 0", "expected a number for POS, got 'zero'"),
}


@pytest.mark.parametrize("case", sorted(BAD_GROUND))
def test_ground_bad_input_is_a_clear_error(tmp_path, case):
    args, expected = BAD_GROUND[case]
    stopped, out = run_failing(BAD_BASE.format(args=args), tmp_path)
    errors = [line for line in out.splitlines() if line.startswith("ERROR")]
    assert stopped and errors, out[-1500:]
    assert expected in errors[0], errors[0]


def test_ground_good_input_runs_without_ghost_velocities(tmp_path):
    """Z > 0 on the ground needs only the atoms' own velocities: no comm_modify vel yes."""
    result = run_lmp_meso(BAD_BASE.format(args="z 0 0.5 10 1.0 2.0 1.0 region box"), tmp_path)
    assert result.returncode == 0, result.stdout[-1500:]


def slide_distance(spacing, steps=6000, speed=1.0):
    """examples/ground-slide: how far a grain launched along the ground gets in `steps`."""
    import meso_luciani
    lmp = open_lammps()
    meso_luciani.run_scene(lmp, "ground-slide", spacing=spacing, steps=steps, speed=speed)
    travel = lmp.extract_variable("travel", None, 0)
    vx = lmp.extract_variable("vx", None, 0)
    lmp.close()
    return travel, vx


def test_friction_emerges_from_coarseness():
    """De = 0.75; launched at speed 1 for 6 time units (6 units of travel if nothing slows it)."""
    travel = {s: slide_distance(s) for s in (0.01, 0.2, 0.4, 0.9)}
    smooth_distance, smooth_speed = travel[0.01]
    # On a smooth ground (SPACING/De ~ 0.01) the grain keeps its tangential speed.
    assert smooth_speed == pytest.approx(1.0, rel=0.03)
    assert smooth_distance == pytest.approx(6.0, rel=0.03)
    # A coarser ground stops it sooner; at SPACING/De = 1.2 its first bumps send it back.
    assert travel[0.2][0] < smooth_distance
    assert travel[0.4][0] < 0.8 * travel[0.2][0]
    assert travel[0.9][0] < 0.5


def test_resting_particle_stays_in_its_dimple():
    """examples/ground-rest: the grain settles where four ground points hold it and stays."""
    import meso_luciani
    s = 0.6
    lmp = open_lammps()
    meso_luciani.run_scene(lmp, "ground-rest", spacing=s, steps=20000)
    settled = gathered(lmp, "x")[0]
    lmp.command("run 100000")
    final = gathered(lmp, "x")[0]
    # The per-atom array holds the ground's force on the grain: here it carries the weight.
    ground_force = np.array(lmp.numpy.extract_fix("floor", LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[0]
    lmp.close()
    np.testing.assert_allclose(ground_force, [0.0, 0.0, 1.0], atol=1e-9)
    np.testing.assert_allclose(final, settled, atol=1e-9)
    # The dimple is the centre of a lattice cell: origin + (i + 1/2) s in both directions.
    cell = (final[:2] - np.array([0.1, 0.2])) / s - 0.5
    np.testing.assert_allclose(cell, np.round(cell), atol=1e-6)
    # Four points at distance sqrt(2) s / 2 in-plane; each carries a quarter of the weight.
    rho = np.sqrt(2) * s / 2
    D = np.hypot(rho, final[2])
    assert 4 * 2000 * (0.75 - D) * final[2] / D == pytest.approx(1.0, rel=1e-6)


def collapse(spacing, steps=40000):
    """The column-collapse scene (examples/demo) with 10 x 20 grains on an IP1 ground with
    De = 0.5, K scaled with SPACING so that the ground's stiffness per length is fixed."""
    import meso_luciani
    from meso_luciani.granular import pile_slope
    lmp = open_lammps()
    meso_luciani.run_scene(lmp, "column-collapse", columns=10, rows=20, width=100,
                           ground_spacing=spacing, ground_K=2000 * spacing / 0.5,
                           ground_De=0.5, steps=steps, image="no")
    x = gathered(lmp, "x")
    speed = np.abs(gathered(lmp, "v")).max()
    lmp.close()
    return pile_slope(x[:, 0], x[:, 1]) + (speed,)


def test_coarse_ground_holds_a_heap_smooth_ground_spreads_it():
    heap_slope, heap_height, heap_half_width, heap_speed = collapse(0.5)
    flat_slope, flat_height, flat_half_width, _ = collapse(0.01)
    assert heap_speed < 1e-3, "the heap should be at rest"
    assert heap_slope > 0.15 and heap_height > 6.0
    assert flat_slope < 0.4 * heap_slope
    assert flat_height < 0.6 * heap_height
    assert flat_half_width > 1.4 * heap_half_width


def ground_box(extra, atoms, dim=3, boundary="p p f"):
    lines = ["units lj", f"dimension {dim}", "atom_style atomic", "atom_modify map array",
             f"boundary {boundary}", "region box block 0 6 0 6 -20 8" if dim == 3 else
             "region box block 0 6 -20 8 -0.5 0.5", "create_box 1 box"]
    lines += [f"create_atoms 1 single {a[0]} {a[1]} {a[2]} units box" for a in atoms]
    lines += ["mass * 1.0", "pair_style meso/visco-elastic", "pair_coeff 1 1 2000 1.0 0 0"]
    return "\n".join(lines) + "\n" + extra


def test_dissipated_energy_balances_the_energy_lost():
    """Only the ground's dashpot dissipates: what the total energy loses, the fix reports."""
    lmp = open_lammps()
    lmp.commands_string(ground_box("""
        fix floor all meso/ground z 0.0 0.5 2000 0.75 5.0 0.75
        fix_modify floor energy yes
        fix fall all gravity 1.0 vector 0 0 -1
        fix_modify fall energy yes
        fix move all nve
        compute ke all ke
        thermo_style custom step pe c_ke
        timestep 0.0005
        run 0
        """, [(2.1, 2.3, 2.0)]))
    # compute ke, not thermo ke: a single atom has no degrees of freedom left for a temperature
    e0 = compute_scalar(lmp, "thermo_pe") + compute_scalar(lmp, "ke")
    lmp.command("run 20000")
    e1 = compute_scalar(lmp, "thermo_pe") + compute_scalar(lmp, "ke")
    dissipated = lmp.extract_fix("floor", 0, 1, 4)
    lmp.close()
    assert e0 - e1 > 0.5, "the grain should have landed and lost energy"
    # to the integrator's O(dt) accuracy: the dashpot power is taken at the half-step velocity
    assert dissipated == pytest.approx(e0 - e1, rel=5e-3)


def test_belt_carries_a_resting_grain_along():
    """The lattice moves with the belt (6 = 20 x 0.3, so the belt is seamless across the
    periodic boundary): a grain caught in a dimple rides along at the belt's speed."""
    lmp = open_lammps()
    lmp.commands_string(ground_box("""
        fix belt all meso/ground z 0.0 0.3 2000 0.75 20.0 0.75 velocity 0.5 0.0
        fix fall all gravity 1.0 vector 0 0 -1
        fix move all nve
        timestep 0.0005
        run 100000
        """, [(2.25, 2.35, 0.72)]))
    v = gathered(lmp, "v")[0]
    lmp.close()
    assert v[0] == pytest.approx(0.5, abs=1e-3)
    assert abs(v[1]) < 1e-3


def test_region_makes_a_hole_in_the_floor():
    """Ground points only inside the region: the grain over the hole falls through."""
    lmp = open_lammps()
    lmp.commands_string(ground_box("""
        region solid block 1.5 4.5 INF INF INF INF units box side out
        fix floor all meso/ground z 0.0 0.3 2000 0.75 20.0 0.75 region solid
        fix fall all gravity 1.0 vector 0 0 -1
        fix move all nve
        timestep 0.001
        run 4000
        """, [(0.5, 2.0, 0.8), (3.0, 2.0, 0.8)]))
    z = gathered(lmp, "x")[:, 2]
    lmp.close()
    assert z[0] > 0.4
    assert z[1] < -2.0


def test_minimization_relaxes_a_grain_out_of_the_ground():
    lmp = open_lammps()
    lmp.commands_string(ground_box("""
        fix floor all meso/ground z 0.0 0.6 2000 0.75 0 0
        fix_modify floor energy yes
        thermo_style custom step pe
        min_modify line backtrack
        minimize 0 1e-10 1000 10000
        """, [(2.1, 2.3, 0.4)]))
    f = gathered(lmp, "f")[0]
    z = gathered(lmp, "x")[0][2]
    energy = lmp.extract_fix("floor", 0, 0)
    lmp.close()
    assert np.abs(f).max() < 1e-8
    assert energy < 1e-10
    assert z > 0.4


@pytest.mark.parametrize("dim", [2, 3])
def test_respa_gives_the_verlet_trajectory(dim):
    """One grain bouncing on the ground: the ground acts at the outer rRESPA level, whose step
    is the Verlet step, so both integrators give the same trajectory."""
    trajectories = []
    for style in ("verlet", "respa 2 2 pair 2"):
        lmp = open_lammps()
        atom = (2.1, 2.3, 1.5) if dim == 3 else (2.1, 1.5, 0.0)
        plane = "z" if dim == 3 else "y"
        lmp.commands_string(ground_box(f"""
            fix floor all meso/ground {plane} 0.0 0.5 2000 0.75 5.0 0.75
            fix fall all gravity 1.0 vector 0 {0 if dim == 3 else -1} {-1 if dim == 3 else 0}
            fix move all nve
            run_style {style}
            timestep 0.001
            run 10000
            """, [atom], dim=dim, boundary="p p f" if dim == 3 else "p f p"))
        trajectories.append(gathered(lmp, "x")[0])
        assert lmp.extract_fix("floor", 0, 1, 4) >= 0
        lmp.close()
    np.testing.assert_allclose(trajectories[1], trajectories[0], atol=1e-10)
    assert trajectories[0][2 if dim == 3 else 1] < 1.2, "the grain must have hit the ground"


@pytest.mark.parametrize("origin,warned,lost", [(0.0, False, False), (0.3, True, True),
                                               (0.5, True, None)])
def test_a_dimple_on_a_fixed_face_is_warned_about_and_loses_its_grain(tmp_path, origin, warned,
                                                                      lost):
    """2d, boundary f: a grain thrown towards the lower x face from x = 0.2 settles at the
    centre of the lattice cell under it.  With the face on a lattice point (origin 0) that
    centre is x = 0.5, inside; with origin 0.3 it is x = -0.2, outside, and the grain is lost;
    with origin 0.5 it is x = 0, on the face, where round-off decides.  The fix says so at
    setup, naming the face, in the last two cases only."""
    script = ground_box("""fix floor all meso/ground y 0.0 1.0 2000 0.75 20 0.75 origin {} 0
fix gravity all gravity 1.0 vector 0 -1 0
velocity all set -0.3 0 0
fix move all nve
fix flat all enforce2d
neigh_modify delay 0 every 100 check no
thermo_modify lost warn
thermo 1000
timestep 0.002
run 20000
""".format(origin), [(0.2, 0.7, 0.0)], dim=2, boundary="f f p")
    result = run_lmp_meso(script, tmp_path)
    log = (tmp_path / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    message = re.search(r"WARNING: fix meso/ground floor: the lower x face of the box is fixed", log)
    assert bool(message) == warned, log[-2000:]
    if lost is not None:
        assert ("Lost atoms" in log) == lost, log[-2000:]


@pytest.mark.parametrize("lattice", ["square", "hex"])
def test_ground_points_helper_lays_out_the_fix_lattice(lattice):
    """meso_luciani.ground.ground_points (for pictures) against the independent layout above,
    and its region filter."""
    from meso_luciani.ground import ground_points
    origin, lo, hi = (0.13, 0.31), (0.0, 0.0), (6.0, 4.0)
    points = ground_points("z", -1.5, 0.7, lo, hi, lattice=lattice, origin=origin)
    expected = np.array(lattice_points(3, 0.7, lattice, lo, hi, origin))
    assert np.all(points[:, 2] == -1.5)
    key = lambda p: sorted(map(tuple, np.round(p, 9)))
    assert key(points[:, :2]) == key(expected)
    holed = ground_points("z", -1.5, 0.7, lo, hi, lattice=lattice, origin=origin,
                          keep=lambda p: np.hypot(p[:, 0] - 3, p[:, 1] - 2) > 1.0)
    assert len(holed) == int(np.sum(np.hypot(expected[:, 0] - 3, expected[:, 1] - 2) > 1.0))


FALLING_BLOCK = """units lj
dimension 2
atom_style atomic
atom_modify map array
boundary p f p
comm_modify vel yes
region box block 0 20 -3 20 -0.5 0.5
create_box 1 box
lattice sq 1.0
region fill block 0 20 1 10 -0.5 0.5
create_atoms 1 region fill
mass 1 1.0
pair_style meso/visco-elastic
pair_coeff * * 2000 1.0 5 1.0
neigh_modify delay 0 every 1 check yes
region points block 8 12 INF INF INF INF units box side out
fix floor all meso/ground y 0.0 0.5 {K} 0.75 1 0.75 {region}
fix gravity all gravity 20 vector 0 -1 0
fix move all nve
fix flat all enforce2d
thermo_style custom step atoms f_floor[6]
thermo_modify lost ignore
thermo 100
timestep 0.002
run 3000
"""


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("ground_K,hole", [(30, False), (3000, False), (3000, True)])
def test_atoms_through_the_ground_are_counted_and_said_once_even_when_lost(tmp_path, nprocs,
                                                                           ground_K, hole):
    """200 grains (a 20 x 10 block, K 2000) under gravity 20 on a ground at y 0 with the box's
    face 3 below it, under `thermo_modify lost ignore`: an atom through the ground leaves the
    box without a word from LAMMPS.  On a ground of K 30 (the issue's soft floor) all 200 go
    through: the fix says so once, and f_floor[6] is never below the atoms the box has lost and
    ends at all 200 of them.  On K 3000 none go through and nothing is said.  With a hole (no
    points for 8 < x < 12) the grains over it fall out of the box through the hole, which is not
    through the ground: the count stays 0, and nothing is said.  Fails if the count stopped
    under lost ignore, if it were kept per rank (2 ranks), or if a hole counted."""
    script = FALLING_BLOCK.format(K=ground_K, region="region points" if hole else "")
    result = run_lmp_meso(script, tmp_path, nprocs=nprocs)
    log = (tmp_path / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    table = thermo_blocks(log)[-1]
    lost, through = 200 - table["Atoms"], table["f_floor[6]"]
    said = log.count("WARNING: fix meso/ground floor: ")
    if ground_K == 30:
        assert np.all(through >= lost) and through[-1] == 200 and lost[-1] == 200, table
        assert said == 1 and re.search(r"\d+ atom\(s\) of group all went through the ground "
                                       r"\(more than 0.75 beyond", log), log[-2000:]
    else:
        assert np.all(through == 0) and said == 0, (table, log[-2000:])
        assert (lost[-1] > 0) == hole, table


def read_ppm(path):
    """A binary PPM (P6, 8 bits) as a (height, width, 3) array."""
    data = pathlib.Path(path).read_bytes()
    magic, width, height, depth, pixels = data.split(maxsplit=4)
    assert magic == b"P6" and depth == b"255"
    width, height = int(width), int(height)
    return np.frombuffer(pixels[-width * height * 3:], np.uint8).reshape(height, width, 3)


def test_dump_image_fix_draws_the_ground_where_it_has_points(tmp_path):
    """`dump image ... fix floor type 1 0` (Fix::image(), LAMMPS 29Sep2021 and 29Aug2024) draws
    the 3d ground as the plane where its lattice has points: seen from above, a 10 x 10 box with
    a hole of radius 2 in the ground's region.  Against the same picture without the keyword,
    the pixels that change are those inside the box's outline (found from a picture with the
    box drawn) and outside the hole: over 95% of the floor's area changes, under 2% of the
    hole's, and nothing outside the box.  The picture without the fix keyword, or a floor
    drawn without its hole, fails it."""
    script = """units lj
atom_style atomic
boundary p p f
region box block 0 10 0 10 -2 8
create_box 2 box
create_atoms 1 single 2 2 0.8 units box
mass * 1.0
pair_style meso/visco-elastic
pair_coeff * * 2000 1.0 0 0
region solid cylinder z 5 5 2 INF INF units box side out
fix floor all meso/ground z 0.0 0.5 2000 0.75 5 0.75 region solid image 2
run 0
write_dump all image plain.ppm type type view 0 0 size 200 200 box no 0.0 modify backcolor white
write_dump all image outline.ppm type type view 0 0 size 200 200 box yes 0.01 modify backcolor white
write_dump all image floor.ppm type type view 0 0 size 200 200 box no 0.0 fix floor type 1 0 modify backcolor white
"""
    result = run_lmp_meso(script, tmp_path)
    assert result.returncode == 0, (tmp_path / "log.lammps").read_text()[-2000:]
    plain, outline, floor = (read_ppm(tmp_path / f"{name}.ppm")
                             for name in ("plain", "outline", "floor"))
    ys, xs = np.nonzero(np.any(outline != plain, axis=2))
    x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()     # the box, in pixels
    per_unit = (x1 - x0) / 10.0
    changed = np.any(floor != plain, axis=2)
    yy, xx = np.mgrid[0:200, 0:200]
    inside = (xx > x0 + 1) & (xx < x1 - 1) & (yy > y0 + 1) & (yy < y1 - 1)
    r = np.hypot(xx - 0.5 * (x0 + x1), yy - 0.5 * (y0 + y1)) / per_unit
    assert changed[inside & (r > 2.2)].mean() > 0.95, changed[inside & (r > 2.2)].mean()
    assert changed[r < 1.8].mean() < 0.02, changed[r < 1.8].mean()
    assert not changed[~((xx >= x0 - 1) & (xx <= x1 + 1) & (yy >= y0 - 1) & (yy <= y1 + 1))].any()
