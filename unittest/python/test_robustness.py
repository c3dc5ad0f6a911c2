# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Robustness: inputs a hostile or careless user gives, each run on 1 and 2 ranks under a time
bound set here (a run that outlives it has hung).  Each must end in a clean ERROR that names the
problem, or in a result that an independent run confirms.

ERROR_CASES is the table: one line a case (its name, the lines after a small box of grains, the
text the ERROR line must hold).  The cases with a result to check follow it."""

import math
import pathlib
import re

import numpy as np
import pytest

from conftest import box, read_dump, run_lmp_meso, thermo_blocks

TIME_BOUND = 120    # seconds; every case here takes a few when it behaves

RANKS = [1, 2]


def grains(dimension=3, periodic=True, count=8, law="pair_coeff * * 2000 1.0 5 1.0"):
    """A few grains just above a floor at z = 0 (y = 0 in 2d), in a box periodic in the plane."""
    up = "z" if dimension == 3 else "y"
    p = "p" if periodic else "f"
    box = ("region box block 0 20 0 20 -2 10" if dimension == 3
           else "region box block 0 20 -2 10 -0.5 0.5")
    bound = f"boundary {p} {p} f" if dimension == 3 else f"boundary {p} f p"
    atoms = "\n".join(
        f"create_atoms 1 single {2.0 + 2.0 * k} {'3.0 0.6' if dimension == 3 else '0.6 0.0'} units box"
        for k in range(count))
    return f"""
units lj
dimension {dimension}
atom_style atomic
atom_modify map array
{bound}
comm_modify vel yes
{box}
create_box 1 box
{atoms}
mass 1 1.0
pair_style meso/visco-elastic
{law}
timestep 0.001
thermo 50
""", up


def ground_case(lines, dimension=3, **kwargs):
    head, up = grains(dimension, **kwargs)
    return head + lines.replace("UP", up)


BONDED_PAIR = """
units lj
atom_style bond
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box bond/types 1 extra/bond/per/atom 1
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1.0 0 0 units box
mass 1 1.0
pair_style zero 1.0
pair_coeff * *
bond_style meso/visco-elastic
bond_coeff 1 300 1.0 2.0 break 1.5
create_bonds single/bond 1 1 2
fix move all nve
"""

# Two spheres of diameter 1 under "size radius" (radii that may change: atom_style sphere 1).
SPHERES = box(1, -5.0, 5.0, "f f f", atom_style="sphere 1") + """
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 2.6 0 0 units box
pair_style meso/visco-elastic size radius
pair_coeff * * 2000 1.0 5 1.0
timestep 0.001
"""

ERROR_CASES = [
    # the ground's colour in dump image: an atom type of the box
    ("ground image with no type",
     ground_case("fix floor all meso/ground UP 0.0 0.5 2000 0.75 0 0 image\nrun 1"),
     "'image' needs an atom type, got 'nothing'"),
    ("ground image with a word for a type",
     ground_case("fix floor all meso/ground UP 0.0 0.5 2000 0.75 0 0 image grey\nrun 1"),
     "'image' needs an atom type, got 'grey'"),
    ("ground image with a type the box lacks",
     ground_case("fix floor all meso/ground UP 0.0 0.5 2000 0.75 0 0 image 2\nrun 1"),
     "'image' needs an atom type from 1 to 1, got 2"),
    # lattice indices: a far origin or a ground that has travelled far must not hang a loop
    ("ground origin far away",
     ground_case("fix floor all meso/ground UP 0.0 0.5 2000 0.75 0 0 origin 1e16 0\nrun 10"),
     "round-off loses its position"),
    ("moving ground far away",
     ground_case("fix floor all meso/ground UP 0.0 0.5 2000 0.75 0 0 velocity 1e20 0\n"
                 "fix move all nve\nrun 10"),
     "round-off loses its position"),
    ("ground cutoff far beyond the periodic box, 3d",
     ground_case("fix floor all meso/ground UP 0.0 1e6 0 1e7 0.1 1e7\nrun 1"),
     "ground points and periodic images"),
    ("ground cutoff far beyond the periodic box, 2d",
     ground_case("fix floor all meso/ground UP 0.0 1e5 0 1e7 0.1 1e7\nrun 1", dimension=2),
     "ground points and periodic images"),
    ("ground spacing far too fine",
     ground_case("fix floor all meso/ground UP 0.0 1e-4 2000 1.0 0 0\nrun 1"),
     "would see about"),
    # numbers: no hexadecimal, nan or inf, and a message that says a number was expected
    ("hexadecimal K", ground_case("pair_coeff * * 0x10 1.0 5 1.0\nrun 1"),
     "expected a finite decimal number for K, got '0x10'"),
    ("nan K", ground_case("pair_coeff * * nan 1.0 5 1.0\nrun 1"),
     "expected a finite decimal number for K, got 'nan'"),
    ("inf Z", ground_case("pair_coeff * * 2000 1.0 inf 1.0\nrun 1"),
     "expected a finite decimal number for Z, got 'inf'"),
    ("nan ground K", ground_case("fix floor all meso/ground UP 0.0 0.5 nan 0.75 0 0\nrun 1"),
     "expected a finite decimal number for K, got 'nan'"),
    # every path that sets a coefficient passes the same checks: fix adapt on the bond style
    ("fix adapt makes a bond's K negative",
     BONDED_PAIR + "variable k equal -300\nfix ad all adapt 1 bond meso/visco-elastic K 1 v_k\nrun 2",
     "bond type 1 (after fix adapt?): K must be >= 0, got -300"),
    ("fix adapt makes a rest length negative",
     BONDED_PAIR + "variable d equal -1\nfix ad all adapt 1 bond meso/visco-elastic D0 1 v_d\nrun 2",
     "rest length D0 must be >= 0, got -1"),
    # messages that say what is wrong
    ("dtcheck threshold not a finite number",
     ground_case("pair_style meso/visco-elastic dtcheck warn 0.5 inf\npair_coeff * * 2000 1 5 1\nrun 1"),
     "dtcheck thresholds WARN ERROR must be finite decimal numbers, got '0.5' 'inf'"),
    ("empty type range", ground_case("pair_coeff 2*1 1 2000 1.0 5 1.0\nrun 1"),
     "the type range '2*1' is empty"),
    ("compute meso/contacts with two instances in hybrid",
     ground_case("pair_style hybrid/overlay meso/visco-elastic meso/visco-elastic\n"
                 "pair_coeff * * meso/visco-elastic 1 2000 1.0 5 1.0\n"
                 "pair_coeff * * meso/visco-elastic 2 10 1.5 0 0\n"
                 "compute c all meso/contacts\ndump d all custom 1 c.dump id c_c[1]\nrun 1"),
     "pair_style hybrid has 2 instances of meso/visco-elastic"),
    ("bond style without bond slots",
     BONDED_PAIR.split("create_box")[0] + "create_box 1 box bond/types 1\n"
     "create_atoms 1 single 0 0 0 units box\nmass 1 1.0\npair_style zero 1.0\npair_coeff * *\n"
     "bond_style meso/visco-elastic\nbond_coeff 1 300 1.0 0\nrun 1",
     "the atoms have no bond slots"),
    ("a bond too stiff for the time step, dtcheck error",
     BONDED_PAIR.replace("bond_style meso/visco-elastic", "bond_style meso/visco-elastic dtcheck error")
     + "bond_coeff 1 1e7 1.0 0\ntimestep 0.005\nrun 10",
     "above the error threshold 1 (dtcheck error)"),
    ("unknown bond_style keyword",
     BONDED_PAIR.replace("bond_style meso/visco-elastic", "bond_style meso/visco-elastic dtchek no")
     + "run 1",
     "unknown keyword 'dtchek', expected dtcheck"),
    ("unfix of the bond style's internal state",
     BONDED_PAIR + "bond_coeff 1 300 1.0 2.0 plastic 0.01 1.0\nrun 2\nunfix MESO_BOND_STATE\nrun 2",
     "its internal fix MESO_BOND_STATE was removed (unfix)"),
    # crossing resolved: its keyword on every style, and the ghost velocities it needs
    ("pair crossing with an unknown setting",
     ground_case("pair_style meso/visco-elastic crossing sometimes\npair_coeff * * 2000 1 5 1\nrun 1"),
     "'crossing' needs off or resolved, got 'sometimes'"),
    ("ground crossing with an unknown setting",
     ground_case("fix low all meso/ground UP -1 1.0 2000 1.0 5 1.0 crossing maybe\nrun 1"),
     "'crossing' needs off or resolved, got 'maybe'"),
    ("bond crossing without a setting",
     BONDED_PAIR.replace("bond_style meso/visco-elastic", "bond_style meso/visco-elastic crossing")
     + "run 1",
     "'crossing' needs off or resolved, got ''"),
    # dtcheck ... every N: a whole number of steps, and only on the pair style
    ("dtcheck every without a count",
     ground_case("pair_style meso/visco-elastic dtcheck warn every\npair_coeff * * 2000 1 5 1\nrun 1"),
     "'dtcheck ... every' needs a whole number of steps >= 1, got ''"),
    ("dtcheck every with a fraction of a step",
     ground_case("pair_style meso/visco-elastic dtcheck warn 0.5 1 every 2.5\n"
                 "pair_coeff * * 2000 1 5 1\nrun 1"),
     "'dtcheck ... every' needs a whole number of steps >= 1, got '2.5'"),
    ("dtcheck every 0", ground_case("pair_style meso/visco-elastic dtcheck error every 0\n"
                                    "pair_coeff * * 2000 1 5 1\nrun 1"),
     "'dtcheck ... every' needs a whole number of steps >= 1, got '0'"),
    ("dtcheck every on the ground fix",
     ground_case("fix low all meso/ground UP -1 1.0 2000 1.0 5 1.0 dtcheck warn every 10\nrun 1"),
     "'dtcheck ... every N' is a setting of the pair style"),
    ("crossing resolved without ghost velocities",
     ground_case("pair_style meso/visco-elastic crossing resolved\npair_coeff * * 2000 1.0 0 0\n"
                 "comm_modify vel no\nrun 1"),
     "'crossing resolved' needs the velocities of ghost atoms"),
    ("fix adapt moves the rest length past Dbreak",
     BONDED_PAIR + "variable d equal 1.6\nfix ad all adapt 1 bond meso/visco-elastic D0 1 v_d\nrun 2",
     "break needs Dbreak > D0, got Dbreak=1.5 D0=1.6"),
    # size radius: a setting with two values, and per-atom radii it needs
    ("size with an unknown setting",
     ground_case("pair_style meso/visco-elastic size diameter\npair_coeff * * 2000 1 5 1\nrun 1"),
     "'size' needs type or radius, got 'diameter'"),
    ("size radius without per-atom radii",
     ground_case("pair_style meso/visco-elastic size radius\npair_coeff * * 2000 1 5 1\nrun 1"),
     "'size radius' needs per-atom radii (atom_style sphere"),
    ("size radius: a grain grown past the neighbour lists' reach",
     SPHERES + "variable d equal 3.0\nfix grow all adapt 1 atom diameter v_d\nfix move all nve\n"
     "run 5", "an atom of type 1 has radius 1.5, larger than the 0.5"),
    ("size radius: pair_write with too few atoms for the radii",
     SPHERES.replace("create_atoms 1 single 2.6 0 0 units box\n", "") +
     "pair_write 1 1 10 r 0.5 1.5 table.txt MESO",
     "single() or pair_write needs atoms 0 and 1 for their radii"),
    # round 3.  The ground's guard bounds the reach it scans: under crossing resolved that grows
    # with the speed (0.02 spacing, speed 1e5: ~6e8 points a step, which hung for minutes).
    ("ground crossing resolved with one blown-up atom",
     ground_case("velocity all set 1e5 0 0\nfix floor all meso/ground UP 0.0 0.02 2000 0.75 0 0 "
                 "crossing resolved\nfix move all nve\nrun 3"),
     "crossing resolved: the fastest atom of the group sweeps 50 in a step"),
    # numbers quoted as given (std::to_string printed both as 0.000000, and -1e-9 as -0.000000)
    ("tiny piecewise thresholds quoted as given",
     ground_case("pair_coeff * * elastic 10 1 1e-7 1e-8\nrun 1"), "got Dlo=1e-7 Dhi=1e-8"),
    ("a tiny negative Dlo quoted as given",
     ground_case("pair_coeff * * elastic 10 1 -1e-9 1\nrun 1"), "Dlo must be >= 0, got -1e-9"),
    ("tiny ground thresholds quoted as given",
     ground_case("fix floor all meso/ground UP 0.0 0.5 viscous 5 1e-7 1e-8\nrun 1"),
     "got Dlo=1e-7 Dhi=1e-8"),
    # a force or energy beyond a double, by pair_coeff, the ground or fix adapt
    ("K and De whose force overflows a double",
     ground_case("pair_coeff * * 1e308 1e300 0 0\nrun 1"), "is beyond double precision"),
    ("a ground law whose force overflows a double",
     ground_case("fix floor all meso/ground UP 0.0 0.5 elastic 1e307 -100 0 1\nrun 1"),
     "'elastic 1e307 -100 0 1': its force K |D - D0|"),
    ("fix adapt makes a pair's energy overflow a double",
     ground_case("variable d equal 1e300\nfix ad all adapt 1 pair meso/visco-elastic De * * v_d\n"
                 "fix move all nve\nrun 2"), "is beyond double precision"),
]


# Warnings that must appear (and runs that must go on): (name, script, text of the message).
WARNING_CASES = [
    # issue 33 item 7: grains pressed through a soft ground leave the box; under lost ignore
    # LAMMPS says nothing, the ground does (a viscous-only ground holds nothing: the same)
    ("grains through a ground too soft for them, under lost ignore",
     ground_case("fix floor all meso/ground UP 0.0 0.5 1 0.75 0 0\nfix g all gravity 50 vector "
                 "0 0 -1\nfix move all nve\nthermo_modify lost ignore\nrun 2000"),
     "8 atom(s) of group all went through the ground (more than 0.75 beyond its plane"),
    ("grains through a ground that only drags",
     ground_case("fix floor all meso/ground UP 0.0 0.5 viscous 5 0 0.75\nfix g all gravity 50 "
                 "vector 0 0 -1\nfix move all nve\nthermo_modify lost ignore\nrun 2000"),
     "went through the ground (more than 0.75 beyond its plane"),
    # ... and says when it cannot count them: the box's fixed face is nearer than its reach
    ("a ground within its reach of a fixed face, under lost ignore",
     ground_case("fix floor all meso/ground UP -1.5 0.5 2000 0.75 0 0\n"
                 "thermo_modify lost ignore\nrun 1"),
     "the lower z face of the box is fixed (boundary f) and 0.5 beyond the ground's plane, "
     "less than its reach 0.75: an atom pressed through the ground leaves the box there"),
    ("a stiffness beyond double precision's time steps",
     ground_case("pair_coeff * * 1e308 1.0 5 1.0\ntimestep 1e-160\nfix move all nve\nrun 1"),
     "dt_c = 1.41421e-154"),    # 2 sqrt(mu / K) with mu = 1/2: tiny, not 0
    ("a ground whose group is empty",
     ground_case("group nobody empty\nfix floor nobody meso/ground UP 0.0 0.5 2000 0.75 5 0.75\n"
                 "fix move all nve\nrun 1"),
     "its group has no atoms yet, no time-step limit"),
    ("a bond too stiff for the time step",    # dt_c = 2 sqrt(mu / K), mu = m / 2
     BONDED_PAIR + "bond_coeff 1 1e7 1.0 0\ntimestep 0.005\nrun 0",
     "dt_c = 0.000447214 (bond type 1: K = 1e+07, Z = 0, between two of the lightest atoms, "
     "reduced mass 0.5)"),
    ("a net negative stiffness",
     ground_case("pair_coeff * * elastic -90 1.0 0 1.0\nfix move all nve\nrun 1"),
     "has a net stiffness K = -90 for 0 <= D < 1"),
    ("a force that jumps at the cutoff",
     ground_case("pair_coeff * * elastic 200 -1 0 1.1\nfix move all nve\nrun 1"),
     "the force jumps by 420 at D = 1.1"),    # 200 (1.1 - (-1))
    # round 3: radius 0 under size radius used to switch contacts off without a word
    ("size radius with atoms of radius 0",
     SPHERES + "set atom 1 diameter 0.0\nset atom 2 diameter 0.0\nfix move all nve\nrun 1",
     "size radius: 2 atoms have radius 0"),
    # issue 31: the advice of a scene where nothing moves names why it has no limit
    ("a time integrator on no atom",
     ground_case("group nobody empty\nfix move nobody nve\nrun 1"),
     "no interacting pair of types with an atom that moves, no time-step limit"),
    # issue 31: a polydisperse bed under the default size type, whose radii are ignored
    ("radii that size type ignores",
     SPHERES.replace("size radius", "") + "set atom 2 diameter 1.4\nfix move all nve\nrun 1",
     "atoms of type 1 have radii from 0.5 to 0.7, but under 'size type' (the default)"),
    ("poured radii that size type ignores",    # they arrive during the run
     box(1, 0.0, 20.0, "p f p", atom_style="sphere", dimension=2,
         region="0 20 0 20 -0.5 0.5") + """region ins block 1 19 10 19 -0.5 0.5 units box
pair_style meso/visco-elastic
pair_coeff * * 2000 1.0 10 1.0
fix g all gravity 1 vector 0 -1 0
fix pour all pour 50 1 4767 region ins diam range 0.8 1.2 vol 0.2 100
fix n all nve
fix flat all enforce2d
fix wall all wall/reflect ylo EDGE
timestep 0.002
run 300""", "have radii from 0.4"),
]


@pytest.mark.parametrize("nprocs", RANKS)
@pytest.mark.parametrize("name,script,expected", WARNING_CASES, ids=[c[0] for c in WARNING_CASES])
def test_questionable_input_is_said_and_runs_on(tmp_path, name, script, expected, nprocs):
    result = run_lmp_meso(script, tmp_path, nprocs=nprocs, timeout=TIME_BOUND)
    log = (tmp_path / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    assert expected in log, log[-3000:]


def error_lines(result, workdir):
    text = result.stdout + result.stderr
    log = workdir / "log.lammps"
    if log.exists():
        text += log.read_text()
    return [line for line in text.splitlines() if "ERROR" in line]


@pytest.mark.parametrize("nprocs", RANKS)
@pytest.mark.parametrize("name,script,expected", ERROR_CASES, ids=[c[0] for c in ERROR_CASES])
def test_bad_input_stops_with_a_clear_error(tmp_path, name, script, expected, nprocs):
    result = run_lmp_meso(script, tmp_path, nprocs=nprocs, timeout=TIME_BOUND)
    errors = error_lines(result, tmp_path)
    assert result.returncode != 0 and errors, (result.stdout + result.stderr)[-2000:]
    assert any(expected in line for line in errors), errors


# A restart file is input too: the settings record (MesoSettings) read from a damaged one.
SETTINGS_DAMAGE = {
    # (byte offset after the record's tag, value written there, the ERROR text)
    "a record of a newer version": (8, 2, "pair_style meso/visco-elastic: the restart file's "
                                          "settings record is of version 2, written by a newer "
                                          "MESO-LUCIANI; this one reads versions 1 to 1"),
    "a policy that is none": (12, 9, "pair_style meso/visco-elastic: the restart file has a "
                                     "corrupt settings record"),
}


@pytest.mark.parametrize("nprocs", RANKS)
@pytest.mark.parametrize("damage", SETTINGS_DAMAGE)
def test_a_damaged_settings_record_stops_read_restart_cleanly(tmp_path, damage, nprocs):
    offset, value, expected = SETTINGS_DAMAGE[damage]
    written = run_lmp_meso(grains()[0] + "write_restart state.restart\n", tmp_path,
                           timeout=TIME_BOUND)
    assert written.returncode == 0, written.stdout[-2000:]
    data = bytearray((tmp_path / "state.restart").read_bytes())
    tag = data.index(b"MESOSET\0")
    data[tag + offset:tag + offset + 4] = value.to_bytes(4, "little")
    (tmp_path / "damaged.restart").write_bytes(bytes(data))
    result = run_lmp_meso("read_restart ../damaged.restart\n", tmp_path / "read", nprocs=nprocs,
                          timeout=TIME_BOUND)
    errors = error_lines(result, tmp_path / "read")
    assert result.returncode != 0 and errors, (result.stdout + result.stderr)[-2000:]
    assert any(expected in line for line in errors), errors


# ---------------------------------------------------------------------------
# Inputs that are right and must give the right answer.

def final_positions(tmp_path, tag, script, nprocs):
    work = tmp_path / tag
    script += "\ndump out all custom 200 final.dump id x y z vx vy vz\n" \
              "dump_modify out format float %.17g sort id\nrun 200\n"
    result = run_lmp_meso(script, work, nprocs=nprocs, timeout=TIME_BOUND)
    assert result.returncode == 0, (result.stdout + result.stderr)[-3000:]
    frames = read_dump(work / "final.dump")
    return frames[max(frames)]


@pytest.mark.parametrize("nprocs", RANKS)
@pytest.mark.parametrize("lattice,far", [("hex", 1e9), ("square", 2e9)])
def test_a_far_ground_origin_is_the_same_ground(tmp_path, lattice, far, nprocs):
    """Shifting the origin by whole lattice periods leaves the lattice as it is: grains resting
    on a ground whose origin is `far` along B move exactly as on one whose origin is far reduced
    by the period (computed here with Python's fmod).  Before, int(ceil(...)) overflowed at such
    an origin and the grains fell through."""
    spacing = 0.5
    # the period along B as fix meso/ground computes it: two rows of a hex lattice, one square
    period = 2.0 * (spacing * math.sqrt(3.0) / 2.0) if lattice == "hex" else spacing
    head, up = grains(3)
    common = head + "fix move all nve\nfix fall all gravity 1.0 vector 0 0 -1\n"
    floor = f"fix floor all meso/ground {up} 0.0 {spacing} 2000 0.75 5 0.75 lattice {lattice} origin 0.1 {{}}\n"
    near = final_positions(tmp_path, "near", common + floor.format(repr(math.fmod(far, period))), nprocs)
    away = final_positions(tmp_path, "far", common + floor.format(repr(far)), nprocs)
    z = near[:, 3]
    assert z.min() > 0.2, "the grains must rest on the ground, not fall through"
    np.testing.assert_allclose(away[:, 1:], near[:, 1:], atol=1e-7)


@pytest.mark.parametrize("nprocs", RANKS)
def test_a_piecewise_ground_law_takes_keywords_after_it(tmp_path, nprocs):
    """The documented form 'law keyword ...': the parser says where the law ends."""
    for dimension in (2, 3):
        script = ground_case("fix floor all meso/ground UP 0.0 0.5 elastic 2000 0.75 0 0.75 "
                             "viscous 5 0 0.75 dtcheck warn 0.5 1.0 lattice square\nrun 10",
                             dimension=dimension)
        result = run_lmp_meso(script, tmp_path / f"d{dimension}", nprocs=nprocs,
                              timeout=TIME_BOUND)
        assert result.returncode == 0, (result.stdout + result.stderr)[-2000:]


DEPOSIT = """
units lj
atom_style atomic
atom_modify map array
boundary p p f
region box block 0 10 0 10 0 20
create_box 1 box
mass 1 1.0
pair_style zero 1.0
pair_coeff * *
region slab block 1 9 1 9 12 14
fix add all deposit 20 1 10 4767 region slab vz -3.0 -3.0 near 1.0
fix fall all gravity 1.0 vector 0 0 -1
fix move all {integrator}
timestep 0.005
dump out all custom 400 final.dump id x y z vx vy vz
dump_modify out format float %.17g sort id
run 400
"""


@pytest.mark.parametrize("nprocs", RANKS)
def test_atoms_inserted_mid_step_keep_their_velocity_with_meso_nve(tmp_path, nprocs):
    """fix deposit inserts between the two halves of a step.  With no force that depends on
    velocity, fix meso/nve must move every atom exactly as fix nve does (before, inserted atoms
    took a stale half-step velocity)."""
    runs = {}
    for integrator in ("nve", "meso/nve"):
        work = tmp_path / integrator.replace("/", "_")
        result = run_lmp_meso(DEPOSIT.format(integrator=integrator), work, nprocs=nprocs,
                              timeout=TIME_BOUND)
        assert result.returncode == 0, (result.stdout + result.stderr)[-2000:]
        frames = read_dump(work / "final.dump")
        runs[integrator] = frames[max(frames)]
    assert len(runs["nve"]) == 20
    assert np.all(runs["nve"][:, 6] < -3.0)    # fell from -3 under gravity
    np.testing.assert_allclose(runs["meso/nve"], runs["nve"], rtol=0, atol=1e-10)


TWO_ATOMS = """
units lj
atom_style atomic
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 2 box
create_atoms 1 single 0 0 0 units box
create_atoms 2 single 0.8 0 0 units box
mass * 1.0
pair_style meso/visco-elastic
"""


def force_after(script, tmp_path, tag, nprocs=1):
    """The x force on atom 2 at `run 0` after the script, printed by LAMMPS itself."""
    work = tmp_path / tag
    result = run_lmp_meso(script + "\nrun 0\nprint \"FORCE $(fx[2]:%.15g)\"\n", work,
                          nprocs=nprocs, timeout=TIME_BOUND)
    assert result.returncode == 0, (result.stdout + result.stderr)[-3000:]
    lines = [l for l in (work / "log.lammps").read_text().splitlines() if l.startswith("FORCE")]
    return float(lines[-1].split()[1]), work


@pytest.mark.parametrize("nprocs", RANKS)
def test_restart_and_data_files_keep_the_law_in_force_after_fix_adapt(tmp_path, nprocs):
    """fix adapt (reset no) doubles K of 1 1 and 2 2; the mixed pair follows.  A restart file and
    the default data file must bring back the doubled K: F = K (D - De) at D = 0.8, De = 1."""
    adapted = TWO_ATOMS + """
pair_coeff 1 1 1000 1.0 0 0
pair_coeff 2 2 1000 1.0 0 0
variable k equal 2000
fix ad all adapt 1 pair meso/visco-elastic K 1 1 v_k pair meso/visco-elastic K 2 2 v_k reset no
run 1
unfix ad
write_restart adapted.restart
write_data adapted.data
"""
    force, work = force_after(adapted, tmp_path, "adapt", nprocs)
    assert force == pytest.approx(2000 * 0.2)
    restart = f"read_restart {work / 'adapted.restart'}\n"
    assert force_after(restart, tmp_path, "restart", nprocs)[0] == pytest.approx(2000 * 0.2)
    data = TWO_ATOMS.split("region box")[0] + \
        f"pair_style meso/visco-elastic\nread_data {work / 'adapted.data'}\n"
    assert force_after(data, tmp_path, "data", nprocs)[0] == pytest.approx(2000 * 0.2)


@pytest.mark.parametrize("nprocs", RANKS)
def test_fix_adapt_on_a_mixed_pair_takes_effect(tmp_path, nprocs):
    """Pair 1 2 is mixed from 1 1 and 2 2 (K = 1000); fix adapt sets its K to 3000.  Before,
    the next mixing overwrote it without a word."""
    script = TWO_ATOMS + """
pair_coeff 1 1 1000 1.0 0 0
pair_coeff 2 2 1000 1.0 0 0
variable k equal 3000
fix ad all adapt 1 pair meso/visco-elastic K 1 2 v_k reset no
run 1
"""
    assert force_after(script, tmp_path, "mixed", nprocs)[0] == pytest.approx(3000 * 0.2)


LONG_LAW = ("elastic 2000.123456789012 1.0000000000000002 0 1.0000000000000002 "
            "elastic -300.98765432109876 1.2000000000000002 1.0000000000000002 1.3000000000000003 "
            "elastic 50.111111111111114 1.4000000000000004 1.3000000000000003 1.5000000000000004 "
            "viscous 5.123456789012345 0 1.1000000000000001 viscous 0.31415926535897931 "
            "1.1000000000000001 1.6000000000000005")


def test_a_law_too_long_for_read_data_is_left_out_with_a_warning(tmp_path):
    """29Sep2021's read_data cuts lines after 254 characters without a word, which turned K
    2000 into 1600.  write_data now leaves such laws out and says so; the restart keeps them."""
    script = TWO_ATOMS + f"pair_coeff * * {LONG_LAW}\n" + "write_data long.data\nwrite_restart long.restart\n"
    force, work = force_after(script, tmp_path, "long")
    log = (work / "log.lammps").read_text()
    assert "longer than a read_data line" in log
    assert "Pair Coeffs" not in (work / "long.data").read_text()
    assert force_after(f"read_restart {work / 'long.restart'}\ncomm_modify vel yes\n", tmp_path,
                       "restart")[0] == \
        pytest.approx(force, rel=1e-12)
    # read_data then works, and the law comes from pair_coeff as the warning says
    data = TWO_ATOMS.split("region box")[0] + \
        f"pair_style meso/visco-elastic\nread_data {work / 'long.data'}\npair_coeff * * {LONG_LAW}\n"
    assert force_after(data, tmp_path, "data")[0] == pytest.approx(force, rel=1e-12)


def test_a_piecewise_pair_that_ii_data_cannot_hold_is_named(tmp_path):
    script = TWO_ATOMS + """
pair_coeff 1 1 elastic 1000 1.0 0 1.0
pair_coeff 2 2 elastic 1000 1.0 0 1.0
pair_coeff 1 2 elastic 500 1.0 0 1.0
write_data two.data
write_data two-ij.data pair ij
"""
    force, work = force_after(script, tmp_path, "two")
    assert force == pytest.approx(500 * 0.2)
    assert "cannot hold pair 1 2" in (work / "log.lammps").read_text()
    data = TWO_ATOMS.split("region box")[0] + \
        f"pair_style meso/visco-elastic\nread_data {work / 'two-ij.data'}\n"
    assert force_after(data, tmp_path, "ij")[0] == pytest.approx(force)


# ---------------------------------------------------------------------------
# Round 3: fix adapt on a mixed pair, and contacts that the neighbour lists miss.

# TWO_ATOMS and two more, so that three pairs of each kind overlap
ADAPT_MIXED = TWO_ATOMS.replace("mass * 1.0", """create_atoms 1 single 0 0.9 0 units box
create_atoms 2 single 0.7 0.8 0.1 units box
mass * 1.0""") + """pair_coeff 1 1 2000 1 0 0
pair_coeff 2 2 500 1 0 0
{pair12}
fix move all nve
timestep 0.001
thermo_style custom step pe ke
thermo_modify format float %.15g
thermo 1
run 4
{unfix}
run 2
write_restart held.restart
write_data held.data pair ij
write_data held-ii.data
"""


def pe_by_step(log_text):
    blocks = thermo_blocks(log_text)
    return {int(step): pe for block in blocks for step, pe in zip(block["Step"], block["PotEng"])}


@pytest.mark.parametrize("nprocs", RANKS)
def test_fix_adapt_on_a_mixed_pair_holds_over_steps_runs_and_files(tmp_path, nprocs):
    """Pair 1 2 is mixed (K = 1000); fix adapt sets its K to a constant 50 with reset no.  The
    run must be the one in which pair_coeff 1 2 says K = 50: at every step, after unfix in the
    next run, after a restart, and after a data file.  Before, the value flipped between 50 and
    the mixed 1000 every other step (pe 3.578, 5.283, 3.527, ... in the issue's scene), was lost
    after unfix, was written mixed to 'pair ij' data files and left out of restart files."""
    adapted = ADAPT_MIXED.format(
        pair12="variable k equal 50\n"
               "fix ad all adapt 1 pair meso/visco-elastic K 1 2 v_k reset no",
        unfix="unfix ad")
    explicit = ADAPT_MIXED.format(pair12="pair_coeff 1 2 50 1 0 0", unfix="")
    logs = {}
    for tag, script in (("adapted", adapted), ("explicit", explicit)):
        result = run_lmp_meso(script, tmp_path / tag, nprocs=nprocs, timeout=TIME_BOUND)
        logs[tag] = (tmp_path / tag / "log.lammps").read_text()
        assert result.returncode == 0, logs[tag][-2000:]
    held, reference = pe_by_step(logs["adapted"]), pe_by_step(logs["explicit"])
    assert sorted(held) == list(range(7))
    for step in range(7):
        assert held[step] == pytest.approx(reference[step], rel=1e-12), step
    # D = 0.8 between atoms 1 and 2: the pair 1 2 force on atom 2 is K (1 - 0.8) = 0.2 K
    work = tmp_path / "adapted"
    assert "1 2 50 1 0 0" in (work / "held.data").read_text()
    assert "cannot hold pair 1 2, which was set on its own, changed by fix adapt" in logs["adapted"]
    for tag, start in (("restart", f"read_restart {work / 'held.restart'}\ncomm_modify vel yes\n"),
                       ("data", ADAPT_MIXED.split("region box")[0] + "pair_style meso/visco-elastic\n"
                        f"read_data {work / 'held.data'}\n")):
        probe = start + "run 0\nprint \"PE $(pe:%.15g)\"\n"
        result = run_lmp_meso(probe, tmp_path / tag, nprocs=nprocs, timeout=TIME_BOUND)
        text = (tmp_path / tag / "log.lammps").read_text()
        assert result.returncode == 0, text[-2000:]
        pe = float([l for l in text.splitlines() if l.startswith("PE ")][-1].split()[1])
        assert pe == pytest.approx(reference[6], rel=1e-12), tag


@pytest.mark.parametrize("nprocs", RANKS)
def test_a_pair_coeff_of_a_type_mixes_a_held_pair_again(tmp_path, nprocs):
    """After fix adapt held pair 1 2 at K = 50, 'pair_coeff 1 1' restates type 1: its pairs mix
    again (K 1 2 = sqrt(2000 * 500) = 1000, F = 0.2 K on atom 2).  Fails if the hold outlives
    the new law (F = 10) or if the hold is lost without one (the first force, 10)."""
    script = TWO_ATOMS + """
pair_coeff 1 1 2000 1.0 0 0
pair_coeff 2 2 500 1.0 0 0
variable k equal 50
fix ad all adapt 1 pair meso/visco-elastic K 1 2 v_k reset no
run 1
unfix ad
"""
    assert force_after(script, tmp_path, "held", nprocs)[0] == pytest.approx(50 * 0.2)
    assert force_after(script + "pair_coeff 1 1 2000 1.0 0 0\n", tmp_path, "mixed", nprocs)[0] == \
        pytest.approx(1000 * 0.2)


HEAD_ON = """
units lj
atom_style atomic
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -10 10 -10 10 -10 10
create_box 1 box
create_atoms 1 single -0.8 0 0 units box
create_atoms 1 single 0.8 0 0 units box
mass 1 1.0
pair_style meso/visco-elastic
pair_coeff * * 2000 1.0 0 0
{neighbor}
group left id 1
group right id 2
velocity left set 5 0 0
velocity right set -5 0 0
fix move all nve
timestep {dt!r}
thermo_style custom step ke pe
thermo_modify format float %.15g
thermo 60
run 60
"""


def head_on_kinetic_energy(dt, steps, K=2000.0, De=1.0, x=0.8, v=5.0):
    """Velocity Verlet of the head-on pair, independently of LAMMPS: the kinetic energy after
    `steps` over the one before, with every contact seen."""
    x1, x2, v1, v2 = -x, x, v, -v

    def force_on_2():
        D = x2 - x1
        return K * (De - D) if D < De else 0.0
    f = force_on_2()
    for _ in range(steps):
        v1, v2 = v1 - 0.5 * dt * f, v2 + 0.5 * dt * f
        x1, x2 = x1 + dt * v1, x2 + dt * v2
        f = force_on_2()
        v1, v2 = v1 - 0.5 * dt * f, v2 + 0.5 * dt * f
    return (v1 * v1 + v2 * v2) / (2.0 * v * v)


@pytest.mark.parametrize("nprocs", RANKS)
def test_neighbour_settings_that_miss_a_contact_are_said_and_the_advice_cures_it(tmp_path, nprocs):
    """A head-on IP1 collision at 0.24 dt_c, the atoms 1.6 apart (beyond cutoff + skin) and
    closing at 10: with 'delay 10' (29Sep2021's default) the list is not rebuilt until they
    overlap by 0.16, and the collision gains energy.  The style must say so and name the cure;
    with the cure it must be silent and give the energy of an independent velocity-Verlet
    integration.  Fails if the warning is missing, or if it fires for settings that rebuild
    whenever needed."""
    dt = 0.24 * 2.0 * math.sqrt(0.5 / 2000.0)
    kinetic = {}
    for tag, neighbor in (("delay10", "neigh_modify delay 10 every 1 check yes"),
                          ("cured", "neigh_modify delay 0 every 1 check yes")):
        result = run_lmp_meso(HEAD_ON.format(neighbor=neighbor, dt=dt), tmp_path / tag,
                              nprocs=nprocs, timeout=TIME_BOUND)
        log = (tmp_path / tag / "log.lammps").read_text()
        assert result.returncode == 0, log[-2000:]
        table = thermo_blocks(log)[-1]
        assert table["PotEng"][-1] == 0.0, "the atoms must have separated again"
        kinetic[tag] = table["KinEng"][-1] / table["KinEng"][0]
        warned = "Use 'neigh_modify delay 0 every 1 check yes'" in log
        assert warned == (tag == "delay10"), log[-3000:]
    expected = head_on_kinetic_energy(dt, 60)
    assert kinetic["cured"] == pytest.approx(expected, rel=1e-9)
    assert kinetic["delay10"] > expected + 0.2, "the missed contact must gain energy"


# run_scene: what a Python caller gets wrong is said in Python, before LAMMPS runs anything.
RUN_SCENE_CASES = [
    ("a misspelt keyword", "column-collapse", dict(step=20),
     TypeError, "has no index variable 'step' (did you mean 'steps'?)"),
    ("a keyword of another scene", "ground-rest", dict(columns=4),
     TypeError, "it takes spacing, De, steps"),
    ("an unknown scene name", "column-colapse", dict(steps=10),
     ValueError, "unknown scene 'column-colapse'"),
]


@pytest.mark.parametrize("name,scene,variables,exception,expected", RUN_SCENE_CASES,
                         ids=[c[0] for c in RUN_SCENE_CASES])
def test_run_scene_refuses_what_the_scene_does_not_take(name, scene, variables, exception,
                                                        expected):
    """Before, a misspelt `step=20` ran the full 12,000 steps, and an unknown scene ended the
    Python process through LAMMPS with no message under -screen none.  Fails if run_scene
    hands either to LAMMPS: the scene would run (or the process would end) instead of raising."""
    import meso_luciani
    from conftest import open_lammps
    lmp = open_lammps()
    try:
        with pytest.raises(exception, match=re.escape(expected)):
            meso_luciani.run_scene(lmp, scene, **variables)
        assert lmp.extract_global("ntimestep") == 0 and lmp.get_natoms() == 0
    finally:
        lmp.close()


@pytest.mark.parametrize("scene,variable,value,expected", [
    ("drum", "style", "gran", "in.drum: style is meso or granular, not gran"),
    ("drum", "style", "MESO", "in.drum: style is meso or granular, not MESO"),
    ("repose", "floor", "wall", "in.repose: floor is ground or grains, not wall"),
    ("segregation", "style", "granular", "in.segregation: style is meso or gran, not granular"),
    ("silo-3d", "style", "hooke", "in.silo-3d: style is meso, gran or gran_normal, not hooke"),
    ("silo-3d", "plate_kind", "wall", "in.silo-3d: plate_kind is ground or grains, not wall"),
    ("drop-a-blob", "preset", "jelly", "in.drop-a-blob: no preset jelly (no file "),
    ("drop-a-blob", "preset", "../in", "in.drop-a-blob: no preset ../in (no file "),
    ("drop-a-blob", "dim", "1", "in.drop-a-blob: dim is 2 or 3, not 1"),
    ("paste-on-ground", "jet_push", "maybe", "in.lanes: jet_push is yes or no, not maybe"),
    ("paste-on-ground", "ground_stiffness", "0",
     "in.lanes: ground_stiffness is a factor above 0, not 0")])
def test_a_scene_refuses_a_setting_it_does_not_have(tmp_path, scene, variable, value, expected):
    """examples/<scene>/in.<scene> -var NAME X for an X the scene has not: a clear message, not
    a run of another setting."""
    examples = pathlib.Path(__file__).resolve().parents[2] / "examples"
    script = examples / scene / f"in.{scene}"
    result = run_lmp_meso(script.read_text(), tmp_path,
                          args=["-var", variable, value, "-var", "short", "1", "-var", "image",
                                "no", "-var", "scenes", str(examples)])
    out = result.stdout + (tmp_path / "log.lammps").read_text()
    assert result.returncode != 0 and expected in out
    assert "Loop time" not in out


def test_a_preset_file_without_a_value_is_named(tmp_path, monkeypatch):
    """A preset file (examples/drop-a-blob/presets) that sets no Dv: the scene stops and says
    what a preset must set (LAMMPS 29Aug2024 would stop on the missing variable without a
    word in its log), and meso_luciani.presets, which the explorer reads, names the file and
    what it lacks, instead of a KeyError."""
    from meso_luciani import presets
    folder = tmp_path / "drop-a-blob" / "presets"
    folder.mkdir(parents=True)
    (folder / "honey.in").write_text("variable K index 30\nvariable De index 1.0\n"
                                     "variable Z index 15\nvariable ambient index 0.1\n"
                                     "variable colour index goldenrod\n")
    script = pathlib.Path(__file__).resolve().parents[2] / "examples/drop-a-blob/in.drop-a-blob"
    result = run_lmp_meso(script.read_text(), tmp_path, args=[
        "-var", "scenes", str(tmp_path), "-var", "preset", "honey", "-var", "short", "1"])
    out = result.stdout + result.stderr + (tmp_path / "log.lammps").read_text()
    assert result.returncode != 0 and "must set K, De, Z, Dv, ambient and colour" in out, \
        out[-1500:]
    monkeypatch.setattr(presets, "folder", lambda: folder)
    with pytest.raises(ValueError, match=r"honey\.in sets no Dv"):
        presets.load("honey")


@pytest.mark.parametrize("argv", [["no-such-study"], ["repose", "--jobs", "many"],
                                  ["repose", "--no-such-option"]])
def test_a_bad_study_command_line_stops_with_a_clear_message(argv):
    """python -m meso_luciani.studies with an unknown study, a value that is not a number or
    an unknown option: exit status 2, a message naming what was wrong (and the studies there
    are), no run started and no traceback.  Fails if a bad name fell through to a KeyError."""
    import os
    import subprocess
    import sys
    from conftest import ROOT
    from meso_luciani.studies import REGISTRY
    result = subprocess.run([sys.executable, "-m", "meso_luciani.studies", *argv],
                            env=dict(os.environ, PYTHONPATH=str(ROOT / "python")),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result
    assert "Traceback" not in result.stderr, result.stderr
    if argv[0] not in REGISTRY:
        assert "no study 'no-such-study'" in result.stderr
        assert all(name in result.stderr for name in REGISTRY)
    else:
        assert argv[-1] in result.stderr or "invalid int value" in result.stderr, result.stderr


@pytest.mark.parametrize("argv,expected", [
    (["inputs", "no-such-scene"], "no scene no-such-scene; the scenes are"),
    (["logs"], "unknown command 'logs' (list or inputs)")])
def test_a_bad_scenes_command_line_stops_with_a_clear_message(argv, expected):
    """python -m meso_luciani.scenes (which examples/make-logs.sh reads) with an unknown scene
    or command: exit status 2, a message naming it, nothing on the standard output (so
    make-logs.sh runs no input) and no traceback.  Fails if an unknown scene printed nothing
    and exited 0, as a silent empty list would."""
    import os
    import subprocess
    import sys
    from conftest import ROOT
    result = subprocess.run([sys.executable, "-m", "meso_luciani.scenes", *argv],
                            env=dict(os.environ, PYTHONPATH=str(ROOT / "python")),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and result.stdout == "", result
    assert expected in result.stderr and "Traceback" not in result.stderr, result.stderr


NOT_A_DUMP = "this is no dump\n"
ONE_LAYER = ("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff pp\n0 10\n"
             "0 10\n-0.5 0.5\nITEM: ATOMS id type x y z\n1 1 5 5 0\n")


@pytest.mark.parametrize("name,content,options,status,expected", [
    ("a file that is no dump", NOT_A_DUMP, [], 1, "no frames"),
    ("no such file", None, [], 1, "No such file"),
    ("a 2d dump", ONE_LAYER, [], 1, "a 2d dump (one layer in z)"),
    ("every 0th frame", ONE_LAYER, ["--every", "0"], 2, "--every takes a whole number from 1"),
    ("an unknown format", ONE_LAYER, ["--format", "stl"], 2, "invalid choice: 'stl'")])
def test_a_bad_surface_command_line_stops_with_a_clear_message(tmp_path, name, content, options,
                                                               status, expected):
    """python -m meso_luciani.surface on what it cannot mesh: an exit status (1: the input, 2:
    the options), a message naming the problem, no traceback and no mesh written."""
    import os
    import subprocess
    import sys
    from conftest import ROOT
    dump = tmp_path / "in.dump"
    if content is not None:
        dump.write_text(content)
    result = subprocess.run([sys.executable, "-m", "meso_luciani.surface", str(dump),
                             str(tmp_path / "out"), *options],
                            env=dict(os.environ, PYTHONPATH=str(ROOT / "python")),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == status and expected in result.stderr, result
    assert "Traceback" not in result.stderr and not list(tmp_path.glob("out/*.obj")), name


@pytest.mark.parametrize("content,exception,expected", [
    (None, FileNotFoundError, "no plugin at"),
    (b"#!/bin/sh\necho not a plugin\n", RuntimeError, "is not a LAMMPS plugin"),
    (b"\x7fELF\x00LAMMPS\x008 Apr 2021\x00", RuntimeError,
     "was compiled for LAMMPS 20210408, but this LAMMPS is")])
def test_load_refuses_a_bad_plugin_file_before_loading_it(tmp_path, lmp, content, exception,
                                                         expected):
    """meso_luciani.load(lmp, path): a missing file, a file that is no plugin, a plugin of
    another LAMMPS version: a message naming the file or both versions, and nothing loaded
    (ctypes would raise OSError on the last two).  Fails if a bad file reached dlopen."""
    import meso_luciani
    path = tmp_path / "mesolucianiplugin.so"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(exception, match=re.escape(expected)):
        meso_luciani.load(lmp, path=str(path))
