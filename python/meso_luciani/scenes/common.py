# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What the scenes' gallery sections share: a run of a scene's input, its picture put in
its folder, a trend in words, and two ways of drawing a flow."""

import pathlib
import re
import shutil
import subprocess

import numpy as np

from .. import studies
from ..flow import velocity_field, vorticity


def run_example(scene, workdir, *variables, script=None, launcher=None):
    """Run examples/<scene>/in.<scene> (or the named script there) in `workdir` (made if
    needed) with -var NAME VALUE pairs, in `launcher` (command, environment) or the LAMMPS
    the studies launch (studies.lammps); returns (log text, its time step).  A failed run
    raises RuntimeError with the ends of its log and its error output."""
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    script = studies.scene_folder(scene) / (script or f"in.{scene}")
    command, env = launcher or studies.lammps()
    cmd = [*command, "-in", str(script), "-var", "scenes", str(studies.examples()),
           "-log", "log.lammps", "-screen", "none", "-nocite", *variables]
    done = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True)
    log = (workdir / "log.lammps").read_text() if (workdir / "log.lammps").exists() else ""
    if done.returncode != 0:
        raise RuntimeError(f"{script.name} {' '.join(variables)} failed:\n{log[-2000:]}"
                           f"{done.stderr[-2000:]}")
    return log, float(re.search(r"^timestep\s+([0-9.eE+-]+)\s*$", log, re.M).group(1))


def publish(scene, name, source=None, fig=None):
    """Put a picture next to its scene's README, its one copy (the gallery links to it): a file
    a run wrote (`source`) or a matplotlib figure."""
    target = studies.scene_folder(scene) / name
    if fig is not None:
        fig.savefig(target, dpi=100)
    else:
        shutil.copy(source, target)


def trend(values, rising):
    """Whether `values` rise (or fall) from each to the next, in words."""
    diffs = np.diff(values)
    if np.all(diffs > 0 if rising else diffs < 0):
        return "yes, at every step"
    first_last = values[-1] > values[0] if rising else values[-1] < values[0]
    return "overall (first to last lane), not at every step" if first_last else "no"


def flow_panel(ax, frame, Lx, Ly, cell, title, y_offset=0.5, walls=True):
    """Coarse-grained vorticity (colour) and streamlines of one frame: of a channel (its box
    starts at y = -0.5, and its walls are not periodic) or of a periodic box."""
    u, v, _ = velocity_field(frame["x"], frame["y"] + y_offset, frame["vx"], frame["vy"], Lx, Ly,
                             cell)
    omega = vorticity(u, v, Lx, Ly)
    if walls:
        omega[0] = omega[-1] = 0.0      # no difference across a wall
    ny, nx = u.shape
    limit = np.abs(omega).max() or 1.0
    ax.imshow(omega, origin="lower", extent=(0, Lx, 0, Ly), cmap="RdBu_r", vmin=-limit,
              vmax=limit, aspect="equal")
    ax.streamplot((np.arange(nx) + 0.5) * Lx / nx, (np.arange(ny) + 0.5) * Ly / ny, u, v,
                  color="k", density=1.2, linewidth=0.6, arrowsize=0.6)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def stack_images(paths, target, scale=2):
    """The pictures one above the other, scaled down by `scale`, saved as `target`."""
    from PIL import Image
    images = [Image.open(p).convert("RGB") for p in paths]
    w, h = images[0].size
    stack = Image.new("RGB", (w, h * len(images)), "white")
    for k, im in enumerate(images):
        stack.paste(im.resize((w, h)), (0, k * h))
    stack.resize((w // scale, h * len(images) // scale)).save(target)
