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
