# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/granular-to-creamy: its gallery section (a lanes scene)."""

from .common import trend
from .lanes import lane_series, section


def gallery_section(tmp, figures):
    """Its lanes, measured (lanes.section), and what they say."""
    return section("granular-to-creamy", tmp, verdict)


def verdict(scene, work, tmp, lanes, obs, frame):
    """Aspect ratio against Rs."""
    aspect = lane_series(obs, "aspect")
    lines = []
    lines.append(f"Aspect ratio rises with Rs (the cream keeps its shape): "
                 f"{trend(aspect, True)}.")
    return lines
