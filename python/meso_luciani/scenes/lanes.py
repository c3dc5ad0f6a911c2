# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The lanes scenes (examples/lanes/in.lanes): a run's lanes measured, and their gallery section."""

import pathlib
import re

import numpy as np

from . import REGISTRY
from ..granular import lane_observables, spreading_rate
from ..readers import read_dump
from .common import publish, run_example


def run(scene, workdir, *variables):
    """A lanes scene: (log, the lane lines, lane_observables of the last frame plus the frame
    and every frame by time)."""
    log, dt = run_example(scene, workdir, *variables)
    lanes = re.findall(r"^lane (\d+): types \d+ \d+, K = (\S+) Z = (\S+) Rs = (\S+) De = (\S+) Dv = (\S+) rows = (\S+)",
                       log, re.M)
    frames = read_dump(pathlib.Path(workdir) / f"{scene}.dump")
    last = frames[max(frames)]
    timed = {step * dt: frame for step, frame in frames.items()}
    return log, lanes, dict(lane_observables(last), frame=last, frames=timed)


def lane_series(obs, name):
    """One observable of every lane (lane_observables), in lane order."""
    return np.array([obs[k][name] for k in sorted(obs)])


def section(scene, tmp, verdict):
    """The gallery section of a lanes scene run in full: its picture, a table of every lane's
    parameters and observables, the spreading rates, and what `verdict` (a function of the
    scene, its folder, the scratch folder, the lanes, their observables and the last frame)
    makes of them."""
    work = pathlib.Path(tmp) / scene
    _, lanes, obs = run(scene, work, "-var", "dump_count", "20")
    publish(scene, f"{scene}.png", work / f"{scene}.png")
    entry = REGISTRY[scene]
    out = [f"## {scene}", "", f"Paper: {entry.paper}.  {entry.what}", "",
           f"![{scene}](../examples/{scene}/{scene}.png)", "",
           f"`build/lmp-meso -in examples/{scene}/in.{scene}` "
           f"(short mode: `-var short 1`)", "",
           "| lane | K | Z | Rs | grains | aspect | slope | width | contacts | links |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    frame = obs.pop("frame")
    timed = obs.pop("frames")
    for (lane, K, Z, Rs, De, Dv, rows) in lanes:
        o = obs[int(lane)]
        out.append(f"| {lane} | {float(K):.4g} | {float(Z):.3g} | {float(Rs):.3g} | "
                   f"{o['grains']} | {o['aspect']:.3f} | {o['slope']:.3f} | "
                   f"{o['width']:.1f} | {o['elastic_contacts']:.2f} | "
                   f"{o['viscous_links']:.2f} |")
    end = max(timed)
    rates = [spreading_rate(timed, lane=k, after=0.5 * end)[0] for k in sorted(obs)]
    out += ["", "Spreading rate over the second half of the run (growth of the half-width "
                "per unit time, `spreading_rate`), lane by lane: " +
            ", ".join(f"{r:.3f}" for r in rates) + "."]
    out.append("")
    out += verdict(scene, work, tmp, lanes, obs, frame)
    out.append("")
    return out
