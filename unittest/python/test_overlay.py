# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Frictional grains with Luciani's thresholds: pair_style hybrid/overlay of LAMMPS's granular
style (hooke, a tangential force with friction 0.5) and meso/visco-elastic supplying only its
thresholded term, a viscous link beyond contact (Dv > De, a piecewise law: viscous Z from
R_i + R_j to 1.2 (R_i + R_j)).  The overlay's forces and torques must be the sum of the two
styles' own, on 1 and 2 ranks, and its restart file must continue the run it was written in
(the granular style's tangential history and this style's law both travel in it)."""

import re

import numpy as np
import pytest

from conftest import TARGET, box, run_lmp_meso

GRANULAR = ("granular", "hooke 2000 5 tangential linear_history 571 1.0 0.5 damping velocity")
MESO = ("meso/visco-elastic size radius", "viscous 3 1.0 1.2")


def packing(styles):
    """A jittered simple cubic packing of spheres of diameter 1.05 (in contact), moving, in a
    periodic box, with the pair style of `styles`: 'overlay', 'granular' or 'meso'."""
    if styles == "overlay":
        pair = (f"pair_style hybrid/overlay {GRANULAR[0]} {MESO[0]}\n"
                f"pair_coeff * * {GRANULAR[0]} {GRANULAR[1]}\n"
                f"pair_coeff * * meso/visco-elastic {MESO[1]}\n")
    else:
        style, coeff = GRANULAR if styles == "granular" else MESO
        pair = f"pair_style {style}\npair_coeff * * {coeff}\n"
    return box(boundary="p p p", atom_style="sphere", lattice="sc 1.0",
               region="0 4 0 4 0 4") + f"""create_atoms 1 box
displace_atoms all random 0.1 0.1 0.1 4711 units box
set type 1 diameter 1.05
velocity all create 0.5 4713 loop geom
neigh_modify delay 0 every 1 check yes
{pair}"""


def forces(tmp_path, styles, nprocs):
    work = tmp_path / f"{styles}-{nprocs}"
    script = packing(styles) + """fix move all nve/sphere
thermo_style custom step pe
thermo_modify format float %.15g
timestep 0.001
run 0
write_dump all custom forces.txt id fx fy fz tqx tqy tqz modify sort id format float %.15g
"""
    result = run_lmp_meso(script, work, nprocs=nprocs)
    log = (work / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    energy = float(re.search(r"^\s*0\s+(\S+)\s*$", log, re.M).group(1))
    return np.loadtxt(work / "forces.txt", skiprows=9), energy


@pytest.mark.parametrize("nprocs", [1, 2])
def test_the_overlay_is_the_sum_of_the_two_styles(tmp_path, nprocs):
    """Per-atom forces and torques, and the potential energy.  Fails if the overlay dropped or
    doubled either style's term, or if this style's list under hybrid missed pairs."""
    overlay, e_overlay = forces(tmp_path, "overlay", nprocs)
    granular, e_granular = forces(tmp_path, "granular", nprocs)
    meso, e_meso = forces(tmp_path, "meso", nprocs)
    assert np.array_equal(overlay[:, 0], granular[:, 0])
    # both styles act: the granular contacts push and twist, the links drag
    assert np.abs(granular[:, 1:4]).max() > 10 and np.abs(granular[:, 4:]).max() > 1
    assert np.abs(meso[:, 1:4]).max() > 1 and not np.any(meso[:, 4:])
    scale = np.abs(overlay[:, 1:]).max()
    assert np.abs(overlay[:, 1:] - granular[:, 1:] - meso[:, 1:]).max() < 1e-12 * scale
    assert e_overlay == pytest.approx(e_granular + e_meso, rel=1e-12, abs=1e-12)


def test_an_overlay_restart_brings_back_this_styles_settings(tmp_path):
    """write_restart of the overlay, then read_restart and the pair_coeff lines again (LAMMPS's
    hybrid styles keep their sub-styles' settings in a restart file, not their coefficients):
    this style's settings come back from the file (size radius) and the run goes on.  Fails if
    the settings were not in the file (the thresholds would be distances again, and the log
    would say size type).  LAMMPS's granular styles themselves do not restart their contact
    forces bit for bit (their damping, and in 29Sep2021 their tangential history,
    lammps/lammps#3022), so the restarted run is not compared with the one that wrote it."""
    coeffs = (f"pair_coeff * * {GRANULAR[0]} {GRANULAR[1]}\n"
              f"pair_coeff * * meso/visco-elastic {MESO[1]}\n")
    writer = packing("overlay") + "fix move all nve/sphere\ntimestep 0.001\nrun 100\n" \
        "write_restart state.restart\n"
    result = run_lmp_meso(writer, tmp_path)
    assert result.returncode == 0, (tmp_path / "log.lammps").read_text()[-2000:]
    reader = "read_restart state.restart\n" + coeffs + \
        "neigh_modify delay 0 every 1 check yes\nfix move all nve/sphere\ntimestep 0.001\nrun 100\n"
    result = run_lmp_meso(reader, tmp_path)
    log = (tmp_path / "log.lammps").read_text()
    assert result.returncode == 0, log[-2000:]
    assert re.search(r"pair_style meso/visco-elastic: settings from the restart file: .*size "
                     r"radius", log)
    assert re.search(r"Loop time of \S+ on \d+ procs for 100 steps", log)
