# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Flow fields and their spectra: velocity, vorticity and thermal temperature on a grid, Fourier
modes and their exponential growth, eddies, jet fronts, shear layers, mixing, shedding
spectra, and a gas's distance from Maxwell's distribution."""

import numpy as np


def velocity_field(x, y, vx, vy, Lx, Ly, cell=2.0):
    """Coarse-grained velocity on a periodic grid of cells about `cell` wide: the mean vx, vy
    of the particles in each cell (zero in an empty cell).  Returns (vx, vy, counts) arrays of
    shape (ny, nx), row j at y = (j + 1/2) Ly / ny."""
    nx, ny = max(1, int(round(Lx / cell))), max(1, int(round(Ly / cell)))
    i = np.floor(np.mod(x, Lx) / Lx * nx).astype(int) % nx
    j = np.floor(np.mod(y, Ly) / Ly * ny).astype(int) % ny
    counts = np.zeros((ny, nx))
    u = np.zeros((ny, nx))
    v = np.zeros((ny, nx))
    np.add.at(counts, (j, i), 1.0)
    np.add.at(u, (j, i), vx)
    np.add.at(v, (j, i), vy)
    filled = counts > 0
    u[filled] /= counts[filled]
    v[filled] /= counts[filled]
    return u, v, counts


def vorticity(u, v, Lx, Ly):
    """omega = dv/dx - du/dy of a periodic grid field (central differences)."""
    ny, nx = u.shape
    dx, dy = Lx / nx, Ly / ny
    dvdx = (np.roll(v, -1, axis=1) - np.roll(v, 1, axis=1)) / (2 * dx)
    dudy = (np.roll(u, -1, axis=0) - np.roll(u, 1, axis=0)) / (2 * dy)
    return dvdx - dudy


def thermal_temperature(x, y, vx, vy, Lx, Ly, cell=4.0):
    """The temperature of a flow (2d, mass 1, kB 1): <|v - u|^2> / 2 with u the mean velocity
    of the particle's cell (`velocity_field`), each cell's mean costing its particles one
    degree of freedom per direction (so a cell of n holds n - 1 of them)."""
    x, y, vx, vy = (np.asarray(a, float) for a in (x, y, vx, vy))
    u, v, counts = velocity_field(x, y, vx, vy, Lx, Ly, cell)
    ny, nx = u.shape
    i = np.floor(np.mod(x, Lx) / Lx * nx).astype(int) % nx
    j = np.floor(np.mod(y, Ly) / Ly * ny).astype(int) % ny
    n = counts[j, i]
    weight = np.where(n > 1, n / np.maximum(n - 1, 1), 0.0)
    return float(np.sum(weight * ((vx - u[j, i]) ** 2 + (vy - v[j, i]) ** 2)) / 2 / len(vx))


def mode_amplitude(v, mode, rows=None):
    """Amplitude of the Fourier mode `mode` (cycles per box length) of a periodic signal along
    x: of a 1-d series (an interface's heights), or of each row of a grid field (the
    transverse velocity), averaged over the rows given (default: all)."""
    v = np.atleast_2d(np.asarray(v, float))
    if rows is not None:
        v = v[rows]
    v = v - v.mean(axis=1, keepdims=True)
    spectrum = np.abs(np.fft.rfft(v, axis=1)) / v.shape[1] * 2
    return float(spectrum[:, mode].mean())


def exponential_growth_rate(times, amplitudes):
    """Exponential growth rate of a positive series: slope of ln(amplitude) against time."""
    times, amplitudes = np.asarray(times, float), np.asarray(amplitudes, float)
    keep = amplitudes > 0
    return float(np.polyfit(times[keep], np.log(amplitudes[keep]), 1)[0])


def count_eddies(omega, threshold=0.5, min_separation=3):
    """Eddies as local extrema of the vorticity: cells whose |omega| is the largest within
    `min_separation` cells (periodic) and above `threshold` times the largest |omega|."""
    w = np.abs(np.asarray(omega))
    peak = w.max()
    if peak == 0:
        return 0
    is_max = w >= threshold * peak
    for dj in range(-min_separation, min_separation + 1):
        for di in range(-min_separation, min_separation + 1):
            if dj or di:
                is_max &= w >= np.roll(np.roll(w, dj, axis=0), di, axis=1)
    return int(is_max.sum())


def jet_front(centreline, Lx, start, speed):
    """How far a jet reaches: the distance from `start` (where the jet enters) to the first
    cell downstream whose centreline speed (a row of a velocity_field, cells across Lx) has
    fallen below `speed`.  A jet that keeps `speed` through the whole row reaches Lx - start."""
    centreline = np.asarray(centreline, dtype=float)
    x = (np.arange(len(centreline)) + 0.5) * Lx / len(centreline)
    slow = np.nonzero((x > start) & (centreline < speed))[0]
    return (x[slow[0]] if len(slow) else Lx) - start


def rotational_area(omega, noise, cell_area, factor=3.0):
    """The area over which the flow turns: cells whose |omega| exceeds `factor` times the
    `noise` level of the vorticity (its rms in a control run), times the area of one cell."""
    return float((np.abs(np.asarray(omega)) > factor * noise).sum() * cell_area)


def shear_layer_fluctuation(frames, Lx, Ly, layer_y, half_width=4.0, cell=2.0, y_offset=0.5):
    """How much a shear layer waves: the rms coarse-grained transverse velocity (velocity_field
    cells about `cell` wide) within `half_width` of the layer at y = layer_y, and in the bulk
    away from it and from the wall rows, over the second half of `frames` (read_dump).  Returns
    (layer rms, bulk rms).  `y_offset` shifts y into [0, Ly) for a box that starts at -0.5."""
    steps = sorted(frames)
    v = []
    for step in steps[len(steps) // 2:]:
        f = frames[step]
        v.append(velocity_field(f["x"], f["y"] + y_offset, f["vx"], f["vy"], Lx, Ly, cell)[1])
    v = np.array(v)
    ny = v.shape[1]
    y = (np.arange(ny) + 0.5) * Ly / ny
    layer = np.abs(y - layer_y) < half_width
    bulk = ~layer
    bulk[:2] = bulk[-2:] = False
    return float(np.sqrt((v[:, layer] ** 2).mean())), float(np.sqrt((v[:, bulk] ** 2).mean()))


def marker_mixing(types, y, Ly, marker=2, bins=40):
    """How far two streams have interpenetrated, from a passive marker (the type of the
    particles that started in the band Ly/4 < y < 3Ly/4): the integral over y of 4 c (1 - c),
    c the marker fraction per horizontal slab, halved for the two shear layers.  0 while the
    interfaces are sharp; it grows as they mix and roll up."""
    edges = np.linspace(0.0, Ly, bins + 1)
    index = np.clip(np.digitize(np.mod(y, Ly), edges) - 1, 0, bins - 1)
    total = np.bincount(index, minlength=bins).astype(float)
    marked = np.bincount(index, weights=(np.asarray(types) == marker).astype(float), minlength=bins)
    c = np.divide(marked, total, out=np.zeros(bins), where=total > 0)
    return float(np.sum(4 * c * (1 - c)) * (Ly / bins) / 2)


def interface_height(types, x, y, Lx, Ly, columns=32, marker=2, lower=True):
    """The height of one marker interface (lower: near Ly/4, else near 3Ly/4) in each of
    `columns` vertical strips: walking from the middle of the box (inside the marked band)
    down (lower) or up (upper), the first slab where the marker fraction falls below 1/2.
    Its Fourier modes (numpy.fft.rfft of the heights) are the interface's waves."""
    types, x, y = np.asarray(types), np.mod(np.asarray(x, float), Lx), np.mod(np.asarray(y, float), Ly)
    heights = np.zeros(columns)
    rows = 4 * columns
    for k in range(columns):
        strip = (x >= k * Lx / columns) & (x < (k + 1) * Lx / columns)
        edges = np.linspace(0.0, Ly, rows + 1)
        index = np.clip(np.digitize(y[strip], edges) - 1, 0, rows - 1)
        total = np.bincount(index, minlength=rows).astype(float)
        marked = np.bincount(index, weights=(types[strip] == marker).astype(float), minlength=rows)
        c = np.divide(marked, total, out=np.full(rows, np.nan), where=total > 0)
        centres = 0.5 * (edges[1:] + edges[:-1])
        order = range(rows // 2, -1, -1) if lower else range(rows // 2, rows)
        heights[k] = next((centres[j] for j in order if not np.isnan(c[j]) and c[j] < 0.5),
                          centres[0] if lower else centres[-1])
    return heights


def maxwell_ks(vx, vy, mass=1.0):
    """How far a 2d gas is from equilibrium: the Kolmogorov-Smirnov statistic of its speeds
    (relative to the mean velocity) against the 2d Maxwell-Boltzmann distribution at the
    measured temperature, F(s) = 1 - exp(-m s^2 / (2 kT)) with kT = m <|v - <v>|^2> / 2.
    0 for a perfect match; a jet of one speed gives about 0.6.  Returns (ks, kT)."""
    vx, vy = np.asarray(vx, float), np.asarray(vy, float)
    ux, uy = vx - vx.mean(), vy - vy.mean()
    speeds = np.sort(np.sqrt(ux ** 2 + uy ** 2))
    kT = mass * np.mean(ux ** 2 + uy ** 2) / 2
    model = 1.0 - np.exp(-mass * speeds ** 2 / (2 * kT))
    n = len(speeds)
    empirical_hi = np.arange(1, n + 1) / n
    empirical_lo = np.arange(0, n) / n
    ks = float(max(np.max(empirical_hi - model), np.max(model - empirical_lo)))
    return ks, float(kT)


def shedding_spectrum(times, signal, after=0.0, segments=6):
    """The dominant frequency of a probe's signal (the transverse velocity behind an obstacle)
    and how clearly it stands out.  The mean-free signal after `after` is cut into `segments`
    half-overlapping pieces whose Hann-windowed periodograms are averaged (Welch's method).
    The prominence is the peak's power over the median power of the other frequencies within
    a factor of 3 of it (its own and the two neighbouring bins left out).  Compare it with the
    same probe without an obstacle: noise alone also has a largest bin.  Returns (frequency,
    prominence, frequencies, power)."""
    times, signal = np.asarray(times, float), np.asarray(signal, float)
    keep = times >= after
    t, s = times[keep], signal[keep] - signal[keep].mean()
    dt = float(np.median(np.diff(t)))
    length = max(8, 2 * len(s) // (segments + 1))
    starts = range(0, len(s) - length + 1, max(1, length // 2))
    window = np.hanning(length)
    power = np.mean([np.abs(np.fft.rfft(s[k:k + length] * window)) ** 2 for k in starts], axis=0)
    freqs = np.fft.rfftfreq(length, dt)
    power, freqs = power[1:], freqs[1:]
    peak = int(np.argmax(power))
    near = (freqs >= freqs[peak] / 3) & (freqs <= 3 * freqs[peak])
    near[max(0, peak - 1):peak + 2] = False
    baseline = np.median(power[near]) if near.any() else np.median(power)
    return float(freqs[peak]), float(power[peak] / baseline), freqs, power
