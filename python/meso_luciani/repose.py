# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The angle of repose of a poured pile (examples/repose/in.repose), and the rest criterion.

A pile is *at rest* when, over the last stretch of REST_STRETCH time units, its kinetic energy
per grain stays below REST_ENERGY (in m g d: the grain of diameter d = 1 weighs m = 1 and g = 1)
and no grain moves more than REST_MOVE d.  Its angle comes from the free surface: the height
of the highest grain top in columns one diameter wide (2d), or in rings one diameter wide about
the pour axis (3d), fitted by a straight line on each flank between 20% and 80% of the apex
height (the apex rounds off and the toe spreads: neither is the slope); the angle is that of
the mean of the flanks' slopes, in degrees (meso_luciani.granular.repose_angle).

run_pile() runs one pile through the LAMMPS Python module; the study (python/meso_luciani/studies/repose.py)
runs many, over seeds, and reports each point with a confidence interval (confidence_interval).
"""

import math
import pathlib
import time

import numpy as np

from . import examples_dir
from .granular import repose_angle

REST_ENERGY = 1e-6     # kinetic energy per grain, m g d
REST_MOVE = 0.01       # largest displacement over the stretch, d
REST_STRETCH = 10.0    # time units
SCENE = pathlib.Path(examples_dir()) / "repose" / "in.repose"   # installed or this checkout's


def lammps_variables(params):
    """-var arguments for in.repose from a dict of its index variables (its own standalone run
    off: run_pile drives the runs)."""
    args = ["-var", "standalone_time", "0"]
    for name, value in params.items():
        args += ["-var", name, str(value)]
    return args


def run_pile(params, max_settle=400.0, log="none", open_lammps=None, contacts=False, probe=None):
    """Pour one pile, then run in stretches of REST_STRETCH until it is at rest or max_settle has
    passed.  Returns the pile's angle and its rest record: kinetic energy per grain and largest
    displacement over the last stretch, at_rest, the time it took, grains kept, wall time; how
    it moved over the settling (creep_rate: the apex's fall per time over the last stretch;
    spread_rate: the slope of the half-width against time); with `contacts`, also its
    grain-grain contact forces (contact_forces); `probe(lmp, result)` measures more on the pile
    as it ends (tilt_yield), before LAMMPS is closed."""
    from . import load
    start = time.time()
    if open_lammps is None:
        from lammps import lammps
        lmp = lammps(cmdargs=["-log", str(log), "-screen", "none", "-nocite",
                              *lammps_variables(params)])
        load(lmp)
    else:
        lmp = open_lammps(lammps_variables(params))
    lmp.file(str(SCENE))
    dt = lmp.extract_global("dt")
    dim = int(params.get("dim", 2))
    pour_time = float(params.get("pour_time", 150))
    grains = int(params.get("grains", 300))
    # the pour, then the first stretch: every grain must have been inserted by its end
    lmp.command(f"run {round(pour_time / dt)}")
    settle, record, history = 0.0, None, []
    while True:
        before = positions(lmp)
        lmp.command(f"run {round(REST_STRETCH / dt)}")
        settle += REST_STRETCH
        after = positions(lmp)
        n = int(lmp.extract_variable("grain_count"))
        ke = lmp.extract_compute("grain_ke", 0, 0) / max(n, 1)
        moved = max_move(before, after)
        record = {"ke_per_grain": ke, "max_move": moved}
        history.append((settle, *extent(after, lmp, dim)))
        poured = n >= grains or settle > pour_time
        if poured and ke < REST_ENERGY and moved < REST_MOVE:
            at_rest = True
            break
        if settle >= max_settle:
            at_rest = False
            break
    grain = gathered(lmp, "type", 1)[:, 0] == 1   # not the gran reference's frozen floor
    x = np.array(gathered(lmp, "x", 3))[grain]
    radius = np.array(gathered(lmp, "radius", 1))[grain, 0]
    ids = np.sort(np.array(lmp.numpy.extract_atom("id")[:lmp.extract_global("nlocal")]))[grain]
    network = contact_forces(lmp) if contacts else None
    result = repose_angle(x, radius, dim)
    history = np.array(history)
    result["creep_rate"] = (float(history[-2, 1] - history[-1, 1]) / REST_STRETCH
                            if len(history) > 1 else math.nan)
    result["spread_rate"] = (float(np.polyfit(history[:, 0], history[:, 2], 1)[0])
                             if len(history) > 2 else math.nan)
    if probe is not None:
        probe(lmp, result)
    lmp.close()
    result.update(record)
    result.update({"at_rest": at_rest, "settle_time": settle, "grains": len(x),
                   "wall_s": time.time() - start, "x": x, "radius": radius, "ids": ids})
    if contacts:
        result["contacts"] = network
    return result


def extent(where, lmp, dim):
    """(apex height, half-width) of the grains at `where` (positions by ID): the highest centre
    above the floor, and the 99th percentile of the distance from the pour axis."""
    if not where:
        return 0.0, 0.0
    x = np.array(list(where.values()))
    across = np.abs(x[:, 0]) if dim == 2 else np.hypot(x[:, 0], x[:, 1])
    return float(x[:, 1 if dim == 2 else 2].max()), float(np.percentile(across, 99))


def tilt_yield(lmp, dim=2, rate=0.25, largest=45.0, speed=0.05, every=2.0):
    """Tilt gravity (as tilting the ground) from 0 by `rate` degrees per time, and return the
    tilt in degrees at which the pile yields: its grains' mean speed along the ground first
    exceeds `speed` (checked every `every` time units); NaN if it holds up to `largest`.  The
    pour is over: its fix goes (fix pour wants a constant gravity)."""
    assert dim == 2, "the tilt test is written for the 2d piles"
    dt = lmp.extract_global("dt")
    lmp.commands_string(f"""
        variable tilt_start equal $(time)
        variable tilt equal {rate}*PI/180*(time-v_tilt_start)
        variable gx equal sin(v_tilt)
        variable gy equal -cos(v_tilt)
        unfix pour
        unfix gravity
        fix gravity all gravity 1.0 vector v_gx v_gy 0
        compute meso_drift grains reduce ave vx
        """)
    steps = round(every / dt)
    for k in range(1, int(largest / rate / every) + 1):
        lmp.command(f"run {steps}")
        if lmp.extract_compute("meso_drift", 0, 0) > speed:
            return k * every * rate
    return math.nan


def contact_forces(lmp):
    """The grain-grain contact forces of the pile now, from LAMMPS itself: compute pair/local
    (the pair style's single(): the elastic force, all there is at rest) beside compute
    property/local patom1 patom2, both over the same neighbour pairs.  Returns
    {"ids": (n, 2) atom IDs, "force": n forces, repulsive > 0}, repulsive contacts only.  The
    two computes' rows are matched by checking each row's distance against the IDs' positions."""
    from lammps import LMP_STYLE_LOCAL, LMP_TYPE_ARRAY
    lmp.commands_string("compute meso_pairs all pair/local dist force\n"
                        "compute meso_ends all property/local patom1 patom2\nrun 0 post no")
    pairs = np.array(lmp.numpy.extract_compute("meso_pairs", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY))
    ends = np.array(lmp.numpy.extract_compute("meso_ends", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY))
    ends = ends.astype(int).reshape(-1, 2)
    pairs = pairs.reshape(-1, 2)
    assert len(pairs) == len(ends), "pair/local and property/local saw different pairs"
    where = positions(lmp)
    if len(ends):
        apart = np.array([np.linalg.norm(where[a] - where[b]) for a, b in ends])
        assert np.allclose(apart, pairs[:, 0], rtol=1e-9, atol=1e-9), "rows out of step"
    repulsive = pairs[:, 1] > 0
    return {"ids": ends[repulsive], "force": pairs[repulsive, 1]}


def gathered(lmp, name, count):
    """A per-atom quantity of this (single-rank) run, ordered by atom ID.  Grains lost off the
    ground's edge leave gaps in the IDs, which gather_atoms does not allow, and 29Sep2021's
    gather_atoms_concat corrupts memory here: the local arrays are all the atoms on one rank."""
    n = lmp.extract_global("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id")[:n])
    values = np.array(lmp.numpy.extract_atom(name)[:n], float).reshape(n, count)
    return values[np.argsort(ids)]


def positions(lmp):
    """Positions of the grains (type 1) by atom ID (a dict: grains may be lost between two
    looks)."""
    n = lmp.extract_global("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id")[:n])
    grain = np.array(lmp.numpy.extract_atom("type")[:n]) == 1
    return dict(zip(ids[grain].tolist(), np.array(lmp.numpy.extract_atom("x")[:n], float)[grain]))


def max_move(before, after):
    common = before.keys() & after.keys()
    if not common:
        return math.inf
    return max(float(np.linalg.norm(after[i] - before[i])) for i in common)
