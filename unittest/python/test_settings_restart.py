# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The shared settings (MesoSettings: dtcheck, its thresholds and `every N`, kernel, crossing,
size) in restart files: every keyword the pair style's doc page lists survives write_restart
and read_restart, the bond style's too, restart files written before the versioned record
still read.  A damaged record (a newer version, a policy that is none) is a row of
test_robustness.py."""

import pathlib
import re

import pytest

from conftest import TARGET, box, run_lmp_meso

LEGACY = pathlib.Path(__file__).resolve().parent / "data" / "legacy-settings"
PAIR_SAYS = "pair_style meso/visco-elastic: settings from the restart file: "
BOND_SAYS = "bond_style meso/visco-elastic: settings from the restart file: "


def two_atoms(pair_settings="", bond_settings=None, gap=1.0, speed=0.0, law="100 1.2 2 1.5"):
    """Two atoms `gap` apart (the pair's De is 1.2) closing at 2 x `speed`: spheres, or with
    bond_settings a bonded pair of atom_style bond."""
    bonded = bond_settings is not None
    script = box(boundary="p p p", atom_style="bond" if bonded else "sphere", lo=0, hi=10,
                 box_extra=" bond/types 1 extra/bond/per/atom 1" if bonded else "") + f"""
create_atoms 1 single {5 - gap / 2} 5 5 units box
create_atoms 1 single {5 + gap / 2} 5 5 units box
region right block 5 INF INF INF INF INF units box
group right region right
velocity all set {speed} 0 0
velocity right set {-speed} 0 0
pair_style meso/visco-elastic {pair_settings}
pair_coeff 1 1 {law}
"""
    if bonded:
        script += f"""bond_style meso/visco-elastic {bond_settings}
bond_coeff 1 100 1.0 0 break 1.5
create_bonds single/bond 1 1 2
"""
    return script


def settings_after_restart(tmp_path, pair_settings="", bond_settings=None, after="", **system):
    """(pair line, bond line or None, log) of a fresh LAMMPS that read the restart file of a
    system set up with these settings: nothing but read_restart gives it its styles."""
    written = run_lmp_meso(two_atoms(pair_settings, bond_settings, **system) +
                           "write_restart state.restart\n", tmp_path / "write")
    assert written.returncode == 0, written.stdout[-2000:]
    read = run_lmp_meso(f"read_restart ../write/state.restart\n{after}", tmp_path / "read")
    log = (tmp_path / "read" / "log.lammps").read_text()
    assert read.returncode == 0, log[-2000:]
    return said(log, PAIR_SAYS), said(log, BOND_SAYS) if bond_settings is not None else None, log


def said(log, prefix):
    lines = [line[len(prefix):].split() for line in log.splitlines() if line.startswith(prefix)]
    assert len(lines) == 1, (prefix, log[-2000:])
    return lines[0]


# Each keyword of the pair style's doc page away from its default, and the words that must
# then be in force after the restart (the defaults: dtcheck warn 0.5 1, kernel auto, crossing
# off, size type, no every).
PAIR_KEYWORDS = {
    "dtcheck policy": ("dtcheck error", "dtcheck error 0.5 1"),
    "dtcheck thresholds": ("dtcheck warn 0.25 0.75", "dtcheck warn 0.25 0.75"),
    "dtcheck every": ("dtcheck warn every 7", "dtcheck warn 0.5 1 every 7"),
    "kernel": ("kernel general", "kernel general"),
    "crossing": ("crossing resolved", "crossing resolved"),
    "size": ("size radius", "size radius"),
}


@pytest.mark.parametrize("keyword", PAIR_KEYWORDS)
def test_every_pair_setting_survives_a_restart(tmp_path, keyword):
    """Fails if a setting is left out of the record (as `every N` and `kernel general` were
    before it) or read back into another: the others must keep their defaults."""
    given, expected = PAIR_KEYWORDS[keyword]
    pair, _, _ = settings_after_restart(tmp_path, given)
    defaults = {"dtcheck": "dtcheck warn 0.5 1", "kernel": "kernel auto",
                "crossing": "crossing off", "size": "size type"}
    defaults[expected.split()[0]] = expected
    assert pair == " ".join(defaults[k] for k in ("dtcheck", "kernel", "crossing",
                                                  "size")).split()


def test_the_bond_settings_survive_a_restart(tmp_path):
    _, bond, _ = settings_after_restart(tmp_path, "", "dtcheck no crossing resolved")
    assert bond == "dtcheck no 0.5 1 crossing resolved".split()


def test_the_restored_dtcheck_settings_act(tmp_path):
    """What the record restores is what runs: its WARN fraction turns the two-body advice into
    a warning at a dt the default passes, and `every 7` checks the contact network again during
    the run, at the first multiple of 7 steps after the atoms, 1.4 apart and closing at 2
    (no viscosity), come within De (step 20)."""
    _, _, log = settings_after_restart(
        tmp_path, "dtcheck warn 0.01 0.9 every 7", gap=1.4, speed=1.0, law="100 1.2 0 0",
        after="comm_modify vel yes\nfix move all nve\ntimestep 0.005\nrun 30\n")
    assert "above the warn threshold 0.01" in log, log[-3000:]
    steps = re.findall(r"pair_style meso/visco-elastic \(step (\d+)\): the contact network", log)
    assert steps and int(steps[0]) % 7 == 0 and 20 <= int(steps[0]) <= 27, log[-3000:]


def test_a_restart_file_from_before_the_versioned_record_still_reads(tmp_path):
    """The file was written by this package before its settings had a versioned record
    (data/legacy-settings/in.legacy, by this lane's LAMMPS): the pair style's old layout and
    the bond style's both read, with the values the input gave.  Fails if either old layout
    were no longer recognised, or misread."""
    legacy = LEGACY / ("legacy-29Sep2021.restart" if TARGET == "debian"
                       else "legacy-29Aug2024.restart")
    read = run_lmp_meso(f"read_restart {legacy}\n", tmp_path)
    log = (tmp_path / "log.lammps").read_text()
    assert read.returncode == 0, log[-2000:]
    assert said(log, PAIR_SAYS) == \
        "dtcheck error 0.3 0.9 kernel auto crossing resolved size type".split()
    assert said(log, BOND_SAYS) == "dtcheck warn 0.2 0.8 crossing resolved".split()
