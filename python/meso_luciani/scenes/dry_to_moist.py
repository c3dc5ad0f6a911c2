# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/dry-to-moist: its gallery section (a lanes scene)."""

from .common import trend
from .lanes import lane_series, section


def gallery_section(tmp, figures):
    """Its lanes, measured (lanes.section), and what they say."""
    return section("dry-to-moist", tmp, verdict)


def verdict(scene, work, tmp, lanes, obs, frame):
    """Slope, width and contacts from dry to moist."""
    slope = lane_series(obs, "slope")
    width = lane_series(obs, "width")
    lines = []
    contacts = lane_series(obs, "elastic_contacts")
    lines.append(f"Slope falls from dry to moist: {trend(slope, False)}.  "
                 f"Base width rises (spreading): {trend(width, True)}.  "
                 f"Contacts per grain rise (closer packing of the softer grains, so part "
                 f"of a lower heap is compaction): {trend(contacts, True)}.")
    return lines
