# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The time-step limit of the law, from its closed form."""

import numpy as np


def critical_timestep(K, Z, mu):
    """The velocity-Verlet stability limit of a two-body damped contact, written from its closed
    form (derived in src/MESO-LUCIANI/meso_law.h and doc/accuracy.md), independently of the C++
    that prints it: dt_c = (2/omega)(sqrt(1 + zeta^2) - zeta), and 2 mu / Z when K = 0."""
    if K == 0:
        return 2 * mu / Z
    omega, zeta = np.sqrt(K / mu), Z / (2 * np.sqrt(K * mu))
    return 2 / omega * (np.sqrt(1 + zeta ** 2) - zeta)


def links_timestep(Z, De, Dv, dim=2, mass=1.0):
    """About the step that all of a grain's viscous links allow together, dim m / (Z n), for
    the n grains within Dv of it when close packed (hex in 2d, fcc in 3d, neighbours De apart):
    the two-body step alone lets a paste of Rs 4 (58 links a grain in 2d) blow up.  The pair
    style checks the network's real step; this estimate errs low (0.7 of it for Rs 4 in 2d).
    Infinite without viscous links."""
    density = 2 / np.sqrt(3) / De ** 2 if dim == 2 else np.sqrt(2) / De ** 3
    links = (np.pi * Dv ** 2 if dim == 2 else 4 / 3 * np.pi * Dv ** 3) * density
    return dim * mass / (Z * links) if Z * links > 0 else np.inf


def safe_timestep(K, Z, De, Dv, dim=2, fraction=0.2, mass=1.0, ground=None):
    """The step the drop-a-blob scene and the explorer take: `fraction` of the two-body critical
    step (of a grain pair, and of a grain on a `ground` (K, Z) of infinite mass), or half of
    links_timestep, whichever is smallest."""
    steps = [fraction * critical_timestep(K, Z, 0.5 * mass) if K or Z else np.inf,
             0.5 * links_timestep(Z, De, Dv, dim, mass)]
    if ground:
        steps.append(fraction * critical_timestep(ground[0], ground[1], mass))
    return float(min(steps))
