# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The browser test's picture comparison: how far a recording's first PNG frame, its GIF's
first frame and its MP4's first frame are from a screenshot of the page's canvas, and, as a
control, how far the canvas is from itself upside down and coloured otherwise.

    /usr/bin/python3 compare_recording.py CANVAS.png RECORDING_FOLDER      (prints JSON)

Each distance is the mean absolute difference of the RGB values (0-255) after the frame is
shrunk to the canvas's size; a frame that looks like the page is within a few units."""

import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image


def rgb(image, size):
    return np.asarray(image.convert("RGB").resize(size, Image.LANCZOS), float)


def main():
    canvas_path, folder = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    canvas = Image.open(canvas_path).convert("RGB")
    size = canvas.size
    reference = np.asarray(canvas, float)
    with tempfile.TemporaryDirectory() as tmp:
        first_of_mp4 = pathlib.Path(tmp) / "first.png"
        subprocess.run(["ffmpeg", "-loglevel", "error", "-i", str(folder / "movie.mp4"),
                        "-frames:v", "1", str(first_of_mp4)], check=True)
        frames = {"png": Image.open(sorted(folder.glob("frame.*.png"))[0]),
                  "gif": Image.open(folder / "movie.gif"), "mp4": Image.open(first_of_mp4)}
        distance = {name: float(np.mean(np.abs(rgb(image, size) - reference)))
                    for name, image in frames.items()}
        distance["sizes"] = {name: list(image.size) for name, image in frames.items()}
    distance["upside_down"] = float(np.mean(np.abs(reference[::-1] - reference)))
    distance["other_colours"] = float(np.mean(np.abs(reference[:, :, ::-1] - reference)))
    print(json.dumps(distance))


if __name__ == "__main__":
    main()
