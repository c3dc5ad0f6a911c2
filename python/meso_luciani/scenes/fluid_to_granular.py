# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/fluid-to-granular: its gallery section (a lanes scene)."""

import pathlib

from .common import trend
from .lanes import lane_series, run, section


def gallery_section(tmp, figures):
    """Its lanes, measured (lanes.section), and what they say."""
    return section("fluid-to-granular", tmp, verdict)


def verdict(scene, work, tmp, lanes, obs, frame):
    """Aspect ratio against K; and the same collapse at one small Z for every K, the reason
    the scene scales Z."""
    aspect = lane_series(obs, "aspect")
    lines = []
    lines.append(f"Aspect ratio rises with K: {trend(aspect, True)}.")
    _, _, fixed = run(scene, pathlib.Path(tmp) / "fixed-z", "-var", "short", "1", "-var",
                      "Z_first", "0.1", "-var", "Z_last", "0.1", "-var", "image", "no")
    fixed.pop("frame")
    fixed.pop("frames")
    fixed_aspect = [fixed[k]["aspect"] for k in sorted(fixed)]
    lines += ["", "With one small Z (0.1) for every K, the stiffest lane is nearly elastic; its "
                  "grains bounce and spread instead of piling.  Short mode, K = 30, 300, 3000, "
                  "30000: aspect " + ", ".join(f"{a:.3f}" for a in fixed_aspect) + ".  The "
                  "scene keeps the contact damping ratio instead (Z grows with sqrt(K))."]
    return lines
