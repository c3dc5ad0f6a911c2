# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Turn a `dump image` sequence into an animation.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.movie 'frames/pile.*.png' pile.gif [--fps 15]

The frames are ordered by the number in their names (LAMMPS writes `pile.*.png` as pile.0.png,
pile.500.png, ...).  A .gif is written with Pillow (Debian's python3-pil, which matplotlib
already pulls in); a .mp4 with Debian's ffmpeg (`apt-get install ffmpeg`), which this project
does not install by default.
"""

import argparse
import glob
import os
import re
import shutil
import subprocess
import tempfile


def frame_files(pattern):
    """The files matching a glob pattern, in the order of the timestep in their names."""
    files = glob.glob(pattern)
    if not files:
        raise FileNotFoundError(f"meso_luciani.movie: no frames match {pattern!r}")

    def step(path):
        numbers = re.findall(r"\d+", os.path.basename(path))
        return (int(numbers[-1]) if numbers else -1, path)
    return sorted(files, key=step)


def make_movie(pattern, output, fps=15):
    """Write the frames matching `pattern` to `output` (.gif or .mp4); returns the frame count."""
    files = frame_files(pattern)
    if output.endswith(".gif"):
        from PIL import Image
        frames = [Image.open(f).convert("RGB") for f in files]
        frames[0].save(output, save_all=True, append_images=frames[1:],
                       duration=int(1000 / fps), loop=0)
        return len(files)
    if output.endswith(".mp4"):
        ffmpeg = shutil.which("ffmpeg")
        if not ffmpeg:
            raise RuntimeError("meso_luciani.movie: .mp4 needs ffmpeg (apt-get install ffmpeg); "
                               "a .gif needs only Pillow")
        with tempfile.TemporaryDirectory() as tmp:
            for k, f in enumerate(files):
                os.symlink(os.path.abspath(f), os.path.join(tmp, f"frame{k:06d}.png"))
            subprocess.run([ffmpeg, "-y", "-loglevel", "error", "-framerate", str(fps), "-i",
                            os.path.join(tmp, "frame%06d.png"), "-vf",
                            "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", output],
                           check=True)
        return len(files)
    raise ValueError(f"meso_luciani.movie: {output!r}: expected a .gif or .mp4 file name")


def main():
    parser = argparse.ArgumentParser(description="dump image frames -> .gif or .mp4")
    parser.add_argument("pattern", help="glob of the frames, e.g. 'out/pile.*.png' (quoted)")
    parser.add_argument("output", help="movie file, .gif or .mp4")
    parser.add_argument("--fps", type=float, default=15)
    args = parser.parse_args()
    count = make_movie(args.pattern, args.output, args.fps)
    print(f"meso_luciani.movie: {count} frames -> {args.output}")


if __name__ == "__main__":
    main()
