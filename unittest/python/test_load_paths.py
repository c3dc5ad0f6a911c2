# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The Python and launcher load paths (`plugin load` is tested in C++ and in unittest/plugin),
and the shipped scenes in short mode."""

import os
import subprocess
import sys

import pytest

import meso_luciani
from conftest import LMP_MESO, MPI_ENV, ROOT, TARGET, debian_only, gathered, run_lmp_meso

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


def test_the_suite_runs_in_the_lammps_it_was_asked_for(tmp_path, lmp):
    """debian: Debian's LAMMPS (no PLUGIN, no exceptions); plugin: the one built from source,
    in process and for scripts, with the styles from `plugin load`."""
    plugin = TARGET == "plugin"
    assert ("PLUGIN" in lmp.installed_packages) == plugin
    assert bool(lmp.has_exceptions) == plugin
    result = run_lmp_meso(TWO_ATOMS, tmp_path)
    assert result.returncode == 0, result.stdout[-2000:]
    assert ("Loading plugin: Luciani thresholded visco-elastic pair style" in result.stdout) == plugin


def test_the_plugin_was_compiled_for_the_lammps_it_runs_in(lmp):
    """The build reads the version from the target tree's version.h; meso_lammps_compat.h picks
    its API branch from it.  Both must match the LAMMPS that runs it (29Sep2021 in the Debian
    lane, 29Aug2024 in the plugin lane), so each branch runs on the version it serves."""
    version, api = meso_luciani.compiled_for()
    assert version == lmp.version()
    assert api == ("24Mar2022+" if version >= 20220324 else "29Sep2021")
    expected = {"debian": 20210929, "plugin": int(os.environ.get("MESO_EXPECT_LAMMPS", version))}
    assert version == expected[TARGET]


def test_python_load_registers_the_pair_style(lmp):
    assert ("pair", "meso/visco-elastic") in meso_luciani.styles()
    lmp.commands_string(TWO_ATOMS)
    assert gathered(lmp, "f")[1][0] == pytest.approx(10 * 0.4)


def test_load_again_after_clear(lmp):
    lmp.commands_string(TWO_ATOMS)
    lmp.command("clear")
    meso_luciani.load(lmp)
    meso_luciani.load(lmp)    # twice is harmless
    lmp.commands_string(TWO_ATOMS.replace("0.6 0 0", "0.5 0 0"))
    assert gathered(lmp, "f")[1][0] == pytest.approx(10 * 0.5)


def test_clear_without_load_loses_the_styles(tmp_path):
    """The documented 29Sep2021 behaviour that makes load() after clear necessary."""
    script = ("from lammps import lammps\nimport meso_luciani\n"
              "lmp = lammps(cmdargs=['-log', 'none', '-nocite'])\nmeso_luciani.load(lmp)\n"
              "lmp.command('clear')\nlmp.command('pair_style meso/visco-elastic')\n")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            env=dict(os.environ), timeout=120)
    assert result.returncode != 0
    assert "Unrecognized pair style 'meso/visco-elastic'" in result.stdout + result.stderr


def test_load_rejects_a_non_lammps_object():
    with pytest.raises(TypeError):
        meso_luciani.load(object())


@debian_only
def test_launcher_help_lists_the_styles_and_the_clear_caveat():
    result = subprocess.run([str(LMP_MESO), "-h"], capture_output=True, text=True, env=MPI_ENV,
                            timeout=60)
    assert result.returncode == 0
    assert "pair meso/visco-elastic" in result.stdout
    assert "'clear'" in result.stdout
    assert "Large-scale Atomic/Molecular Massively Parallel Simulator" in result.stdout


def test_launcher_runs_under_mpirun(tmp_path):
    result = run_lmp_meso(TWO_ATOMS, tmp_path, nprocs=2)
    assert result.returncode == 0, result.stdout[-2000:]
    assert "on 2 procs" in (tmp_path / "log.lammps").read_text()


def is_png(path):
    return path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("scene,steps,outputs", [
    ("demo/in.demo", 600, ["pile.png"]),
    ("lj-linearised/in.lj-linearised", 300, ["lj-linearised.png", "lj-linearised.table"]),
])
def test_shipped_scenes_run_in_short_mode(tmp_path, scene, steps, outputs):
    script = (ROOT / "examples" / scene).read_text()
    result = run_lmp_meso(script, tmp_path, args=("-var", "steps", str(steps), "-var", "out", "."))
    log = (tmp_path / "log.lammps").read_text()
    assert result.returncode == 0, log[-3000:]
    assert "ERROR" not in log and "Dangerous builds = 0" in log
    assert "Loop time of" in log and f"for {steps} steps" in log
    for name in outputs:
        path = tmp_path / name
        assert path.exists(), name
        if name.endswith(".png"):
            assert is_png(path)
    # thermo numbers stay finite
    assert "nan" not in log.lower().split("loop time")[0].split("step")[-1]


def test_run_scene_loads_the_styles_and_sets_index_variables():
    from lammps import lammps
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    meso_luciani.run_scene(lmp, "column-collapse", columns=4, rows=3, steps=10, image="no")
    assert lmp.get_natoms() == 12
    assert lmp.extract_global("ntimestep") == 10
    lmp.close()
