# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What the accelerator tests share: the KOKKOS + OPENMP lmp (MESO_KOKKOS_LMP, set by ctest for
the KOKKOS lane), one way to run it, and its thermo output read back."""
import os
import subprocess

import pytest

LMP = os.environ.get("MESO_KOKKOS_LMP", "")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMP_PROC_BIND="false")


def run_lmp(work, script, flags, ranks=1, args=()):
    """lmp -in script in folder work (made here), on `ranks` MPI ranks; (exit code, log)."""
    if not LMP:
        pytest.fail("MESO_KOKKOS_LMP names no lmp (ctest sets it for the KOKKOS lane)")
    work.mkdir()
    cmd = ([LMP] if ranks == 1 else ["mpirun", "-np", str(ranks), LMP]) + [
        "-in", str(script), "-log", "log.lammps", "-screen", "none", "-nocite", *args, *flags]
    done = subprocess.run(cmd, cwd=work, env=ENV, capture_output=True, text=True, timeout=600)
    log = (work / "log.lammps").read_text() if (work / "log.lammps").exists() else ""
    return done.returncode, log + done.stderr[-1000:]


def thermo(log):
    """Every thermo line of a log, with the header it is printed under: [(header, values)]."""
    rows, header = [], None
    for line in log.split("\n"):
        words = line.split()
        if words[:1] == ["Step"]:
            header = words
        elif header and len(words) == len(header):
            try:
                rows.append((header, [float(w) for w in words]))
            except ValueError:
                header = None
    return rows
