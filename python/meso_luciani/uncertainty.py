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


def difference_interval(a, b, level=0.95):
    """Mean of a minus mean of b and the half-width of its Welch interval (unequal variances;
    NaN with fewer than two values on a side).  At level 0.90 the interval inside (-m, m) is
    the two one-sided tests' verdict of equivalence within m, each at 5%."""
    a = np.asarray([v for v in a if math.isfinite(v)], float)
    b = np.asarray([v for v in b if math.isfinite(v)], float)
    if len(a) < 2 or len(b) < 2:
        return math.nan, math.nan
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return (float(a.mean() - b.mean()),
            float(stats.t.ppf(0.5 + level / 2, dof) * math.sqrt(va + vb)))
