# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The uncertainty of a measurement repeated over seeds."""

import math

import numpy as np
from scipy import stats


def confidence_interval(values, level=0.95):
    """Mean of the finite values and the half-width of its Student-t interval (NaN with fewer
    than two)."""
    values = np.asarray([v for v in values if math.isfinite(v)], float)
    if len(values) == 0:
        return math.nan, math.nan
    if len(values) < 2:
        return float(values.mean()), math.nan
    return float(values.mean()), float(stats.t.ppf(0.5 + level / 2, len(values) - 1) *
                                       stats.sem(values))
