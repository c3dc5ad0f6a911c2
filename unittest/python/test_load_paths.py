# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The Python and launcher load paths (`plugin load` is tested in C++ and in unittest/plugin),
and the shipped scenes in short mode."""

import os
import pathlib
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
    assert ("Loading plugin: Luciani thresholded visco-elastic pair style (MESO-LUCIANI "
            f"{meso_luciani.__version__})" in result.stdout) == plugin


def test_a_run_with_the_pair_style_cites_the_paper(tmp_path):
    """A run that uses the pair style names the package and Luciani's paper in its log, and in
    BibTeX in the citation file (`-cite log.cite`; LAMMPS's own convention: citeme).  Fails
    if the style registered no citation."""
    result = run_lmp_meso(TWO_ATOMS, tmp_path, cite=True, args=["-cite", "log.cite"])
    assert result.returncode == 0, result.stdout[-2000:]
    log = (tmp_path / "log.lammps").read_text()
    assert "- pair_style meso/visco-elastic (the MESO-LUCIANI package)" in log
    cited = (tmp_path / "log.cite").read_text()
    assert "pair_style meso/visco-elastic (the MESO-LUCIANI package)" in cited
    assert "@inproceedings{Luciani2000" in cited and "Graphicon 2000" in cited


def test_the_plugin_was_compiled_for_the_lammps_it_runs_in(lmp):
    """The build reads the version from the target tree's version.h; meso_lammps_compat.h picks
    its API branch from it.  Both must match the LAMMPS that runs it (29Sep2021 in the Debian
    lane, 29Aug2024 in the plugin lane), so each branch runs on the version it serves."""
    version, api = meso_luciani.compiled_for()
    assert version == lmp.version()
    assert api == ("24Mar2022+" if version >= 20220324 else "29Sep2021")
    expected = {"debian": 20210929, "plugin": int(os.environ.get("MESO_EXPECT_LAMMPS", version))}
    assert version == expected[TARGET]


def test_the_plugin_file_names_the_lammps_it_was_compiled_for():
    """built_for() reads the version from the file, without loading it; the loaded plugin's
    own answer (compiled_for(), from its compiled code) must agree.  Fails if the file's
    version string were another LAMMPS's, or unreadable (None)."""
    assert meso_luciani.built_for() == meso_luciani.compiled_for()[0]


def test_a_plugin_for_another_lammps_is_refused_before_it_is_loaded(tmp_path, lmp):
    """A file that says it was compiled for LAMMPS 29 Aug 2023 is refused by load(lmp, path),
    naming both versions, before anything loads it: it is no shared library, so a dlopen
    would fail with an OSError instead.  So is the real plugin of the other lane (the 2024
    plugin in 29Sep2021, whose dlopen fails on an undefined symbol, and the 2021 one in
    29Aug2024), when the build has both."""
    fake = tmp_path / "mesolucianiplugin.so"
    fake.write_bytes(b"\x7fELF not a library\x00LAMMPS\x0029 Aug 2023\x00more")
    with pytest.raises(RuntimeError, match=rf"compiled for LAMMPS 20230829, but this LAMMPS "
                                           rf"is {lmp.version()}"):
        meso_luciani.load(lmp, path=str(fake))
    build = pathlib.Path(os.environ.get("MESO_LUCIANI_BUILD", ROOT / "build"))
    others = [p for p in (build / "mesolucianiplugin.so",
                          build / "plugin-lammps" / "mesolucianiplugin.so")
              if p.exists() and meso_luciani.built_for(str(p)) != lmp.version()]
    for other in others:
        with pytest.raises(RuntimeError, match=f"compiled for LAMMPS "
                                               f"{meso_luciani.built_for(str(other))}"):
            meso_luciani.load(lmp, path=str(other))


def test_load_takes_the_plugins_path(tmp_path):
    """load(lmp, path=...) registers the styles from the named file: here a copy of the
    plugin under another name, which plugin_path() does not name."""
    import shutil
    from lammps import lammps
    copy = tmp_path / "renamed-plugin.so"
    shutil.copy(meso_luciani.plugin_path(), copy)
    instance = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        meso_luciani.load(instance, path=str(copy))
        instance.commands_string(TWO_ATOMS)
        assert gathered(instance, "f")[1][0] == pytest.approx(10 * 0.4)
    finally:
        instance.close()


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


@pytest.mark.skipif(TARGET != "plugin", reason="29Sep2021 ends the process on any error")
def test_an_unknown_meso_style_after_clear_carries_the_hint_to_load_again(lmp):
    """With exceptions (29Aug2024) the error of a meso style lost at `clear` says what to do;
    other errors are left as LAMMPS wrote them."""
    meso_luciani.load(lmp)        # the hint comes with the Python load path
    lmp.command("clear")
    with pytest.raises(Exception) as error:
        lmp.command("pair_style meso/visco-elastic")
    assert "Unrecognized pair style 'meso/visco-elastic'" in str(error.value)
    assert "call meso_luciani.load(lmp) again after a clear" in str(error.value)
    with pytest.raises(Exception) as other:
        lmp.command("pair_style no/such/style")
    assert "meso_luciani" not in str(other.value)
    meso_luciani.load(lmp)
    lmp.commands_string(TWO_ATOMS)
    assert gathered(lmp, "f")[1][0] == pytest.approx(10 * 0.4)


def test_import_under_an_interpreter_without_lammps_says_which_to_use():
    """`python3 -S` leaves Debian's dist-packages (and so the lammps module) off the path, and
    the environment holds no PYTHONPATH."""
    result = subprocess.run(["/usr/bin/python3", "-S", "-c",
                             f"import sys; sys.path.insert(0, {str(ROOT / 'python')!r}); "
                             "import meso_luciani"], capture_output=True, text=True, timeout=60,
                            env={"PATH": "/usr/bin:/bin"})
    assert result.returncode != 0
    assert "/usr/bin/python3" in result.stderr and "29Aug2024" in result.stderr, result.stderr


def test_the_readmes_3d_input_is_the_shipped_example():
    """The README shows examples/quickstart-3d/in.quickstart-3d verbatim (its header aside);
    test_every_example_input_has_a_log checks that it runs."""
    readme = (ROOT / "README.md").read_text()
    script = (ROOT / "examples" / "quickstart-3d" / "in.quickstart-3d").read_text()
    body = script.split("\n", 3)[3].rstrip()
    assert f"```\n{body}\n```" in readme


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
