# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Hard cases stay numerically stable: no NaN or inf, no lost atoms, energy bounded where it
must be, momentum conserved to round-off; each under 1 rank and 2 ranks.

The critical step dt_c quoted in the scenes is the velocity-Verlet limit derived in
src/MESO-LUCIANI/meso_law.h (doc/accuracy.md), recomputed in Python, independently of the C++.
"""

import re

import numpy as np
import pytest

from conftest import run_lmp_meso, thermo_blocks
from meso_luciani.timestep import critical_timestep

RANKS = [1, 2]


MONITOR = """
compute ke all ke
variable px equal mass(all)*vcm(all,x)
variable py equal mass(all)*vcm(all,y)
variable pz equal mass(all)*vcm(all,z)
variable etot equal pe+c_ke
thermo_style custom step atoms v_etot v_px v_py v_pz pe c_ke {extra}
thermo_modify norm no {lost}
thermo {every}
"""


def run_case(tmp_path, nprocs, script, steps, every=None, extra="", expect_ok=True):
    every = every or max(1, steps // 50)
    lost = "lost ignore" if "thermo_modify lost ignore" in script else ""
    text = script + MONITOR.format(every=every, extra=extra, lost=lost) + f"run {steps}\n"
    result = run_lmp_meso(text, tmp_path / f"np{nprocs}", nprocs=nprocs)
    log = (tmp_path / f"np{nprocs}" / "log.lammps").read_text()
    if expect_ok:
        assert result.returncode == 0, log[-3000:]
    table = thermo_blocks(log)[-1] if thermo_blocks(log) else {}
    return table, log, result


def assert_healthy(table, natoms, momentum_atol=1e-9):
    for name, column in table.items():
        assert np.isfinite(column).all(), f"{name} is not finite"
    assert np.all(table["Atoms"] == natoms), "atoms were lost"
    for p in ("v_px", "v_py", "v_pz"):
        np.testing.assert_allclose(table[p], table[p][0], atol=momentum_atol, err_msg=p)


def plane2d(xhi, yhi, ntypes=1):
    """The preamble of the 2d scenes: periodic, ghost velocities, atom map."""
    return f"""units lj
dimension 2
atom_style atomic
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 {xhi} 0 {yhi} -0.5 0.5
create_box {ntypes} box
"""


def box3d(size, boundary="p p p"):
    return f"""units lj
atom_style atomic
atom_modify map array
boundary {boundary}
comm_modify vel yes
region box block 0 {size} 0 {size} 0 {size}
create_box 1 box
mass 1 1.0
"""


@pytest.mark.parametrize("nprocs", RANKS)
def test_coincident_pairs_and_a_cluster_of_fifty(tmp_path, nprocs):
    K, Z = 2000.0, 10.0
    # 50 atoms on one point: each has 49 contacts, so sqrt(49) = 7 below the pair limit.
    dt = critical_timestep(K, Z, 0.5) / 7 / 4
    atoms = "\n".join("create_atoms 1 single 4.0 4.0 4.0 units box" for _ in range(50))
    atoms += "\ncreate_atoms 1 single 1.5 1.5 1.5 units box\ncreate_atoms 1 single 1.5 1.5 1.5 units box"
    script = box3d(8.0) + atoms + f"""
pair_style meso/visco-elastic
pair_coeff 1 1 {K} 1.0 {Z} 1.0
neigh_modify delay 0 every 1 check yes one 5000 page 100000
fix move all nve
timestep {dt}
"""
    table, log, _ = run_case(tmp_path, nprocs, script, 4000)
    assert_healthy(table, 52)
    e = table["v_etot"]
    assert e[0] > 1e5, "the cluster starts fully compressed"
    assert np.all(np.diff(e) <= 1e-9 * e[0]), "dissipative: energy never grows"
    assert e[-1] < 0.01 * e[0], "the cluster has spread out"


def linked_pair(K, Z, dt, D=1.1, policy=""):
    """Two atoms held by a spring (and dashpot) that never let go: pieces on [0, 3)."""
    return f"""units lj
atom_style atomic
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -200 200 -5 5 -5 5
create_box 1 box
create_atoms 1 single {-D / 2} 0 0 units box
create_atoms 1 single {D / 2} 0 0 units box
mass 1 1.0
pair_style meso/visco-elastic {policy}
pair_coeff 1 1 elastic {K} 1.0 0 3 {f"viscous {Z} 0 3" if Z else ""}
variable D equal x[2]-x[1]
fix move all nve
timestep {dt}
"""


@pytest.mark.parametrize("nprocs", RANKS)
def test_stiff_spring_at_0_9_dt_c_stays_bounded_for_1e5_steps(tmp_path, nprocs):
    K = 1.0e5
    dt = 0.9 * critical_timestep(K, 0.0, 0.5)
    table, log, _ = run_case(tmp_path, nprocs, linked_pair(K, 0.0, dt), 100000, every=1000,
                             extra="v_D")
    assert_healthy(table, 2, momentum_atol=1e-12)
    stretch = np.abs(table["v_D"] - 1.0)
    assert stretch.max() < 0.5, "bounded: the amplitude never grows far past its start of 0.1"
    assert stretch[-20:].max() < 2 * max(stretch[:20].max(), 0.1)
    assert "0.9 dt_c" in log and "above the warn threshold 0.5" in log


def gas_stability_bench():
    """bench/accuracy/gas_stability.py, the many-collision measurement, as a module."""
    import importlib.util
    import pathlib
    path = pathlib.Path(__file__).resolve().parents[2] / "bench" / "accuracy" / "gas_stability.py"
    spec = importlib.util.spec_from_file_location("gas_stability", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_gas_runs_away_at_the_many_collision_limit_the_advice_quotes(tmp_path):
    """The advice says an undamped gas gains energy without bound from 0.6 dt_c, though one
    contact is stable to 1 dt_c.  Measured here as the bench measures it, small and short
    (100 atoms, 30 time units, 3 seeds): the energy drift per collision must lie above the
    criterion (doubling within 100 collisions) at 0.6 dt_c and not at 0.3 or 0.5, so the
    limit is 0.6; and the pair style's warning at 0.6 dt_c must say so.  Fails if the gas at
    0.6 keeps its energy (the quoted limit would be wrong), or if the advice is silent there."""
    from conftest import LMP_MESO, TARGET
    if TARGET != "debian":
        pytest.skip("measured with build/lmp-meso (the Debian lane); the physics is the same")
    bench = gas_stability_bench()
    rows = bench.measure(LMP_MESO, [0.3, 0.5, 0.6], [11, 23, 37], 30.0, 100, tmp_path)
    table, limit = bench.summary(rows)
    assert limit == 0.6, table
    (tmp_path / "advice").mkdir()
    (tmp_path / "advice" / "in.gas").write_text(
        bench.gas_script(100, 0.6 * bench.DT_C, 0.1, 11).replace("dtcheck no", "dtcheck warn"))
    result = run_lmp_meso((tmp_path / "advice" / "in.gas").read_text(), tmp_path / "advice")
    log = (tmp_path / "advice" / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    assert "above the warn threshold 0.5 (one contact is stable up to 1 dt_c, but an undamped " \
           "gas of repeated collisions was measured to gain energy without bound from 0.6 dt_c)" \
           in log, log[-3000:]


@pytest.mark.parametrize("nprocs", RANKS)
def test_stiff_spring_at_1_2_dt_c_blows_up_and_the_advice_said_so(tmp_path, nprocs):
    K = 1.0e5
    dt = 1.2 * critical_timestep(K, 0.0, 0.5)
    # once the pair flies apart the atoms leave the box: that is the blow-up, not a failure
    script = linked_pair(K, 0.0, dt) + "thermo_modify lost ignore\n"
    table, log, _ = run_case(tmp_path, nprocs, script, 300, every=10, extra="v_D")
    assert "1.2 dt_c, above 1: the run is likely unstable" in log
    assert np.nanmax(np.abs(table["v_D"] - 1.0)) > 1.5, "1.2 dt_c must actually blow up"
    # The same under dtcheck error: the run does not start.
    _, log, result = run_case(tmp_path / "error", nprocs,
                              linked_pair(K, 0.0, dt, policy="dtcheck error"), 300,
                              expect_ok=False)
    assert result.returncode != 0
    assert "ERROR: pair_style meso/visco-elastic: dt = " in log and "(dtcheck error)" in log


@pytest.mark.parametrize("nprocs", RANKS)
def test_overdamped_dashpot_near_its_limit(tmp_path, nprocs):
    """K = 0, Z dt / mu = 1.9: the relative velocity alternates in sign and decays."""
    Z, mu = 50.0, 0.5
    dt = 0.95 * critical_timestep(0.0, Z, mu)
    script = linked_pair(0.0, Z, dt).replace("elastic 0.0 1.0 0 3 ", "").replace(
        "fix move all nve", "velocity all set 0 0 0\nset atom 1 vx 1.0\nvariable vr equal vx[2]-vx[1]\nfix move all nve")
    table, log, _ = run_case(tmp_path, nprocs, script, 200, every=1, extra="v_vr")
    assert_healthy(table, 2, momentum_atol=1e-12)
    vr = np.abs(table["v_vr"])
    assert vr[-1] < 1e-4 * vr[0]
    assert "0.95 dt_c" in log


@pytest.mark.parametrize("nprocs", RANKS)
def test_high_speed_head_on_jets(tmp_path, nprocs):
    """Two 2d jets meet at 80 units/time: v / omega = 1.3 De, far past half the threshold."""
    K, Z = 2000.0, 10.0
    dt = critical_timestep(K, Z, 0.5) / 20
    script = plane2d(60, 20) + f"""lattice sq 1.0
region left block 5 15 5 15 -0.1 0.1 units box
region right block 35 45 5.5 15.5 -0.1 0.1 units box
create_atoms 1 region left
create_atoms 1 region right
mass 1 1.0
group left region left
group right region right
velocity left set 40 0 0
velocity right set -40 0 0
pair_style meso/visco-elastic
pair_coeff 1 1 {K} 1.0 {Z} 1.0
neigh_modify delay 0 every 1 check yes
fix move all nve
fix flat all enforce2d
timestep {dt}
"""
    table, log, _ = run_case(tmp_path, nprocs, script, 4000)
    natoms = int(table["Atoms"][0])
    assert natoms == 231    # 11 x 11 and 11 x 10 lattice points
    assert_healthy(table, natoms, momentum_atol=1e-8)
    e = table["v_etot"]
    assert e.max() <= e[0] * (1 + 1e-3), "dissipative: energy bounded by its start"
    assert e[-1] < 0.9 * e[0], "the jets did collide"


@pytest.mark.parametrize("nprocs", RANKS)
def test_dense_compression_to_twice_close_packing(tmp_path, nprocs):
    """A 2d hexagonal close packing (spacing De = 1) squeezed to half its area."""
    K, Z = 2000.0, 5.0
    dt = critical_timestep(K, Z, 0.5) / 40
    script = f"""units lj
dimension 2
atom_style atomic
atom_modify map array
boundary p p p
comm_modify vel yes
lattice hex {2 / np.sqrt(3)}
region box block 0 12 0 7 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass 1 1.0
pair_style meso/visco-elastic
pair_coeff 1 1 {K} 1.0 {Z} 1.0
neigh_modify delay 0 every 1 check yes one 5000
fix move all nve
fix flat all enforce2d
fix squeeze all deform 1 x scale {1 / np.sqrt(2)} y scale {1 / np.sqrt(2)} remap x
timestep {dt}
"""
    table, log, _ = run_case(tmp_path, nprocs, script, 6000, extra="press")
    natoms = int(table["Atoms"][0])
    assert_healthy(table, natoms, momentum_atol=1e-8)
    assert table["Press"][-1] > 100 * max(abs(table["Press"][0]), 1.0), "it is compressed"
    assert np.all(table["PotEng"] >= 0)


@pytest.mark.parametrize("nprocs", RANKS)
def test_fast_atoms_cross_periodic_boundaries(tmp_path, nprocs):
    script = box3d(6.0) + """
create_atoms 1 random 40 17 NULL
velocity all create 400.0 5 loop geom
pair_style meso/visco-elastic
pair_coeff 1 1 2000 0.5 10 0.5
neigh_modify delay 0 every 1 check yes
fix move all nve
timestep 0.002
"""
    table, log, _ = run_case(tmp_path, nprocs, script, 3000)
    assert_healthy(table, 40, momentum_atol=1e-8)
    # they travelled many box lengths: about 25 units/time for 6 time units
    assert "Dangerous builds = 0" in log


@pytest.mark.parametrize("nprocs", RANKS)
@pytest.mark.parametrize("policy", ["error", "warn", "ignore"])
def test_atoms_leaving_a_non_periodic_box(tmp_path, nprocs, policy):
    script = box3d(6.0, "f f f") + """
create_atoms 1 single 1.0 3.0 3.0 units box
create_atoms 1 single 3.0 3.0 3.0 units box
create_atoms 1 single 5.0 3.0 3.0 units box
set atom 3 vx 20.0
pair_style meso/visco-elastic
pair_coeff 1 1 2000 0.5 0 0
fix move all nve
timestep 0.002
"""
    text = script + MONITOR.format(every=10, extra="", lost=f"lost {policy}")
    result = run_lmp_meso(text + "run 200\n", tmp_path / f"np{nprocs}", nprocs=nprocs)
    out = result.stdout + result.stderr
    log = (tmp_path / f"np{nprocs}" / "log.lammps").read_text()
    if policy == "error":
        assert result.returncode != 0 and "ERROR: Lost atoms: original 3 current 2" in out
    else:
        assert result.returncode == 0, log[-2000:]
        table = thermo_blocks(log)[-1]
        assert table["Atoms"][0] == 3 and table["Atoms"][-1] == 2
        assert np.isfinite(table["v_etot"]).all()
        assert ("WARNING: Lost atoms: original 3 current 2" in out) == (policy == "warn")


@pytest.mark.parametrize("nprocs", RANKS)
def test_force_discontinuity_at_a_threshold_costs_bounded_energy(tmp_path, nprocs):
    """F jumps from 50 to 0 at D = 1 (the piece ends while still stretched): Verlet then errs by
    about F_jump * |Ddot| * dt per crossing, first order in dt and bounded."""
    drifts = []
    for divisor in (20, 40):
        dt = critical_timestep(100.0, 0.0, 0.5) / divisor
        script = box3d(8.0) + f"""
lattice sc 0.125
create_atoms 1 box
velocity all create 1.0 11 loop geom
pair_style meso/visco-elastic
pair_coeff 1 1 elastic 100 0.5 0 1.0
neigh_modify delay 0 every 1 check yes
fix move all nve
timestep {dt}
"""
        table, log, _ = run_case(tmp_path / f"dt{divisor}", nprocs, script, 40 * divisor, every=divisor)
        assert_healthy(table, 64, momentum_atol=1e-9)
        e = table["v_etot"]
        drifts.append(np.abs(e - e[0]).max() / e[0])
    assert drifts[0] < 0.2 and drifts[1] < 0.2
    assert drifts[1] < 0.75 * drifts[0], "the jump error shrinks with dt"


@pytest.mark.parametrize("nprocs", RANKS)
def test_mass_ratio_1000(tmp_path, nprocs):
    K, Z = 2000.0, 10.0
    dt = critical_timestep(K, Z, 0.5) / 10    # the light-light pair is the stiffest
    script = plane2d(30, 30, ntypes=2) + f"""lattice sq 0.8
create_atoms 1 box
create_atoms 2 single 3.0 15.0 0.0 units box
mass 1 1.0
mass 2 1000.0
group heavy type 2
velocity all create 0.5 3 loop geom
velocity heavy set 5 0 0
pair_style meso/visco-elastic
pair_coeff 1 1 {K} 1.0 {Z} 1.0
pair_coeff 2 2 {K} 3.0 {Z} 3.0
neigh_modify delay 0 every 1 check yes
fix move all nve
fix flat all enforce2d
timestep {dt}
"""
    table, log, _ = run_case(tmp_path, nprocs, script, 3000)
    natoms = int(table["Atoms"][0])
    assert_healthy(table, natoms, momentum_atol=1e-8)
    assert "types 1 1: K = 2000" in log
    e = table["v_etot"]
    assert e.max() <= e[0] * (1 + 1e-3)


@pytest.mark.parametrize("policy,printed", [("", True), ("dtcheck warn", True), ("dtcheck no", False)])
def test_dtcheck_no_is_silent(tmp_path, policy, printed):
    K = 1.0e5
    dt = 0.9 * critical_timestep(K, 0.0, 0.5)
    _, log, _ = run_case(tmp_path, 1, linked_pair(K, 0.0, dt, policy=policy), 10)
    assert ("critical velocity-Verlet time step" in log) == printed
    assert ("WARNING" in log) == printed


def test_per_atom_masses_use_the_smallest_mass(tmp_path):
    """atom_style sphere: the reduced mass of the lightest atoms of the pair's types, on all
    ranks."""
    script = """units lj
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single -0.3 0 0 units box
create_atoms 1 single 0.4 0 0 units box
set atom 1 mass 8.0
set atom 2 mass 2.0
pair_style meso/visco-elastic
pair_coeff 1 1 100 1.0 0 0
fix move all nve
timestep 0.001
"""
    _, log, _ = run_case(tmp_path, 2, script, 10)
    # mu = 2.0 / 2: dt_c = 2 / sqrt(100 / 1)
    assert ("dt_c = 0.2 (types 1 1: K = 100, Z = 0, lightest per-atom masses 2 and 2, "
            "reduced mass 1)") in log


def poured_scene(dt, policy):
    """Grains of diameter 1 and density 1 (mass pi/6, fix pour's own rule in 3d) poured onto a
    meso/ground floor and a second, higher shelf: the box is empty when the run starts."""
    return f"""units lj
atom_style sphere
boundary p p f
comm_modify vel yes
region box block 0 8 0 8 0 20
create_box 1 box
pair_style meso/visco-elastic {policy}
pair_coeff 1 1 2000 1.0 10 1.0
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
region slab block 0 8 0 8 12 19 units box
fix gravity all gravity 1.0 vector 0 0 -1
fix ins all pour 60 1 4767548 region slab diam one 1.0 dens 1.0 1.0 vol 0.2 50
fix floor all meso/ground z 0 1.0 2000 1.0 10 1.0 {policy}
fix shelf all meso/ground z -5 1.0 2000 1.0 10 1.0 {policy}
fix move all nve
timestep {dt}
"""


GRAIN_MASS = np.pi / 6                   # density 1 x the volume of a sphere of diameter 1
POURED_DT_C = critical_timestep(2000.0, 10.0, GRAIN_MASS / 2)    # two grains in contact


@pytest.mark.parametrize("nprocs,fraction", [(1, 1.4), (2, 1.4), (1, 0.1)])
def test_poured_scene_advice_follows_the_atoms_that_arrive(tmp_path, nprocs, fraction):
    """At setup the box is empty, so there is no limit yet; when fix pour inserts its grains
    (step 1) the advice is made again from their per-atom mass (and warns at 1.4 dt_c, not at
    0.1 dt_c), each line naming who speaks: the pair style and each floor by its fix ID."""
    dt = fraction * POURED_DT_C
    _, log, _ = run_case(tmp_path, nprocs, poured_scene(dt, "dtcheck warn"), 60, expect_ok=True)
    assert "pair_style meso/visco-elastic: no atoms yet to give a mass" in log
    assert "fix meso/ground floor: its group has no atoms yet" in log
    advice = re.search(r"pair_style meso/visco-elastic \(step 1\): critical velocity-Verlet "
                       r"time step dt_c = (\S+) \(types 1 1: K = 2000, Z = 10, lightest "
                       r"per-atom masses (\S+) and (\S+), reduced mass (\S+)\)", log)
    assert advice, log[-3000:]
    dt_c, m1, m2, mu = (float(v) for v in advice.groups())
    np.testing.assert_allclose([m1, m2, mu], [GRAIN_MASS, GRAIN_MASS, GRAIN_MASS / 2], rtol=1e-5)
    np.testing.assert_allclose(dt_c, POURED_DT_C, rtol=1e-5)
    warned = re.search(r"WARNING: pair_style meso/visco-elastic \(step 1\): dt = \S+ is 1\.4 "
                       r"dt_c", log)
    assert bool(warned) == (fraction > 1.0), log[-3000:]
    assert ("WARNING" in log) == (fraction > 1.0), log[-3000:]
    for floor in ("floor", "shelf"):    # a grain on the ground alone: the reduced mass is m
        line = re.search(rf"fix meso/ground {floor} \(step 1\): critical velocity-Verlet time "
                         rf"step dt_c = (\S+) \(one contact: .*m = (\S+)\)", log)
        assert line, (floor, log[-3000:])
        np.testing.assert_allclose(float(line.group(1)),
                                   critical_timestep(2000.0, 10.0, GRAIN_MASS), rtol=1e-5)


@pytest.mark.parametrize("nprocs", RANKS)
def test_poured_scene_under_dtcheck_error_stops_before_an_unstable_step(tmp_path, nprocs):
    """Under dtcheck error the run stops in the force evaluation of the step the grains arrive
    (step 1), before they take a single step with dt = 1.4 dt_c; on 2 ranks both stop."""
    dt = 1.4 * POURED_DT_C
    _, log, result = run_case(tmp_path, nprocs, poured_scene(dt, "dtcheck error"), 60,
                              expect_ok=False)
    assert result.returncode != 0
    output = log + result.stdout + result.stderr
    assert re.search(r"ERROR.*pair_style meso/visco-elastic \(step 1\): dt = \S+ is 1\.4 dt_c, "
                     r"above the error threshold 1 \(dtcheck error\)", output), output[-3000:]


@pytest.mark.parametrize("policy", ["dtcheck warn", "dtcheck error"])
def test_fix_adapt_that_stiffens_past_the_limit_is_caught_during_the_run(tmp_path, policy):
    """fix adapt ramps K from 100 to 25000 over 1000 steps at a dt fine for K = 100: the
    advice is made again as K grows, said only when it is news (not every step), and the
    warning (or error) comes at the step where dt first exceeds dt_c, within a step."""
    K0, K1, steps = 100.0, 25000.0, 1000
    dt = 0.5 * critical_timestep(5000.0, 0.0, 0.5)      # 1.0 dt_c at K = 20000, step 799
    # apart, so that the ramp pumps no energy into a contact: the advice is about the law
    script = plane2d(10, 10) + f"""create_atoms 1 single 2.5 5 0 units box
create_atoms 1 single 7.5 5 0 units box
mass 1 1.0
pair_style meso/visco-elastic {policy}
pair_coeff 1 1 {K0} 1.0 0 0
variable K equal {K0}+({K1}-{K0})*step/{steps}
fix ramp all adapt 1 pair meso/visco-elastic K 1 1 v_K
fix move all nve
fix flat all enforce2d
timestep {dt}
"""
    table, log, result = run_case(tmp_path, 1, script, steps, expect_ok=(policy == "dtcheck warn"))
    # dt = dt_c(K) where 2 sqrt(mu/K) = dt, mu = 1/2: K = 2 / dt^2
    crossing_step = int(np.ceil((2.0 / dt ** 2 - K0) / (K1 - K0) * steps))
    said = re.findall(r"pair_style meso/visco-elastic \(step (\d+)\): critical", log)
    assert 3 <= len(said) < 100, f"the advice was said {len(said)} times"
    above = re.search(r"(WARNING|ERROR).*pair_style meso/visco-elastic \(step (\d+)\): dt = \S+ "
                      r"is (\S+) dt_c, above (the error threshold )?1\b",
                      log + result.stdout + result.stderr)
    assert above, log[-3000:]
    assert abs(int(above.group(2)) - crossing_step) <= 1, (above.group(0), crossing_step)
    if policy == "dtcheck error":
        assert result.returncode != 0 and above.group(1) == "ERROR"
