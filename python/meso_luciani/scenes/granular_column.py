# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/granular-column: its gallery section (a lanes scene)."""

import numpy as np

from .common import trend
from .lanes import lane_series, section


def gallery_section(tmp, figures):
    """Its lanes, measured (lanes.section), and what they say."""
    return section("granular-column", tmp, verdict)


def verdict(scene, work, tmp, lanes, obs, frame):
    """Run-out against the aspect ratio, beside experiments."""
    lines = []
    half = 4.0    # L0: the columns are 8 grains wide
    a = np.array([float(lane[6]) for lane in lanes]) / half
    runout = (lane_series(obs, "width") / 2 - half) / half
    p = np.polyfit(np.log(a), np.log(runout), 1)[0]
    lines += ["| a = H0/L0 | " + " | ".join(f"{v:.2f}" for v in a) + " |",
              "|---" * (len(a) + 1) + "|",
              "| run-out dL/L0 | " + " | ".join(f"{v:.2f}" for v in runout) + " |", "",
              f"Run-out rises with a: {trend(runout, True)}; a power-law fit gives "
              f"dL/L0 ~ a^{p:.2f}.  Experiments on 2d collapses of real (frictional) "
              f"grains find dL/L0 close to proportional to a below a of about 3 and "
              f"growing as a^(2/3) above (Lube et al. 2005; Lajeunesse et al. 2005; "
              f"Balmforth and Kerswell 2005), with dL/L0 near 1 at a = 1.  These "
              f"grains have no tangential friction: at the smallest a they run out "
              f"{runout[0]:.2f} L0 ({'further' if runout[0] > 1.2 else 'about as far'}), "
              f"and the growth with a is "
              f"{'weaker' if p < 0.6 else 'comparable'} (exponent {p:.2f} against "
              f"2/3 to 1)."]
    return lines
