# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/granular-pile: its gallery section (a lanes scene)."""

import numpy as np

from ..granular import avalanches, contact_force_statistics
from ..readers import read_local_dump
from .lanes import lane_series, section


def gallery_section(tmp, figures):
    """Its lanes, measured (lanes.section), and what they say."""
    return section("granular-pile", tmp, verdict)


def verdict(scene, work, tmp, lanes, obs, frame):
    """Contact-force statistics and the surface flux's bursts."""
    width = lane_series(obs, "width")
    lines = []
    stats = contact_force_statistics(read_local_dump(work / f"{scene}.forces")[:, 1])
    lines.append(f"Contact forces ({stats['contacts']} repulsive contacts, from "
                 f"`compute pair/local`): normalised width {stats['width']:.2f} "
                 f"(0 for a uniform load, 1 for an exponential distribution); the tail "
                 f"P(f > x) over 1 < f/<f> < 3 decays as exp(-{stats['tail_decay']:.2f} x) "
                 f"(straightness r^2 = {stats['tail_r2']:.3f}; an exponential tail, "
                 f"as in granular force chains, gives 1).")
    series = np.loadtxt(work / f"{scene}.flux")
    count, sizes, _ = avalanches(series[:, 1], series[:, 2])
    flowing = series[:, 2]
    lines.append("")
    lines.append(f"Surface flux (grains flowing faster than 0.2 away from the jet, "
                 f"`{scene}.flux`): median {np.median(flowing):.0f} grains, "
                 f"{count} bursts above its running median (`avalanches`)" +
                 (f", sizes {np.min(sizes):.0f} to {np.max(sizes):.0f} grain-time "
                  f"units (median {np.median(sizes):.0f})" if count else "") +
                 "." + (("  A tenth of the pile or more is flowing at any time "
                         "(no tangential friction): these are bursts on a continuous "
                         "surface flow rather than the separate avalanches of a "
                         "frictional pile.") if np.median(flowing) > 0.1 * obs[1]["grains"]
                        else ""))
    return lines
