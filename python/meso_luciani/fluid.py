# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Fluid properties from the outputs of examples/fluid-properties/in.fluid-properties.

muller_plathe_viscosity: LAMMPS's fix viscosity swaps x momentum between the bottom slab and the
middle one of a periodic box; in the steady state the momentum it moves per time, over twice the
box width (the flux crosses two planes, half each way), is the shear stress, and the velocity
profile between the slabs its shear rate: eta = J / |dvx/dy|, both halves of the box fitted
apart and their slopes averaged.

green_kubo_viscosity: eta = A / T * int_0^inf <Pxy(0) Pxy(t)> dt in 2d (A the box's area, kB 1),
from fix ave/correlate's autocorrelation of Pxy and of (Pxx - Pyy)/2, the two shear components
of an isotropic fluid; the running integral's mean over its plateau.  Valid only at constant
energy for a conservative law: the dashpots of Z have no noise partner here, so their
fluctuations do not obey fluctuation-dissipation.

dashpot_viscosity: the dashpots' share of the shear viscosity in an affine shear, the virial
of F = -Z Ddot n summed over pairs: with Ddot = rate D nx ny, and <nx^2 ny^2> = 1/8 in 2d,
eta_Z = (pi/8) rho^2 Z int_0^Dv g(r) r^3 dr, which is pi rho^2 Z Dv^4 / 32 where g = 1 (a law
without conservative forces, such as IP2).  g(r) is compute rdf's, as in.fluid-properties
writes it.

isothermal_sound_speed: c_T = sqrt(dP/drho) at constant T from an equation of state (mass 1),
the slope of a straight fit through the points nearest the density asked for.
"""

import math

import numpy as np
from scipy import integrate, stats

from .readers import last_block, read_chunk_profile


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


def green_kubo_viscosity(correlation_path, area, temperature, dt, plateau=(0.2, 0.8)):
    """(eta, eta from Pxy, eta from (Pxx-Pyy)/2): the running integrals averaged over the
    `plateau` fraction of the lags kept."""
    rows = last_block(correlation_path, 2)
    lag_time = rows[:, 1] * dt
    etas = []
    for column in (3, 4):
        running = integrate.cumulative_trapezoid(rows[:, column], lag_time, initial=0.0)
        keep = (lag_time >= plateau[0] * lag_time[-1]) & (lag_time <= plateau[1] * lag_time[-1])
        etas.append(float(running[keep].mean()) * area / temperature)
    return float(np.mean(etas)), etas[0], etas[1]


def dashpot_viscosity(rdf_path, rho, Z, Dv):
    """eta_Z from the last g(r) of a compute rdf written by fix ave/time, integrated to Dv."""
    rows = last_block(rdf_path, 2)
    r, g = rows[:, 1], rows[:, 2]
    width = r[1] - r[0]
    # g is a bin average: the midpoint rule per bin, the bin that straddles Dv by its share
    share = np.clip((Dv - (r - width / 2)) / width, 0.0, 1.0)
    moment = float(np.sum(share * g * r ** 3) * width)
    return math.pi / 8.0 * rho * rho * Z * moment


def isothermal_sound_speed(rho, pressure, at=1.0, points=3):
    """c_T = sqrt(dP/drho) at density `at` from the `points` nearest it, and the slope."""
    rho, pressure = np.asarray(rho, float), np.asarray(pressure, float)
    nearest = np.argsort(np.abs(rho - at))[:points]
    slope = stats.linregress(rho[nearest], pressure[nearest]).slope
    return (math.sqrt(slope) if slope > 0 else math.nan), float(slope)


def effective_viscosity(stress_path, profile_path, Lx, H, after=0.5):
    """The viscosity the model's matter shows in examples/viscometer (plane Couette flow):
    eta = -<F_x on the top wall> / Lx / (dvx/dy), the force averaged over the part of the run
    after `after` of its length, the shear rate a straight fit to vx(y) over the middle half of
    the gap (away from the walls).  Returns (eta, shear rate, shear stress)."""
    series = np.loadtxt(stress_path)
    times, drag = series[:, 1], series[:, 2]
    stress = -float(drag[times >= after * times[-1]].mean()) / Lx
    y, count, vx = read_chunk_profile(profile_path)
    middle = (count > 0) & (y > 0.25 * H) & (y < 0.75 * H)
    rate = float(np.polyfit(y[middle], vx[middle], 1)[0])
    return stress / rate, rate, stress
