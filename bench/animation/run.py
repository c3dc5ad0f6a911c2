# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What a frame of an animation costs, stage by stage: the figures of doc/animation.md.

    PYTHONPATH=python /usr/bin/python3 bench/animation/run.py [--frames 24] [--out DIR]

A ball of toothpaste (examples/drop-a-blob, 3d, radius 4: 386 grains) and the same preset's
2d disk (233 grains) fall for 24 time units, one frame a time unit, with build/lmp-meso (one
rank, one thread), and each way to a picture is timed on the 3d frames: `dump image` (in a
second run that writes a PNG a frame, less the run without), meso_luciani.surface, Blender
(Cycles on the CPU, 960 x 540, 16 samples) on the surfaces and on the particles as spheres,
and meso_luciani.movie (GIF and MP4).  It prints the table doc/animation.md shows; wall
times, so compare them only within one run (the machine's other load moves them all).
"""

import argparse
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from meso_luciani import surface  # noqa: E402
from meso_luciani.blender import script as blender_script  # noqa: E402
from meso_luciani.movie import make_movie  # noqa: E402


def lmp(workdir, *variables):
    build = pathlib.Path(os.environ.get("MESO_LUCIANI_BUILD", ROOT / "build"))
    started = time.perf_counter()
    subprocess.run([str(build / "lmp-meso"), "-in", str(ROOT / "examples/drop-a-blob/in.drop-a-blob"),
                    "-var", "scenes", str(ROOT / "examples"), "-log", "log.lammps", "-screen",
                    "none", "-nocite", *variables], cwd=workdir, check=True,
                   env=dict(os.environ, OMP_NUM_THREADS="1"))
    elapsed = time.perf_counter() - started
    log = (pathlib.Path(workdir) / "log.lammps").read_text()
    steps = int(re.search(r"^Loop time of \S+ on \d+ procs for (\d+) steps", log, re.M).group(1))
    return elapsed, steps


def blender(out, *what):
    started = time.perf_counter()
    subprocess.run(["blender", "-b", "--factory-startup", "--python", str(blender_script()), "--",
                    *what, "--out", str(out), "--size", "960", "540", "--samples", "16"],
                   check=True, capture_output=True)
    return time.perf_counter() - started


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=24)
    parser.add_argument("--out", help="keep the outputs here (default: a scratch folder)")
    args = parser.parse_args()
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="animation-bench-"))
    frames = args.frames
    common = ["-var", "preset", "toothpaste", "-var", "time", str(frames), "-var", "dump_count",
              str(frames), "-var", "image", "no"]
    rows = []
    for dim, extra in ((2, ()), (3, ("-var", "dim", "3", "-var", "radius", "4"))):
        work = out / f"physics-{dim}d"
        work.mkdir(parents=True, exist_ok=True)
        elapsed, steps = lmp(work, *common, *extra)
        rows.append((f"physics, {dim}d (LAMMPS, 1 core)", elapsed / frames,
                     f"{steps // frames} steps a frame, {1e3 * elapsed / steps:.2f} ms a step"))
    three_d = ("-var", "dim", "3", "-var", "radius", "4")
    work = out / "images-3d"
    work.mkdir(exist_ok=True)
    steps_per_frame = steps // frames
    with_images, _ = lmp(work, *common, *three_d, "-var", "frames_every", str(steps_per_frame))
    rows.append(("dump image (LAMMPS, 1200 x 600)", (with_images - elapsed) / frames,
                 "its run less the run without"))
    dump = out / "physics-3d" / "drop-a-blob.dump"
    started = time.perf_counter()
    written = surface.surfaces(dump, out / "surfaces")
    rows.append(("meso_luciani.surface (OBJ)", (time.perf_counter() - started) / len(written),
                 f"{len(written[-1][1])} vertices a mesh"))
    last = written[-1][3]
    rows.append(("Blender, the surface (Cycles, 960 x 540, 16 samples)",
                 blender(out / "surface.png", "--mesh", str(last), "--floor",
                         str(out / "surfaces" / "floor.obj")), "one frame, start-up included"))
    rows.append(("Blender, the particles as spheres", blender(out / "spheres.png", "--particles",
                                                               str(dump)),
                 "one frame, start-up included"))
    pngs = sorted(work.glob("drop-a-blob.*.png"))
    for kind in ("gif", "mp4"):
        started = time.perf_counter()
        count = make_movie(str(work / "drop-a-blob.*.png"), str(out / f"movie.{kind}"), 15)
        size = (out / f"movie.{kind}").stat().st_size / 1e6
        rows.append((f"meso_luciani.movie, {kind.upper()}", (time.perf_counter() - started) / count,
                     f"{count} frames of {len(pngs)}, {size:.2f} MB"))
    print(f"| stage | seconds a frame | note |\n|---|---|---|")
    for name, seconds, note in rows:
        print(f"| {name} | {seconds:.3g} | {note} |")
    if not args.out:
        shutil.rmtree(out)


if __name__ == "__main__":
    main()
