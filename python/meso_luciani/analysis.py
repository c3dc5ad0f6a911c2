"""Measurements on scenes: what the tests assert and the docs tabulate."""

import numpy as np


def surface_profile(x, y, bin_width=1.0):
    """Bin centres and the height of the highest grain in each occupied bin."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    edges = np.arange(x.min(), x.max() + bin_width, bin_width)
    index = np.digitize(x, edges)
    centres, heights = [], []
    for k in np.unique(index):
        members = index == k
        centres.append(x[members].mean())
        heights.append(y[members].max())
    return np.array(centres), np.array(heights)


def pile_slope(x, y, floor=0.0, bin_width=1.0, lower=0.2, upper=0.8):
    """Mean slope (rise over run, both flanks) of a 2d heap.

    The surface is the highest grain per bin; on each side of the summit a straight line is
    fitted to the part of the surface between `lower` and `upper` of the heap's height.
    Returns (slope, height, base half-width)."""
    centres, heights = surface_profile(x, y, bin_width)
    heights = heights - floor
    top = heights.max()
    summit = centres[np.argmax(heights)]
    slopes = []
    for side in (centres < summit, centres > summit):
        band = side & (heights >= lower * top) & (heights <= upper * top)
        if band.sum() >= 2:
            slopes.append(abs(np.polyfit(centres[band], heights[band], 1)[0]))
    slope = float(np.mean(slopes)) if slopes else 0.0
    return slope, float(top), float(0.5 * (x.max() - x.min()))


def critical_timestep(K, Z, mu):
    """The velocity-Verlet stability limit of a two-body damped contact, written from its closed
    form (derived in src/MESO-LUCIANI/meso_law.h and doc/accuracy.md), independently of the C++
    that prints it: dt_c = (2/omega)(sqrt(1 + zeta^2) - zeta), and 2 mu / Z when K = 0."""
    if K == 0:
        return 2 * mu / Z
    omega, zeta = np.sqrt(K / mu), Z / (2 * np.sqrt(K * mu))
    return 2 / omega * (np.sqrt(1 + zeta ** 2) - zeta)
