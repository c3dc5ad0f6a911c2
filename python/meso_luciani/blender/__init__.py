# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Rendering in Blender: render.py runs inside Blender (`blender -b --python render.py -- ...`),
with Blender's own Python; `script()` says where it is."""

import pathlib


def script():
    return pathlib.Path(__file__).resolve().parent / "render.py"
