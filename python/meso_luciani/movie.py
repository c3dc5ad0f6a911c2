# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Turn a sequence of pictures (`dump image` frames, the explorer's recordings, Blender's
renders) into an animation.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.movie 'frames/pile.*.png' pile.gif [--fps 15]

The frames are ordered by the number in their names (LAMMPS writes `pile.*.png` as pile.0.png,
pile.500.png, ...).  Both kinds are written by Debian's ffmpeg, which the set-up installs: a
.mp4 in H.264, and a .gif with a palette made for the sequence (palettegen) and only the
pixels that change stored from one frame to the next, which keeps 100 frames of a 720p scene
near 1 MB (Pillow's plain GIF of the same frames is twice that).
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


def make_movie(pattern, output, fps=15, width=None):
    """Write the frames matching `pattern` to `output` (.gif or .mp4), scaled to `width`
    pixels across when given; returns the frame count."""
    files = frame_files(pattern)
    if not output.endswith((".gif", ".mp4")):
        raise ValueError(f"meso_luciani.movie: {output!r}: expected a .gif or .mp4 file name")
    ffmpeg = shutil.which("ffmpeg")
    if not ffmpeg:
        raise RuntimeError("meso_luciani.movie: movies need ffmpeg (apt-get install ffmpeg; "
                           "cmake/setup-debian.sh installs it)")
    scale = f"scale={int(width)}:-2:flags=lanczos," if width else ""
    if output.endswith(".gif"):
        # one palette of 64 colours for the whole sequence (flat discs on white need no
        # more), each frame mapped onto it undithered, storing only the rectangle that
        # changed: 1.3 MB for 100 frames of the column at 720p, where 256 dithered colours
        # take 1.8 MB and Pillow's plain GIF 2.4 MB
        graph = (f"{scale}split[a][b];[a]palettegen=stats_mode=diff:max_colors=64[p];"
                 "[b][p]paletteuse=dither=none:diff_mode=rectangle")
        codec = ["-filter_complex", graph, "-loop", "0"]
    else:
        codec = ["-vf", f"{scale}pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
                 "-c:v", "libx264", "-crf", "23"]
    with tempfile.TemporaryDirectory() as tmp:
        for k, f in enumerate(files):
            os.symlink(os.path.abspath(f), os.path.join(tmp, f"frame{k:06d}.png"))
        subprocess.run([ffmpeg, "-y", "-loglevel", "error", "-framerate", str(fps), "-i",
                        os.path.join(tmp, "frame%06d.png"), *codec, output], check=True,
                       timeout=600)
    return len(files)


def main():
    parser = argparse.ArgumentParser(description="dump image frames -> .gif or .mp4")
    parser.add_argument("pattern", help="glob of the frames, e.g. 'out/pile.*.png' (quoted)")
    parser.add_argument("output", help="movie file, .gif or .mp4")
    parser.add_argument("--fps", type=float, default=15)
    parser.add_argument("--width", type=int, help="scale to this many pixels across")
    args = parser.parse_args()
    count = make_movie(args.pattern, args.output, args.fps, args.width)
    print(f"meso_luciani.movie: {count} frames -> {args.output}")


if __name__ == "__main__":
    main()
