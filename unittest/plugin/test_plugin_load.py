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
