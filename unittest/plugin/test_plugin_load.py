# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The `plugin load` path for real, in a LAMMPS built from source with the PLUGIN package and
C++ exceptions (cmake/build-lammps.sh).  Run by ctest with that LAMMPS's Python module and
library (PYTHONPATH, LD_LIBRARY_PATH) and MESO_LUCIANI_PLUGIN pointing at the plugin built
against it."""

import os

import pytest
from lammps import lammps

PLUGIN = os.environ["MESO_LUCIANI_PLUGIN"]

TWO_ATOMS = """
units lj
atom_style atomic
atom_modify map array
region box block -3 3 -3 3 -3 3
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.6 0 0 units box
mass 1 1.0
pair_style meso/visco-elastic
pair_coeff 1 1 10 1.0 0 0
run 0
"""


def open_lammps():
    return lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def force_on_second(lmp):
    f = lmp.gather_atoms("f", 1, 3)
    return f[3]


@pytest.fixture
def lmp():
    instance = open_lammps()
    yield instance
    instance.close()    # also unloads the process's plugins (29Sep2021)


def test_plugin_load_registers_every_style(lmp):
    assert "PLUGIN" in lmp.installed_packages
    lmp.command(f"plugin load {PLUGIN}")
    lmp.commands_string(TWO_ATOMS)
    assert force_on_second(lmp) == pytest.approx(10 * 0.4)
    lmp.command("fix floor all meso/ground z -5 0.5 10 1 0 0")
    lmp.command("fix move all meso/nve")
    lmp.command("run 10")


def test_unload_and_reload_in_one_process(lmp):
    lmp.command(f"plugin load {PLUGIN}")
    lmp.command("plugin unload pair meso/visco-elastic")
    with pytest.raises(Exception, match="Unrecognized pair style 'meso/visco-elastic'"):
        lmp.command("pair_style meso/visco-elastic")
    lmp.command(f"plugin load {PLUGIN}")
    lmp.commands_string(TWO_ATOMS)
    assert force_on_second(lmp) == pytest.approx(10 * 0.4)


def test_two_instances_in_one_process():
    """29Sep2021 keeps one process-wide plugin list: a second live instance's `plugin load` of
    the same file is ignored ("Ignoring load ..."), so that instance registers the styles with
    meso_luciani.load() instead.  Close the later instance first: closing an instance unloads
    every plugin of the process."""
    import meso_luciani
    first = open_lammps()
    second = open_lammps()
    try:
        first.command(f"plugin load {PLUGIN}")
        second.command(f"plugin load {PLUGIN}")
        with pytest.raises(Exception, match="Unrecognized pair style"):
            second.command("pair_style meso/visco-elastic")
        meso_luciani.load(second)
        first.commands_string(TWO_ATOMS)
        second.commands_string(TWO_ATOMS.replace("0.6 0 0", "0.5 0 0"))
        assert force_on_second(first) == pytest.approx(4.0)
        assert force_on_second(second) == pytest.approx(5.0)
    finally:
        second.close()
        first.close()


@pytest.mark.parametrize("line,message", [
    ("pair_coeff 1 1 -10 1.0 0 0", "K must be >= 0"),
    ("pair_coeff 1 1 10 1.0 0 1 2", "exactly 4 values"),
    ("pair_style meso/visco-elastic dtcheck maybe", "unknown dtcheck policy 'maybe'"),
])
def test_errors_are_exceptions_in_process(lmp, line, message):
    lmp.command(f"plugin load {PLUGIN}")
    lmp.commands_string(TWO_ATOMS)
    with pytest.raises(Exception, match=message):
        lmp.command(line)


# ---------------------------------------------------------------------------
# LAMMPS_PLUGIN_PATH: LAMMPS (from 2022) loads every *plugin.so of these folders when an
# instance is created, and again after `clear`, which re-creates the instance's style tables.
# An explicit `plugin load` is not repeated by `clear`.  Measured here, in a subprocess each,
# so that the environment variable is read at start-up as a user's would be.

import pathlib
import subprocess
import sys

CLEAR_SCRIPT = """
from lammps import lammps
lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
{load}
lmp.command("pair_style meso/visco-elastic")
lmp.command("clear")
try:
    lmp.command("pair_style meso/visco-elastic")
    print("AFTER CLEAR: present")
except Exception as error:
    print("AFTER CLEAR:", error)
lmp.close()
"""


def run_python(code, plugin_path=None):
    env = dict(os.environ)
    env.pop("LAMMPS_PLUGIN_PATH", None)
    if plugin_path:
        env["LAMMPS_PLUGIN_PATH"] = plugin_path
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env=env, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


def test_plugin_path_autoloads_and_survives_clear():
    out = run_python(CLEAR_SCRIPT.format(load=""), plugin_path=str(pathlib.Path(PLUGIN).parent))
    assert "AFTER CLEAR: present" in out, out


def test_explicit_plugin_load_is_gone_after_clear():
    out = run_python(CLEAR_SCRIPT.format(load=f'lmp.command("plugin load {PLUGIN}")'))
    assert "AFTER CLEAR:" in out and "Unrecognized pair style 'meso/visco-elastic'" in out, out


def test_plugin_path_gives_every_style_to_lmp_across_clear(tmp_path):
    """The lmp binary of that LAMMPS, no `plugin load` in the input: the styles are there from
    the start and after `clear`, and the plugin's numbers are the ones a `plugin load` gives."""
    script = TWO_ATOMS.replace("run 0", "") + """
fix floor all meso/ground z -2.5 0.5 10 1 0 0
fix move all meso/nve
compute c all meso/contacts
run 0
print "FORCE $(fx[2])"
clear
""" + TWO_ATOMS.replace("0.6 0 0", "0.5 0 0") + """
print "FORCE $(fx[2])"
"""
    (tmp_path / "in.clear").write_text(script)
    env = dict(os.environ, LAMMPS_PLUGIN_PATH=str(pathlib.Path(PLUGIN).parent))
    result = subprocess.run([os.environ["MESO_LUCIANI_LMP"], "-in", "in.clear", "-log", "none",
                             "-nocite"], cwd=tmp_path, capture_output=True, text=True, env=env,
                            timeout=120)
    assert result.returncode == 0, result.stdout[-3000:]
    forces = [float(line.split()[1]) for line in result.stdout.splitlines()
              if line.startswith("FORCE")]
    assert forces == pytest.approx([4.0, 5.0])
    assert result.stdout.count("Loaded 1 plugins from") == 2


# ---------------------------------------------------------------------------
# The /omp variants in the plugin: built in where the LAMMPS it is built for has the OPENMP
# package (CMakeLists.txt, MESO_PLUGIN_OPENMP), left out where it has not.

OMP_PILE = """
units lj
dimension 2
atom_style atomic
atom_modify map array
comm_modify vel yes
lattice sq 1.0
region box block 0 16 -2 14 -0.5 0.5
create_box 1 box
region slab block 0 16 0 8 -0.5 0.5
create_atoms 1 region slab
mass 1 1.0
velocity all create 0.05 4928459 loop geom
pair_style meso/visco-elastic
pair_coeff 1 1 100 1.2 2 1.5
fix floor all meso/ground y -0.6 0.5 100 2 0 0
fix fall all gravity 1.0 vector 0 -1 0
fix move all nve
fix flat all enforce2d
thermo_style custom step pe ke press f_floor
thermo_modify format float %.15g
run 100
info fixes out log
"""


def pile_after_100_steps(tmp_path, name, flags):
    log = tmp_path / f"log.{name}"
    instance = lammps(cmdargs=["-log", str(log), "-screen", "none", "-nocite", *flags])
    try:
        instance.command(f"plugin load {PLUGIN}")
        instance.commands_string(OMP_PILE)
        forces = list(instance.gather_atoms("f", 1, 3))
    finally:
        instance.close()    # which flushes the log
    return forces, log.read_text()


def test_the_omp_variants_come_with_the_plugin_where_lammps_has_openmp(tmp_path):
    """Where LAMMPS has OPENMP, `-sf omp -pk omp 2` runs the plugin's pair and ground /omp
    variants (the neighbour list LAMMPS reports is theirs) and every force and thermo value
    equals the plain styles' within 1e-10 relative.  Where it has not, the plugin (without
    them) still loads and `-sf omp` is not accepted.  Fails if the plugin were built without
    the variants for a LAMMPS with OPENMP, or with them for one without (it would not load)."""
    probe = open_lammps()
    try:
        has_openmp = "OPENMP" in probe.installed_packages
        probe.command(f"plugin load {PLUGIN}")
        assert probe.has_style("pair", "meso/visco-elastic/omp") == has_openmp
        assert probe.has_style("fix", "meso/ground/omp") == has_openmp
    finally:
        probe.close()
    if not has_openmp:
        return
    plain, plain_log = pile_after_100_steps(tmp_path, "plain", [])
    threaded, omp_log = pile_after_100_steps(tmp_path, "omp", ["-sf", "omp", "-pk", "omp", "2"])
    assert "pair meso/visco-elastic/omp" in omp_log, omp_log[-2000:]
    assert "style = meso/ground/omp" in omp_log, omp_log[-2000:]
    assert "set 2 OpenMP thread(s) per MPI task" in omp_log, omp_log[-2000:]
    assert threaded == pytest.approx(plain, rel=1e-10, abs=1e-12)
    rows = [[float(word) for word in line.split()] for log in (plain_log, omp_log)
            for line in log.splitlines() if line.split()[:1] == ["100"]]
    assert len(rows) == 2 and rows[1] == pytest.approx(rows[0], rel=1e-10), rows


def test_the_readmes_own_lammps_commands_build_a_plugin_that_loads(tmp_path):
    """The README's path for a user's own LAMMPS, run as written: `cmake -S . -B build-mine
    -DLAMMPS_BUILD_DIR=<its build folder>` then `cmake --build build-mine`, against this lane's
    29Aug2024 build folder (the one its lmp is in).  The plugin it makes loads with `plugin
    load` and computes the two-atom force.  Fails if the build folder did not give the headers,
    the library or the size define (a wrong one would fail to link or load)."""
    import pathlib
    import subprocess
    root = pathlib.Path(__file__).resolve().parents[2]
    lammps_build = os.path.dirname(os.environ["MESO_LUCIANI_LMP"])
    build = tmp_path / "build-mine"
    configured = subprocess.run(["cmake", "-S", str(root), "-B", str(build),
                                 f"-DLAMMPS_BUILD_DIR={lammps_build}", "-DBUILD_TESTING=OFF"],
                                capture_output=True, text=True, timeout=300)
    assert configured.returncode == 0, configured.stdout[-2000:] + configured.stderr[-2000:]
    assert f"from the LAMMPS build {lammps_build}" in configured.stdout
    built = subprocess.run(["cmake", "--build", str(build), "-j", "2", "--target",
                            "mesolucianiplugin"], capture_output=True, text=True, timeout=900)
    assert built.returncode == 0, built.stdout[-3000:] + built.stderr[-2000:]
    instance = open_lammps()
    try:
        instance.command(f"plugin load {build / 'mesolucianiplugin.so'}")
        instance.commands_string(TWO_ATOMS)
        assert force_on_second(instance) == pytest.approx(10 * 0.4)
    finally:
        instance.close()
