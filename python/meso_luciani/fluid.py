# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Fluid properties from the outputs of examples/fluid-properties/in.fluid-properties.

muller_plathe_viscosity: LAMMPS's fix viscosity swaps x momentum between the bottom slab and the
middle one of a periodic box; in the steady state the momentum it moves per time, over twice the
box width (the flux crosses two planes, half each way), is the shear stress, and the velocity
profile between the slabs its shear rate: eta = J / |dvx/dy|, both halves of the box fitted
apart and their slopes averaged.

isothermal_sound_speed: c_T = sqrt(dP/drho) at constant T from an equation of state (mass 1),
the slope of a straight fit through the points nearest the density asked for.
"""

import math

import numpy as np
from scipy import stats

from .analysis import read_chunk_profile


def muller_plathe_viscosity(flux_path, profile_path, Lx, Ly):
    """(eta, flux J, shear rate, r^2 of the worse half's fit); the profile's bins are in
    reduced units of the box height Ly."""
    series = np.loadtxt(flux_path)
    time, swapped = series[:, 1], series[:, 2]
    J = stats.linregress(time, swapped).slope / (2.0 * Lx)
    y, count, vx = read_chunk_profile(profile_path)
    y, n = y * Ly, len(y)
    # the two halves between the swap slabs (bin 0 and bin n/2), each slab's neighbours left out
    halves = [slice(1, n // 2), slice(n // 2 + 1, n)]
    fits = [stats.linregress(y[h], vx[h]) for h in halves]
    rate = float(np.mean([abs(f.slope) for f in fits]))
    return abs(J) / rate, abs(J), rate, float(min(f.rvalue ** 2 for f in fits))


def isothermal_sound_speed(rho, pressure, at=1.0, points=3):
    """c_T = sqrt(dP/drho) at density `at` from the `points` nearest it, and the slope."""
    rho, pressure = np.asarray(rho, float), np.asarray(pressure, float)
    nearest = np.argsort(np.abs(rho - at))[:points]
    slope = stats.linregress(rho[nearest], pressure[nearest]).slope
    return (math.sqrt(slope) if slope > 0 else math.nan), float(slope)
