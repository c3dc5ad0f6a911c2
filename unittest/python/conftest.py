# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Shared helpers for the LAMMPS-level tests.

Each test opens its own lammps() instance (closed afterwards).  Anything that can end the
process (a LAMMPS ERROR: Debian's LAMMPS has no C++ exceptions) or needs MPI ranks runs an
input script in a subprocess instead.

The suite runs against one of two LAMMPS builds (MESO_LUCIANI_TARGET):
  debian  Debian's packaged LAMMPS (no PLUGIN package): styles registered by meso_luciani.load(),
          scripts run by build/lmp-meso.  The default.
  plugin  a LAMMPS built from source with PLUGIN and exceptions (cmake/build-lammps.sh), whose
          Python module and library come first on PYTHONPATH / LD_LIBRARY_PATH: styles loaded
          by `plugin load MESO_LUCIANI_PLUGIN`, scripts run by its own MESO_LUCIANI_LMP binary.
"""

import os
import pathlib
import subprocess

import numpy as np
import pytest
from lammps import lammps, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR, LMP_TYPE_VECTOR

import meso_luciani

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("MESO_LUCIANI_BUILD", ROOT / "build"))
LMP_MESO = BUILD / "lmp-meso"
TARGET = os.environ.get("MESO_LUCIANI_TARGET", "debian")
assert TARGET in ("debian", "plugin"), f"MESO_LUCIANI_TARGET={TARGET}: expected debian or plugin"
# The studies launch the LAMMPS of this lane too (meso_luciani.studies.lammps reads it).
os.environ["MESO_LUCIANI_TARGET"] = TARGET
PLUGIN_LMP = os.environ.get("MESO_LUCIANI_LMP", "")
debian_only = pytest.mark.skipif(TARGET != "debian",
                                 reason="about build/lmp-meso, the launcher for Debian's LAMMPS")
# A measurement of the model (a minute of runs, or many short ones) asserts a physical fact
# that no LAMMPS version changes, so `make test` runs it once: `pytest -m measurement` in the
# 29Aug2024 plugin lane, the release users run, and `-m "not measurement"` in both suite
# lanes (unittest/CMakeLists.txt).  A plain `pytest` runs everything.
measurement = pytest.mark.measurement
# A module whose every assertion no LAMMPS version changes either (what the model does in a
# scene, the analysis of its output, the repository itself) runs once too: in the plugin lane
# (`-m "not measurement"`), left out of the Debian lane.
version_independent = pytest.mark.version_independent


def pytest_configure(config):
    config.addinivalue_line("markers", "measurement: a measurement of the model, run once by "
                                       "make test (in the 29Aug2024 plugin lane)")
    config.addinivalue_line("markers", "version_independent: asserts nothing a LAMMPS version "
                                       "changes, run once by make test (in the plugin lane)")


MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")


def open_lammps(log="none", args=()):
    """A lammps() instance with our styles loaded; `args` go on its command line (-var ...)."""
    lmp = lammps(cmdargs=["-log", str(log), "-screen", os.environ.get("MESO_LUCIANI_SCREEN", "none"),
                          "-nocite", *args])
    if TARGET == "plugin":
        lmp.command(f"plugin load {meso_luciani.plugin_path()}")
    else:
        meso_luciani.load(lmp)
    return lmp


@pytest.fixture
def lmp():
    instance = open_lammps()
    yield instance
    instance.close()


def box(ntypes=1, lo=-5.0, hi=5.0, boundary="f f f", newton="on", atom_style="atomic",
        region=None, dimension=3, lattice=None, box_extra=""):
    """The preamble every test box shares: lj units, IDs mapped, ghost velocities, unit masses.
    A cube from lo to hi unless `region` gives the block's six bounds (in lattice units after
    `lattice`); `box_extra` goes on create_box (bond types and slots)."""
    bounds = region or f"{lo} {hi} {lo} {hi} {lo} {hi}"
    return f"""
units lj
dimension {dimension}
atom_style {atom_style}
atom_modify map array
boundary {boundary}
newton {newton}
comm_modify vel yes
{f"lattice {lattice}" if lattice else ""}
region box block {bounds}
create_box {ntypes} box{box_extra}
{"" if atom_style.startswith("sphere") else "mass * 1.0"}
"""


def restart_round_trip(script, path, steps=100):
    """Run `script` plus fix nve for `steps`, write a restart file, run `steps` more: the
    reference.  Then read the file in a fresh LAMMPS with nothing else (pair_style, its
    settings and coefficients must come from the file) and run `steps`.  Returns the positions
    of both by ID and the restarted run's step."""
    lmp = open_lammps()
    lmp.commands_string(script + f"\nfix move all nve\nrun {steps}")
    lmp.command(f"write_restart {path}/state.restart")
    lmp.command(f"run {steps}")
    reference = gathered(lmp, "x")
    lmp.close()
    lmp = open_lammps()
    lmp.command(f"read_restart {path}/state.restart")
    lmp.commands_string(f"neigh_modify delay 0 every 1 check yes\nfix move all nve\nrun {steps}")
    continued, step = gathered(lmp, "x"), lmp.extract_global("ntimestep")
    lmp.close()
    return reference, continued, step


def data_file_round_trip(script, path, pairflag="pair ij", atom_style="atomic",
                         pair_style="meso/visco-elastic"):
    """Forces after `script` + run 0, written with write_data (pairflag), and the same after
    read_data in a fresh LAMMPS given only the atom style and the pair style (its settings: a
    data file holds the coefficients, not them).  Returns (before, after, the file's text)."""
    lmp = open_lammps()
    lmp.commands_string(script + "\nrun 0")
    before = gathered(lmp, "f")
    lmp.command(f"write_data {path}/state.data {pairflag}")
    lmp.close()
    lmp = open_lammps()
    lmp.commands_string(f"""
        units lj
        atom_style {atom_style}
        atom_modify map array
        comm_modify vel yes
        pair_style {pair_style}
        read_data {path}/state.data
        run 0
        """)
    after = gathered(lmp, "f")
    lmp.close()
    return before, after, (pathlib.Path(path) / "state.data").read_text()


def gathered(lmp, name, count=3):
    """A per-atom quantity ordered by atom ID, as a numpy array."""
    natoms = lmp.get_natoms()
    data = lmp.gather_atoms(name, 0 if name in ("type", "id", "mask") else 1, count)
    return np.array(data[: natoms * count], dtype=float).reshape(natoms, count)


def compute_scalar(lmp, compute_id):
    return lmp.extract_compute(compute_id, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)


def compute_vector(lmp, compute_id, n):
    vec = lmp.extract_compute(compute_id, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
    return np.array([vec[k] for k in range(n)])


def run_lmp_meso(script, workdir, nprocs=1, args=(), timeout=600, cite=False):
    """Run an input script with build/lmp-meso, or with the target's lmp after a `plugin load`
    (under mpirun for nprocs > 1); with `cite`, LAMMPS writes its citations (log.cite)."""
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    executable = LMP_MESO
    if TARGET == "plugin":
        script = f"plugin load {meso_luciani.plugin_path()}\n" + script
        executable = PLUGIN_LMP
    (workdir / "in.test").write_text(script)
    cmd = [str(executable), "-in", "in.test", "-log", "log.lammps",
           *([] if cite else ["-nocite"]), *args]
    if nprocs > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(nprocs), *cmd]
    return subprocess.run(cmd, cwd=workdir, env=MPI_ENV, capture_output=True, text=True,
                          timeout=timeout)


def lammps_command():
    """(command, environment) that start a LAMMPS with this package from a script file (the
    studies' runners take them): build/lmp-meso, or the target's lmp, which loads the plugin
    from LAMMPS_PLUGIN_PATH."""
    from meso_luciani.studies import lammps
    return lammps(TARGET)


def run_failing(script, workdir):
    """Run a script that must stop with a LAMMPS ERROR: (stopped, its output).

    Debian's LAMMPS has no C++ exceptions, so there the script runs in a subprocess.  With
    exceptions (the plugin target) it runs in this process through the Python module, whose
    Exception must come back; LAMMPS also writes the whole ERROR line to the log (the
    exception's text is cut at 100 characters), so the output is the log."""
    if TARGET == "debian":
        result = run_lmp_meso(script, workdir)
        return result.returncode != 0, result.stdout + result.stderr
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    log = workdir / "log.lammps"
    lmp = open_lammps(log=log)
    try:
        lmp.commands_string(script)
        stopped = False
    except Exception as error:    # lammps raises a plain Exception (MPIAbortException on abort)
        stopped = str(error) != ""
    finally:
        lmp.close()
    return stopped, log.read_text()


def read_dump(path):
    """{timestep: array of rows sorted by id, columns in dump order} from a 'dump custom' text
    file (meso_luciani.readers.read_dump, as rows)."""
    from meso_luciani.readers import read_dump as read_columns
    return {step: np.column_stack(list(columns.values()))
            for step, columns in read_columns(path).items()}


# ---------------------------------------------------------------------------
# The force law, written again independently of meso_law.h from the text.
# pieces: list of ("elastic", K, D0, lo, hi) and ("viscous", Z, lo, hi).

def four_parameter(K, De, Z, Dv):
    pieces = []
    if De > 0:
        pieces.append(("elastic", K, De, 0.0, De))
    if Dv > 0:
        pieces.append(("viscous", Z, 0.0, Dv))
    return pieces


def reference_force(pieces, D, Ddot=0.0):
    F = 0.0
    for p in pieces:
        if p[0] == "elastic":
            _, K, D0, lo, hi = p
            if lo <= D < hi:
                F += K * (D - D0)
        else:
            _, Z, lo, hi = p
            if lo <= D < hi:
                F += Z * Ddot
    return F


def reference_energy(pieces, D):
    U = 0.0
    for p in pieces:
        if p[0] != "elastic":
            continue
        _, K, D0, lo, hi = p
        a = max(D, lo)
        if a < hi:
            U -= K * ((hi - D0) ** 2 - (a - D0) ** 2) / 2
    return U


def parse_law(words):
    """pieces (conftest form) from the words of a pair_coeff after I J."""
    if words[0] not in ("elastic", "viscous"):
        return four_parameter(*map(float, words))
    pieces, k = [], 0
    while k < len(words):
        n = 4 if words[k] == "elastic" else 3
        pieces.append((words[k], *map(float, words[k + 1:k + 1 + n])))
        k += 1 + n
    return pieces


def laws_by_type_pair(pair_coeff, ntypes):
    """Explicit pairs as given (later lines win), the rest mixed as documented: K and Z
    geometric, De and Dv arithmetic."""
    given, four = {}, {}
    for line in pair_coeff.strip().splitlines():
        words = line.split()
        if words[:1] == ["pair_coeff"]:   # input-script lines as well as the testers' YAML
            words = words[1:]
        ti = range(1, ntypes + 1) if words[0] == "*" else [int(words[0])]
        tj = range(1, ntypes + 1) if words[1] == "*" else [int(words[1])]
        for i in ti:
            for j in tj:
                key = (min(i, j), max(i, j))
                given[key] = parse_law(words[2:])
                four[key] = [float(w) for w in words[2:]] if words[2] not in ("elastic", "viscous") else None
    laws = {}
    for i in range(1, ntypes + 1):
        for j in range(i, ntypes + 1):
            if (i, j) in given:
                laws[(i, j)] = laws[(j, i)] = given[(i, j)]
                continue
            (Ki, Dei, Zi, Dvi), (Kj, Dej, Zj, Dvj) = four[(i, i)], four[(j, j)]
            laws[(i, j)] = laws[(j, i)] = four_parameter(np.sqrt(Ki * Kj), (Dei + Dej) / 2,
                                                         np.sqrt(Zi * Zj), (Dvi + Dvj) / 2)
    return laws


def scaled(pieces, s):
    """The law with every distance multiplied by s: under "size radius" a pair's law is read as
    ratios of its contact distance R_i + R_j."""
    return [(p[0], p[1], p[2] * s, p[3] * s, p[4] * s) if p[0] == "elastic"
            else (p[0], p[1], p[2] * s, p[3] * s) for p in pieces]


def pair_forces(box, types, x, v, laws, special=None, radius=None):
    """Forces, energy and the pair virial (xx yy zz xy xz yz) with minimum images; `special`
    factors per atom pair, and with `radius` every law scaled by the pair's R_i + R_j."""
    length = box[:, 1] - box[:, 0]
    natoms = len(x)
    f = np.zeros_like(x)
    energy, virial = 0.0, np.zeros(6)
    for i in range(natoms):
        for j in range(i + 1, natoms):
            d = x[i] - x[j]
            d -= length * np.round(d / length)
            r = np.linalg.norm(d)
            n = d / r
            law = laws[(types[i], types[j])]
            if radius is not None:
                law = scaled(law, radius[i] + radius[j])
            s = 1.0 if special is None else special[i, j]
            F = s * reference_force(law, r, np.dot(v[i] - v[j], n))
            energy += s * reference_energy(law, r)
            f[i] -= F * n
            f[j] += F * n
            fpair = -F / r
            virial += fpair * np.array([d[0] * d[0], d[1] * d[1], d[2] * d[2],
                                        d[0] * d[1], d[0] * d[2], d[1] * d[2]])
    return f, energy, virial


def coeff_args(pieces):
    words = []
    for p in pieces:
        words += [p[0]] + [repr(float(v)) for v in p[1:]]
    return " ".join(words)


def thermo_blocks(log_text):
    """Every thermo table of a LAMMPS log, as a list of {column: numpy array}."""
    blocks, lines, k = [], log_text.splitlines(), 0
    while k < len(lines):
        words = lines[k].split()
        if words and words[0] == "Step":
            header, rows = words, []
            k += 1
            while k < len(lines):
                fields = lines[k].split()
                if lines[k].startswith("WARNING"):
                    k += 1
                    continue
                if len(fields) != len(header):
                    break
                try:
                    rows.append([float(w) for w in fields])
                except ValueError:
                    break
                k += 1
            data = np.array(rows) if rows else np.zeros((0, len(header)))
            blocks.append({name: data[:, c] for c, name in enumerate(header)})
        else:
            k += 1
    return blocks
