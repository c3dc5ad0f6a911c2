# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/paste-on-ground: its gallery section (a lanes scene)."""

import pathlib

import numpy as np

from ..granular import fold_count, thread_gaps
from .lanes import run, section


def gallery_section(tmp, figures):
    """Its lanes, measured (lanes.section), and what they say."""
    return section("paste-on-ground", tmp, verdict)


def verdict(scene, work, tmp, lanes, obs, frame):
    """Folds and gaps of the thread, beside an Rs = 1 contrast run."""
    lines = []
    contrast = pathlib.Path(tmp) / "paste-rs1"
    _, _, thin = run(scene, contrast, "-var", "Rs_first", "1", "-var", "Rs_last", "1",
                     "-var", "image", "no")
    thin_frame = thin.pop("frame")
    thin.pop("frames")
    for label, f in (("Rs = 4 (the scene)", frame), ("Rs = 1 (same K, Z)", thin_frame)):
        gaps = thread_gaps(f["id"], f["x"], f["y"])
        lines.append(f"* {label}: {fold_count(f['id'], f['x'])} folds (reversals of the "
                     f"thread by more than 2 along its extrusion order, `fold_count`); "
                     f"neighbours in extrusion order are {np.median(gaps):.2f} apart "
                     f"(median), {np.percentile(gaps, 90):.2f} (90th percentile) "
                     f"(`thread_gaps`: about 1 for a coherent thread).")
    lines.append("")
    lines.append("A fold count means something only for a coherent thread: at Rs = 1 "
                 "the stream breaks apart and its ID order jumps about.")
    return lines
