# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Every shipped example input under the accelerator variants, against the plain styles.

Run by ctest (accelerators_<version>) with the lmp of the KOKKOS + OPENMP in-tree build
(cmake/build-lammps-intree.sh with MESO_INTREE_ACCELERATORS=yes) in MESO_KOKKOS_LMP.  Each
input is cut to its first 100 steps (its first `run` becomes `run 100` and LAMMPS quits
there), then run plain, with `-k on t N -sf kk` and with `-sf omp -pk omp N` at 1 and 2
threads, and at 2 MPI ranks: every thermo value of the last line must equal the plain run's
within 1e-10 relative.  LAMMPS 29Aug2024 itself refuses fix pour under KOKKOS ("Cannot yet use
fix pour with the KOKKOS package"): for the inputs that pour, the /kk runs must stop with that
error and nothing else.  A variant that computed another force (a missing ghost velocity, a
kernel without the viscous term, a table not uploaded after pair_coeff) fails it."""
import pathlib
import re
import shutil

import pytest

from accelerated import LMP, run_lmp, thermo

ROOT = pathlib.Path(__file__).resolve().parents[2]
INPUTS = sorted(ROOT.glob("examples/*/in.*"))
VARIANTS = {
    "kk-1": (1, ["-k", "on", "t", "1", "-sf", "kk"]),
    "kk-2": (1, ["-k", "on", "t", "2", "-sf", "kk"]),
    "omp-1": (1, ["-sf", "omp", "-pk", "omp", "1"]),
    "omp-2": (1, ["-sf", "omp", "-pk", "omp", "2"]),
    "kk-2ranks": (2, ["-k", "on", "t", "1", "-sf", "kk"]),
    "omp-2ranks": (2, ["-sf", "omp", "-pk", "omp", "1"]),
}


# fix langevin/kk draws from Kokkos's random pool, not from the plain fix's generator: in the
# accelerated runs fix langevin keeps its plain style (`suffix off` around it), so that the
# comparison is of this package's variants alone.
OWN_RANDOM_NUMBERS = re.compile(r"^\s*fix\s+\S+\s+\S+\s+langevin\s")


def first_100_steps(tree, accelerated):
    """The examples' copy whose inputs stop after 100 steps of their first run, with thermo
    values printed to 15 digits."""
    shutil.copytree(ROOT / "examples", tree)
    for script in tree.glob("*/in.*"):
        lines = script.read_text().split("\n")
        for n, line in enumerate(lines):
            continued = n > 0 and lines[n - 1].rstrip().endswith("&")
            if accelerated and OWN_RANDOM_NUMBERS.match(line) and not continued:
                lines[n] = f"suffix off\n{line}\nsuffix on"
            if re.match(r"\s*run\s", line) and not continued:
                lines[n] = "thermo_modify format float %.15g\nrun 100\nquit"
                break
            # a run that an `if` commands, on its line or on one the `if` continues to (the
            # channel's settling run, before the flow starts): cut too, and so is the next
            # run, for when the `if` does not run it
            if (re.match(r"\s*if\s.*\"run\s[^\"]*\"", line) and not continued) or \
                    (continued and re.match(r'\s*"run\s[^"]*"', line)):
                lines[n] = re.sub(r'"run\s[^"]*"',
                                  '"thermo_modify format float %.15g" "run 100" "quit"', line)
        script.write_text("\n".join(lines))


@pytest.fixture(scope="module")
def scenes(tmp_path_factory):
    if not LMP:
        pytest.fail("MESO_KOKKOS_LMP names no lmp (ctest sets it for the KOKKOS lane)")
    trees = {}
    for kind in ("plain", "accelerated"):
        trees[kind] = tmp_path_factory.mktemp(kind) / "examples"
        first_100_steps(trees[kind], kind == "accelerated")
    return trees


def last_thermo(log):
    """The last thermo line, with the header it is printed under."""
    rows = thermo(log)
    return rows[-1] if rows else (None, None)


# What LAMMPS, not this package, refuses under the KOKKOS package.
KOKKOS_REFUSED = "Cannot yet use fix pour with the KOKKOS package"


def run(trees, script, name, ranks, flags):
    scenes = trees["accelerated" if flags else "plain"]
    work = scenes.parent / f"{script.parent.name}-{script.name}-{name}"
    returncode, log = run_lmp(work, scenes / script.parent.name / script.name, flags, ranks,
                              ["-var", "scenes", str(scenes)])
    if returncode != 0 and "-sf" in flags and flags[flags.index("-sf") + 1] == "kk" \
            and f"ERROR: {KOKKOS_REFUSED}" in log:
        return None
    assert returncode == 0, (name, log[-3000:])
    return log


@pytest.mark.parametrize("script", INPUTS, ids=[f"{p.parent.name}/{p.name}" for p in INPUTS])
def test_example_matches_the_plain_run(scenes, script):
    """Each variant against the plain styles on as many ranks (an input may draw per-rank
    random numbers, as `random()` in an atom-style variable does)."""
    logs = {ranks: run(scenes, script, f"plain-{ranks}ranks", ranks, []) for ranks in (1, 2)}
    # the cut took: the run that ended it was of 100 steps
    assert re.search(r"Loop time of \S+ on \d+ procs for 100 steps", logs[1]), logs[1][-2000:]
    plain = {ranks: last_thermo(log) for ranks, log in logs.items()}
    assert plain[1][1] is not None, "no thermo output"
    included = [p for p in (ROOT / "examples").glob("*/in.*")
                if f"/{p.parent.name}/{p.name}" in script.read_text()]
    pours = any(re.search(r"fix\s+\S+\s+\S+\s+pour\s", p.read_text())
                for p in [script] + included)
    kokkos_refused = False
    for name, (ranks, flags) in VARIANTS.items():
        kokkos = flags[flags.index("-sf") + 1] == "kk"
        if kokkos and kokkos_refused and ranks > 1:
            # The refusal is the input's, on any number of ranks; on several, the rank that
            # ends first can make mpirun stop rank 0 before its log holds the ERROR line.
            continue
        log = run(scenes, script, name, ranks, flags)
        if log is None:
            assert pours, (name, "refused fix pour, but the input pours nothing")
            kokkos_refused = True
            continue
        plain_header, values_plain = plain[ranks]
        header, values = last_thermo(log)
        assert header == plain_header and values is not None, (name, log[-2000:])
        for word, a, b in zip(header, values, values_plain):
            assert abs(a - b) <= 1e-10 * max(abs(b), 1e-300) or a == b, (name, word, a, b)
