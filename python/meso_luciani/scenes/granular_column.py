# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/granular-column: its gallery section (a lanes scene)."""

import pathlib

import numpy as np

from ..uncertainty import confidence_interval
from .common import trend
from .lanes import lane_series, run, section

HALF = 4.0    # L0: the columns are 8 grains wide
# the scene's own seed first: its grains are displaced at random by 0.05 (in.lanes)
SEEDS = (4242, 5113, 6271, 7919, 8629)


def runout_exponent(lanes, obs):
    """(a = H0/L0, run-out dL/L0, the exponent p of a power-law fit dL/L0 ~ a^p)."""
    a = np.array([float(lane[6]) for lane in lanes]) / HALF
    lanes_only = {k: v for k, v in obs.items() if k not in ("frame", "frames")}
    runout = (lane_series(lanes_only, "width") / 2 - HALF) / HALF
    return a, runout, float(np.polyfit(np.log(a), np.log(runout), 1)[0])


def seeded_exponents(work, seeds=SEEDS, *variables):
    """The run-out exponent of the scene run in full for each seed."""
    out = []
    for seed in seeds:
        _, lanes, obs = run("granular-column", pathlib.Path(work) / f"seed{seed}", "-var",
                            "seed", str(seed), "-var", "image", "no", *variables)
        out.append(runout_exponent(lanes, obs)[2])
    return out


def gallery_section(tmp, figures):
    """Its lanes, measured (lanes.section), and what they say."""
    return section("granular-column", tmp, verdict)


def verdict(scene, work, tmp, lanes, obs, frame):
    """Run-out against the aspect ratio, beside experiments."""
    lines = []
    a, runout, p = runout_exponent(lanes, obs)
    mean, half = confidence_interval(seeded_exponents(pathlib.Path(tmp) / "seeds"))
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
              f"2/3 to 1).  Over {len(SEEDS)} seeds (the columns' grains displaced at random "
              f"by 0.05) the exponent is {mean:.2f} +- {half:.2f} (95%), "
              f"{'below' if mean + half < 2 / 3 else 'not below'} the 2/3 of the 2d "
              f"experiments; the 1/2 of axisymmetric columns above a of about 2 (Lube et "
              f"al. 2004; Lajeunesse et al. 2004) is "
              f"{'inside' if abs(mean - 0.5) <= half else 'outside'} that interval."]
    return lines
