# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Linear stability of the shear layer u = U tanh(y / delta), the reference of the
Kelvin-Helmholtz growth study (examples/kelvin-helmholtz/in.kelvin-helmholtz-linear).

The temporal Orr-Sommerfeld problem in units of U (half the velocity difference) and delta: for
a disturbance psi = phi(y) exp(i k (x - c t)),

    (u - c)(phi'' - k^2 phi) - u'' phi = (phi'''' - 2 k^2 phi'' + k^4 phi) / (i k Re),

Re = U delta / nu, phi = phi' = 0 far away; the growth rate is k Im(c) (times U/delta).  Solved
by Chebyshev collocation on |y| < half_width with the clamped fourth derivative of Trefethen's
Spectral Methods in MATLAB (program 40), as a generalised eigenproblem with scipy.linalg.eig.
Without viscosity (Re = inf) the largest growth rate is 0.1897 at k = 0.4446 (Michalke 1964,
J. Fluid Mech. 19, 543): the test of this solver.  The base flow is held frozen (parallel-flow
assumption): a viscous layer also spreads, by about nu t / delta, which this does not include.
Without viscosity, modes near the neutral k = 1 (Im c -> 0) have a critical layer thinner than
the collocation resolves and come out as 0: use it near the fastest mode, or with viscosity.
"""

import math

import numpy as np
from scipy import linalg, optimize


def chebyshev(n):
    """Trefethen's cheb: the differentiation matrix on the n + 1 Chebyshev points and them."""
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.hstack([2.0, np.ones(n - 1), 2.0]) * (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))
    return D, x


def growth_rate(k, reynolds=math.inf, points=120, half_width=12.0):
    """The largest temporal growth rate k Im(c) of the tanh layer at wavenumber k."""
    D, x = chebyshev(points)
    D2, D3, D4 = D @ D, D @ D @ D, D @ D @ D @ D
    # clamped phi = (1 - x^2) g: the fourth derivative acting on phi, in terms of g's values
    S = np.diag(np.hstack([0.0, 1.0 / (1.0 - x[1:-1] ** 2), 0.0]))
    D4 = (np.diag(1.0 - x ** 2) @ D4 - 8.0 * np.diag(x) @ D3 - 12.0 * D2) @ S
    inner = slice(1, points)
    D2, D4 = D2[inner, inner], D4[inner, inner]
    y = half_width * x[inner]
    D2, D4 = D2 / half_width ** 2, D4 / half_width ** 4
    u = np.tanh(y)
    u2 = -2.0 * np.tanh(y) / np.cosh(y) ** 2
    eye = np.eye(len(y))
    laplacian = D2 - k * k * eye
    A = np.diag(u) @ laplacian - np.diag(u2)
    if math.isfinite(reynolds):
        A = A - (D4 - 2.0 * k * k * D2 + k ** 4 * eye) / (1j * k * reynolds)
    c = linalg.eigvals(A, laplacian)
    c = c[np.isfinite(c) & (np.abs(c) < 10.0)]
    return float(k * c.imag.max())


def fastest_mode(reynolds=math.inf, **solver):
    """(k, growth rate) of the most unstable wavenumber at this Reynolds number."""
    best = optimize.minimize_scalar(lambda k: -growth_rate(k, reynolds, **solver),
                                    bounds=(0.05, 0.99), method="bounded",
                                    options={"xatol": 1e-4})
    return float(best.x), float(-best.fun)
