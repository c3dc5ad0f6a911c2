# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The rotating-drum study: the surface angle against the Froude number, and the wall's grip.

examples/drum/in.drum in 2d: a bed of 200 polydisperse grains in a drum of radius 12.5 whose
wall is a ring of atoms turned by fix move rotate.  Three models on the same drum and seeds:
pair_style meso/visco-elastic (no tangential force, by design), LAMMPS's pair_style granular
with the same normal force and no friction, and the same with friction 0.5.  Swept: the Froude
number Fr = omega^2 R / g (0.003, 0.01, 0.03: the rolling regime) on a wall of atoms 1.0
apart, and for the meso model at Fr = 0.01 the wall's spacing (0.25 to 2 grain diameters),
which sets how rough the wall is.  Each point over 3 seeds, 3 turns each, the first one
discarded, with a 95% Student-t interval.

Measured per run, on 24 frames a turn of the last two turns:
- the surface angle: the highest grain's top (y + R) in bins 1 wide across the middle half of
  the bed's surface, a straight line fitted to it (meso_luciani.granular.surface_profile);
- the wall grip: the mean tangential speed of the grains whose centres lie within 1.2 of the
  wall, over the wall's own speed omega r at their radius: 1 when the bed turns with the wall,
  0 when it slides; the slip is 1 minus it.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies drum            # the runs (~6 min)
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies drum --from-csv # redraw, no runs

Writes examples/drum/{drum.csv,drum.png,beds.png} and the drum section of doc/gallery.md.
"""

import math
import re
import tempfile
import time
import pathlib

import numpy as np
from scipy import stats

from meso_luciani.docs import rerun_line, run_time, section
from meso_luciani.granular import surface_profile
from meso_luciani.readers import read_dump
from meso_luciani.scenes.common import run_example
from meso_luciani.studies import scene_folder
from meso_luciani.studies.runner import CsvStudy
from meso_luciani.uncertainty import confidence_interval, difference_interval

HERE = scene_folder("drum")
CSV = HERE / "drum.csv"
SEEDS = (4767, 5113, 6271)
MODELS = (("meso", 0.0), ("granular", 0.0), ("granular", 0.5))
FROUDE = (0.003, 0.01, 0.03)
SPACINGS = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0)
BASE = {"froude": 0.01, "spacing": 1.0}
GRIPS = 0.75    # a wall "holds" the bed when the grip is above this within its interval
RADIUS, TURNS, FRAMES_PER_TURN, WALL_LAYER = 12.5, 3, 24, 1.2    # in.drum's radius
COLUMNS = ["style", "mu", "froude", "spacing", "seed", "angle", "angle_sd", "grip", "frames",
           "wall_s"]


def label(style, mu):
    if style == "meso":
        return "meso/visco-elastic"
    return f"granular, friction {mu:g}" if mu else "granular, no friction"


def points():
    """(style, mu, froude, spacing) of every run, without the seed."""
    found = [(style, mu, fr, BASE["spacing"]) for style, mu in MODELS for fr in FROUDE]
    found += [(style, 0.0, BASE["froude"], s) for style in ("meso", "granular")
              for s in SPACINGS if s != BASE["spacing"]]
    return found


def frame_angle(frame):
    """The surface angle of one frame, degrees (positive: rising to the right)."""
    x, y, r = frame["x"], frame["y"], frame["radius"]
    centres, tops = surface_profile(x, y + r, 1.0)
    middle = 0.5 * (centres.min() + centres.max())
    half = 0.25 * (centres.max() - centres.min())
    band = np.abs(centres - middle) <= half
    if band.sum() < 3:
        return math.nan
    return math.degrees(math.atan(stats.linregress(centres[band], tops[band]).slope))


def frame_grip(frame, omega, radius):
    """Mean tangential speed of the grains at the wall over the wall's speed there."""
    x, y, vx, vy = frame["x"], frame["y"], frame["vx"], frame["vy"]
    r = np.hypot(x, y)
    at_wall = r > radius - WALL_LAYER
    if not at_wall.any():
        return math.nan
    tangential = (x * vy - y * vx)[at_wall] / r[at_wall]
    return float(tangential.mean() / (omega * r[at_wall].mean()))


def measure(frames, drum):
    """(mean angle, its sd over frames, mean grip, frames used) of the frames after the first
    turn; `drum` is what in.drum printed (run_drum)."""
    first = drum["settle_steps"] + drum["turn_steps"]
    used = [frames[s] for s in sorted(frames) if s >= first]
    angles = np.array([frame_angle(f) for f in used])
    grips = np.array([frame_grip(f, drum["omega"], drum["radius"]) for f in used])
    return (float(np.nanmean(angles)), float(np.nanstd(angles)), float(np.nanmean(grips)),
            len(used))


DRUM_LINE = re.compile(r"^drum: turns from step (\d+), (\d+) steps a turn, omega (\S+), "
                       r"radius (\S+)$", re.M)


def run_drum(command, env, style, mu, froude, spacing, seed, workdir):
    """One drum: its frames, and what in.drum printed of itself (the step its turns start at,
    the steps of a turn, omega and the radius)."""
    workdir = pathlib.Path(workdir)
    args = ["-var", "style", style, "-var", "mu", str(mu), "-var", "froude", str(froude),
            "-var", "spacing", str(spacing), "-var", "seed", str(seed), "-var", "image", "no",
            "-var", "turns", str(TURNS), "-var", "frames_per_turn", str(FRAMES_PER_TURN)]
    log, _ = run_example("drum", workdir, *args, launcher=(command, env))
    settle, turn, omega, radius = DRUM_LINE.search(log).groups()
    return read_dump(workdir / "drum.dump"), {
        "settle_steps": int(settle), "turn_steps": int(turn), "omega": float(omega),
        "radius": float(radius)}


def one_run(job, command, env):
    style, mu, froude, spacing, seed = job
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        frames, drum = run_drum(command, env, style, mu, froude, spacing, seed, tmp)
    angle, spread, grip, used = measure(frames, drum)
    return {"style": style, "mu": mu, "froude": froude, "spacing": spacing, "seed": seed,
            "angle": angle, "angle_sd": spread, "grip": grip, "frames": used,
            "wall_s": time.time() - start}


def summary(rows):
    """{(style, mu, froude, spacing): (angle mean, half-width, grip mean, half-width, n)}."""
    groups = {}
    for r in rows:
        groups.setdefault((r["style"], r["mu"], r["froude"], r["spacing"]), []).append(r)
    out = {}
    for k, members in groups.items():
        angle = confidence_interval([m["angle"] for m in members])
        grip = confidence_interval([m["grip"] for m in members])
        out[k] = (angle[0], angle[1], grip[0], grip[1], len(members))
    return out


def draw(rows, out=HERE):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    stats_ = summary(rows)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    for (style, mu), colour in zip(MODELS, ("tab:red", "tab:blue", "tab:green")):
        pts = [(fr, stats_[(style, mu, fr, BASE["spacing"])]) for fr in FROUDE
               if (style, mu, fr, BASE["spacing"]) in stats_]
        left.errorbar([p[0] for p in pts], [p[1][0] for p in pts],
                      yerr=[np.nan_to_num(p[1][1]) for p in pts], fmt="o-", capsize=3,
                      color=colour, label=label(style, mu))
    left.set_xscale("log")
    left.set_xlabel("Froude number omega^2 R / g")
    left.set_ylabel("surface angle (degrees), mean +- 95%")
    left.legend(fontsize=7)
    twin = right.twinx()
    for style, colour in (("meso", "tab:red"), ("granular", "tab:blue")):
        pts = [(s, stats_[(style, 0.0, BASE["froude"], s)]) for s in SPACINGS
               if (style, 0.0, BASE["froude"], s) in stats_]
        right.errorbar([p[0] for p in pts], [p[1][2] for p in pts],
                       yerr=[np.nan_to_num(p[1][3]) for p in pts], fmt="o-", capsize=3,
                       color=colour, label=f"wall grip, {label(style, 0.0)}")
        twin.errorbar([p[0] for p in pts], [p[1][0] for p in pts],
                      yerr=[np.nan_to_num(p[1][1]) for p in pts], fmt="s--", capsize=3,
                      color=colour, alpha=0.5, label=f"surface angle, {label(style, 0.0)}")
    right.set_xlabel(f"wall atoms' spacing (grain diameters), Fr = {BASE['froude']:g}")
    right.set_ylabel("grains' speed at the wall / wall's speed")
    twin.set_ylabel("surface angle (degrees)")
    right.set_ylim(0, 1.1)
    right.legend(loc="center right", fontsize=6)
    twin.legend(loc="lower right", fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "drum.png", dpi=90)
    plt.close(fig)


def draw_beds(command, env, out=HERE):
    """beds.png: the last frame of one drum per model at the base point (first seed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(MODELS), figsize=(4 * len(MODELS), 4))
    for ax, (style, mu) in zip(axes, MODELS):
        with tempfile.TemporaryDirectory() as tmp:
            frames, _ = run_drum(command, env, style, mu, BASE["froude"], BASE["spacing"],
                                 SEEDS[0], tmp)
        last = frames[max(frames)]
        for cx, cy, rr in zip(last["x"], last["y"], last["radius"]):
            ax.add_patch(plt.Circle((cx, cy), rr, fc="tan", ec="0.3", lw=0.3))
        ax.add_patch(plt.Circle((0, 0), RADIUS, fill=False, ec="k", lw=1.5))
        ax.set_xlim(-RADIUS - 1, RADIUS + 1)
        ax.set_ylim(-RADIUS - 1, RADIUS + 1)
        ax.set_aspect("equal")
        ax.axis("off")
        ax.set_title(f"{label(style, mu)}, Fr {BASE['froude']:g}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "beds.png", dpi=80)
    plt.close(fig)


def gallery_lines(rows, elapsed=None):
    stats_ = summary(rows)
    table = ["| model | Fr | wall spacing | surface angle (deg) | wall grip | seeds |",
             "|---|---|---|---|---|---|"]
    for style, mu, fr, spacing in points():
        if (style, mu, fr, spacing) not in stats_:
            continue
        a, ah, g, gh, n = stats_[(style, mu, fr, spacing)]
        table.append(f"| {label(style, mu)} | {fr:g} | {spacing:g} | {a:.1f} +- {ah:.1f} | "
                     f"{g:.2f} +- {gh:.2f} | {n} |")

    def at(style, mu, fr=BASE["froude"], spacing=BASE["spacing"]):
        return stats_.get((style, mu, fr, spacing), (math.nan,) * 5)

    meso, smooth, rough = at("meso", 0.0), at("granular", 0.0), at("granular", 0.5)

    def welch(a, b):
        return difference_interval(
            [r["angle"] for r in rows if (r["style"], r["mu"], r["froude"], r["spacing"]) == a],
            [r["angle"] for r in rows if (r["style"], r["mu"], r["froude"], r["spacing"]) == b])

    same = [(fr, welch(("meso", 0.0, fr, BASE["spacing"]), ("granular", 0.0, fr, BASE["spacing"])))
            for fr in FROUDE]
    findings = [
        f"* At Fr = {BASE['froude']:g} on the wall of spacing {BASE['spacing']:g}: the meso "
        f"model stands at {meso[0]:.1f} +- {meso[1]:.1f} deg, LAMMPS's granular style with the "
        f"same normal force and no friction at {smooth[0]:.1f} +- {smooth[1]:.1f} deg, and "
        f"with friction 0.5 at {rough[0]:.1f} +- {rough[1]:.1f} deg.  Meso minus frictionless "
        "granular, per Fr (Welch 95%): " +
        ", ".join(f"{d:+.1f} +- {h:.1f} deg at {fr:g}" for fr, (d, h) in same) + "."]
    for style in ("meso", "granular"):
        grips = [(s, at(style, 0.0, spacing=s)) for s in SPACINGS]
        gripping = [s for s, v in grips if v[2] - v[3] >= GRIPS]
        sliding = [s for s, v in grips if v[2] + v[3] < GRIPS]
        findings.append(
            f"* The wall grip of the {label(style, 0.0)} bed against the wall's spacing: " +
            ", ".join(f"{g[2]:.2f} +- {g[3]:.2f} at {s:g}" for s, g in grips) + ".  " +
            (f"Walls of atoms {', '.join(f'{s:g}' for s in gripping)} grain diameters apart "
             f"hold the bed (grip above {GRIPS:g} within the interval)" if gripping else
             f"No spacing swept holds the bed (grip above {GRIPS:g})") +
            (f"; on {', '.join(f'{s:g}' for s in sliding)} it slips on the wall (grip below "
             f"{GRIPS:g} within the interval) and stands lower." if sliding else "."))
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("drum", "python/meso_luciani/studies/drum.py", [
        "## drum: a rotating drum, its surface angle and the wall's grip", "",
        "`examples/drum/in.drum`: 200 grains of diameters 0.8 - 1.2 (`size radius`) in a 2d "
        f"drum of radius {RADIUS:g} whose wall is a ring of touching atoms turned by LAMMPS's "
        "`fix move rotate` (frozen atoms moved by a fix are walls of any shape: `fix "
        "meso/ground` is a plane).  The same drum and seeds in `pair_style granular` (hooke "
        "with the same K, a dashpot on the normal velocity, a tangential force capped at mu "
        "times the normal one).  Three turns a run, the first discarded; 24 frames a turn.  "
        "The angle is a line fitted to the top of the middle half of the bed; the wall grip "
        "is the grains' tangential speed within 1.2 of the wall over the wall's speed there.  "
        "Each point: 3 seeds, mean with its 95% Student-t interval.", "",
        "![drum](../examples/drum/drum.png)", "",
        "![beds](../examples/drum/beds.png)", "",
        rerun_line("drum", took, CSV), "",
        *table, "", *findings, ""])


class Drum(CsvStudy):
    name, missing = "drum", True
    csv, columns, text = CSV, COLUMNS, ("style",)
    keys, seed_values = ("style", "mu", "froude", "spacing"), SEEDS
    drawing, writing = staticmethod(draw), staticmethod(gallery_lines)

    def points(self):
        return points()

    def run(self, job):
        return one_run(job, self.command, self.env)

    def report(self, done, total, job, row):
        print(f"{done}/{total} {label(row['style'], row['mu'])} Fr {row['froude']:g} spacing "
              f"{row['spacing']:g} seed {row['seed']}: {row['angle']:.2f} deg, grip "
              f"{row['grip']:.2f}", flush=True)

    def rows(self, results, done, args):
        draw_beds(self.command, self.env)
        return list(done) + list(results)


STUDY = Drum()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
