# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Measurements on scenes: what the tests assert and the docs tabulate."""

import math

import numpy as np
from scipy import ndimage, sparse, stats
from scipy.sparse import csgraph
from scipy.spatial import cKDTree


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


def flank_fits(centres, heights, split, lower=0.2, upper=0.8):
    """Straight lines fitted to the flanks of a surface profile: each side of `split` (None: one
    flank, all of it), over the part between `lower` and `upper` of the highest point.  Returns
    [(|slope|, its standard error, points used)] per flank; NaNs where fewer than 3 points."""
    top = heights.max() if len(heights) else 0.0
    sides = [np.ones(len(centres), bool)] if split is None else [centres < split, centres > split]
    fits = []
    for side in sides:
        band = side & (heights >= lower * top) & (heights <= upper * top)
        if band.sum() < 3:
            fits.append((math.nan, math.nan, int(band.sum())))
            continue
        fit = stats.linregress(centres[band], heights[band])
        fits.append((abs(fit.slope), fit.stderr, int(band.sum())))
    return fits


def pile_slope(x, y, floor=0.0, bin_width=1.0, lower=0.2, upper=0.8):
    """Mean slope (rise over run, both flanks) of a 2d heap.

    The surface is the highest grain per bin; on each side of the summit a straight line is
    fitted to the part of the surface between `lower` and `upper` of the heap's height.
    Returns (slope, height, base half-width)."""
    centres, heights = surface_profile(x, y, bin_width)
    heights = heights - floor
    summit = centres[np.argmax(heights)]
    slopes = [f[0] for f in flank_fits(centres, heights, summit, lower, upper)
              if math.isfinite(f[0])]
    slope = float(np.mean(slopes)) if slopes else 0.0
    return slope, float(heights.max()), float(0.5 * (x.max() - x.min()))


def repose_angle(x, radius, dim, axis=(0.0, 0.0), floor=0.0, bin_width=1.0, lower=0.2, upper=0.8):
    """The angle (degrees) of a heap poured about `axis`, from its free surface: the top of the
    highest grain (centre plus radius) per column one bin wide (2d, the two flanks apart either
    side of the axis) or per ring about the axis (3d, all azimuths in one radial profile), fitted
    by flank_fits.  Returns {"angle", "slopes", "stderr", "points", "apex"}."""
    x = np.asarray(x, float).reshape(-1, 3)
    if len(x) == 0:   # every grain lost (fallen through a soft ground, or off its edge)
        return {"angle": math.nan, "slopes": [math.nan], "stderr": [math.nan], "points": [0],
                "apex": 0.0}
    top = x[:, 1 if dim == 2 else 2] + np.asarray(radius, float) - floor
    if dim == 2:
        across, split = x[:, 0] - axis[0], 0.0
    else:
        across, split = np.hypot(x[:, 0] - axis[0], x[:, 1] - axis[1]), None
    centres, heights = surface_profile(across, top, bin_width)
    fits = flank_fits(centres, heights, split, lower, upper)
    slopes = [f[0] for f in fits]
    slope = float(np.mean(slopes))
    return {"angle": math.degrees(math.atan(slope)) if math.isfinite(slope) else math.nan,
            "slopes": slopes, "stderr": [f[1] for f in fits], "points": [f[2] for f in fits],
            "apex": float(heights.max()) if len(heights) else 0.0}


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


def critical_timestep(K, Z, mu):
    """The velocity-Verlet stability limit of a two-body damped contact, written from its closed
    form (derived in src/MESO-LUCIANI/meso_law.h and doc/accuracy.md), independently of the C++
    that prints it: dt_c = (2/omega)(sqrt(1 + zeta^2) - zeta), and 2 mu / Z when K = 0."""
    if K == 0:
        return 2 * mu / Z
    omega, zeta = np.sqrt(K / mu), Z / (2 * np.sqrt(K * mu))
    return 2 / omega * (np.sqrt(1 + zeta ** 2) - zeta)


# ---------------------------------------------------------------------------
# Scenes in lanes (examples/lanes/in.lanes): lane i owns atom types 2i-1 and 2i.

def read_dump(path):
    """{timestep: {column: numpy array}} from a LAMMPS 'dump custom' text file, rows sorted by
    atom ID when there is an id column."""
    frames, lines = {}, open(path).read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            columns = lines[k + 8].split()[2:]
            rows = np.array([[float(w) for w in line.split()] for line in lines[k + 9:k + 9 + n]])
            rows = rows.reshape(n, len(columns))
            if "id" in columns:
                rows = rows[np.argsort(rows[:, columns.index("id")])]
            frames[step] = {name: rows[:, c] for c, name in enumerate(columns)}
            k += 9 + n
        else:
            k += 1
    return frames


def lane_of(types):
    """The lane of each atom, from its type (lane i owns types 2i-1 and 2i)."""
    return (np.asarray(types, int) + 1) // 2


def heap_shape(x, y, floor=0.0, grain=1.0):
    """Height, base width, aspect ratio H/W and centre of a 2d heap of grains of size `grain`.

    W spans the grains between the 0.5 and 99.5 percentiles of x, so that a few grains that
    were thrown far do not count as the heap; H is the top of the highest grain above the
    floor in a bin (one grain wide) that holds at least two grains, plus a grain radius."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    lo, hi = np.percentile(x, [0.5, 99.5])
    width = hi - lo + grain
    index = np.floor((x - lo) / grain).astype(int)
    index -= index.min()
    counts = np.bincount(index)
    top = np.full(len(counts), -np.inf)
    np.maximum.at(top, index, y)
    held = counts >= 2
    height = max(0.0, float(top[held].max() + 0.5 * grain - floor)) if held.any() else 0.0
    return {"height": height, "width": width, "aspect": height / width,
            "centre": 0.5 * (lo + hi)}


def lane_observables(frame, initial_half_width=None, floor=0.0, grain=1.0):
    """Per lane (1, 2, ...): heap height, width, aspect ratio, run-out, slope and the mean
    elastic-contact and viscous-link counts, from one frame of a lanes dump (columns id type
    x y ... and optionally c_contacts[1] c_contacts[2]).

    run-out = half the base width minus `initial_half_width` (the column's), when given;
    slope = pile_slope() of the surface (rise over run of both flanks)."""
    lanes = lane_of(frame["type"])
    out = {}
    for lane in np.unique(lanes):
        members = lanes == lane
        x, y = frame["x"][members], frame["y"][members]
        shape = heap_shape(x, y, floor, grain)
        slope, _, _ = pile_slope(x, y, floor=floor, bin_width=2 * grain)
        row = dict(shape, slope=slope, grains=int(members.sum()))
        if initial_half_width is not None:
            row["runout"] = 0.5 * shape["width"] - initial_half_width
        for column, name in (("c_contacts[1]", "elastic_contacts"),
                             ("c_contacts[2]", "viscous_links")):
            if column in frame:
                row[name] = float(frame[column][members].mean())
        out[int(lane)] = row
    return out


def read_local_frames(path):
    """Every frame of a 'dump local' text file: {timestep: 2d array, one row per entry}."""
    lines, frames, k = open(path).read().splitlines(), {}, 0
    step = None
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            k += 2
        elif lines[k].startswith("ITEM: NUMBER OF ENTRIES"):
            n = int(lines[k + 1])
            start = k + 2
            while not lines[start].startswith("ITEM: ENTRIES"):
                start += 1
            rows = [[float(w) for w in line.split()] for line in lines[start + 1:start + 1 + n]]
            frames[step] = np.array(rows).reshape(n, -1) if n else np.zeros((0, 0))
            k = start + 1 + n
        else:
            k += 1
    return frames


def read_local_dump(path):
    """The last frame of a 'dump local' text file, as a 2d array (one row per entry)."""
    frames = read_local_frames(path)
    return frames[max(frames)] if frames else None


def contact_force_statistics(force, tail_from=1.0, tail_to=3.0):
    """How heterogeneous the inner constraints are, from the contact forces of a packing.

    Only repulsive contacts count (force > 0: pair/local's sign).  With f the force over its
    mean: width = std(f) (0 for a uniform load; about 1 for an exponential distribution);
    tail_decay = minus the slope of ln P(f > x) against x over [tail_from, tail_to], which is 1
    for an exponential tail P(f > x) = exp(-x), the signature of granular force chains, and
    grows quickly with x for a Gaussian; tail_r2 = how straight that log-survival line is."""
    force = np.asarray(force, float)
    force = force[force > 1e-12 * max(1.0, np.abs(force).max())]
    f = force / force.mean()
    x = np.sort(f)
    survival = 1.0 - np.arange(len(x)) / len(x)
    band = (x >= tail_from) & (x <= tail_to)
    out = {"contacts": int(len(f)), "width": float(f.std()), "tail_decay": float("nan"),
           "tail_r2": float("nan")}
    if len(np.unique(x[band])) >= 5:
        slope, intercept = np.polyfit(x[band], np.log(survival[band]), 1)
        fit = slope * x[band] + intercept
        residual = np.log(survival[band]) - fit
        total = np.log(survival[band]) - np.log(survival[band]).mean()
        out["tail_decay"] = float(-slope)
        out["tail_r2"] = float(1.0 - (residual ** 2).sum() / (total ** 2).sum())
    return out


def fold_count(ids, x, amplitude=2.0):
    """Folds of an extruded thread: the reversals of its horizontal direction along the
    centreline, which is the particles in ID order (the order they left the nozzle).

    A reversal counts once the thread has come back by more than `amplitude` (distance units)
    from its last turning point, so the jitter of neighbouring particles does not count."""
    order = np.argsort(np.asarray(ids))
    x = np.asarray(x, float)[order]
    if len(x) == 0:
        return 0
    folds, direction, high, low, extreme = 0, 0, x[0], x[0], x[0]
    for value in x[1:]:
        if direction == 0:             # until the thread first moves by `amplitude`
            high, low = max(high, value), min(low, value)
            if high - low > amplitude:
                direction, extreme = (1 if value == high else -1), value
        elif direction > 0:
            if value > extreme:
                extreme = value
            elif value < extreme - amplitude:
                folds, direction, extreme = folds + 1, -1, value
        else:
            if value < extreme:
                extreme = value
            elif value > extreme + amplitude:
                folds, direction, extreme = folds + 1, 1, value
    return folds


def thread_gaps(ids, x, y):
    """Distances between consecutive particles of an extruded thread (ID order): about one
    particle size all along for a coherent paste thread, large where it broke apart.  Fold
    counts mean something only for a coherent thread."""
    order = np.argsort(np.asarray(ids))
    points = np.column_stack([np.asarray(x, float)[order], np.asarray(y, float)[order]])
    return np.linalg.norm(np.diff(points, axis=0), axis=1)


def compression(x, y, De):
    """How much a packing is squeezed: 1 - (median nearest-neighbour distance) / De.  About 0
    for grains that just touch, larger the more the soft grains overlap (a compressible
    material under its own weight)."""
    points = np.column_stack([np.asarray(x, float), np.asarray(y, float)])
    if len(points) < 2:
        return 0.0
    nearest, _ = cKDTree(points).query(points, k=2)
    return float(1.0 - np.median(nearest[:, 1]) / De)


# The behaviour map's classification (examples/behaviour-map), in one place.  From the
# observables of one collapsed column (lane_observables plus compression):
#   creamy (B)   the viscous links bind each grain to many more neighbours than it touches
#                (links >= CREAMY_LINKS_PER_CONTACT x contacts) and the lump keeps its shape
#                (aspect >= CREAMY_ASPECT): no granular slip;
#   granular (A3) otherwise, if the heap keeps a slope (slope >= GRANULAR_SLOPE), is made of
#                crystalline sub-piles between straight shear lines (hexatic_order >=
#                GRANULAR_ORDER) and its grains are barely squeezed (compression < COMPRESSIBLE);
#   fluid (A)    otherwise: it spreads into a thin layer;
# and fluids and creams are compressible (A1, B1: foams) when compression >= COMPRESSIBLE,
# incompressible (A2, B2: doughs) below.  The model has no tangential friction, so "granular"
# here means a standing slope of incompressible grains, not Coulomb friction.
THRESHOLDS = {"CREAMY_LINKS_PER_CONTACT": 2.0, "CREAMY_ASPECT": 0.15, "GRANULAR_SLOPE": 0.12,
              "GRANULAR_ORDER": 0.7, "COMPRESSIBLE": 0.03}
ZONES = ("A1", "A2", "A3", "B1", "B2")
# What each zone is, in the words of the criteria above (the explorer's map legend).
ZONE_MEANINGS = {
    "A1": "compressible fluid: spreads into a thin layer, its grains squeezed together",
    "A2": "incompressible fluid: spreads into a thin layer",
    "A3": "granular: keeps a slope of crystalline sub-piles, grains barely squeezed",
    "B1": "compressible cream (foam): viscous links hold its shape",
    "B2": "incompressible cream (dough): viscous links hold its shape",
}


def classify(aspect, slope, contacts, links, squeeze, order, thresholds=THRESHOLDS):
    """The zone of Luciani 2000's Figure 13 (A1, A2, A3, B1 or B2) for one run's observables
    (order: hexatic_order of the 2d heap)."""
    t = thresholds
    compressible = squeeze >= t["COMPRESSIBLE"]
    if links >= t["CREAMY_LINKS_PER_CONTACT"] * max(contacts, 1e-9) and aspect >= t["CREAMY_ASPECT"]:
        return "B1" if compressible else "B2"
    if slope >= t["GRANULAR_SLOPE"] and order >= t["GRANULAR_ORDER"] and not compressible:
        return "A3"
    return "A1" if compressible else "A2"


def avalanches(time, flux, window=41, threshold=4.0):
    """Avalanche events in a surface-flux time series (the `.flux` file of a lanes scene).

    The baseline is a running median of `window` samples; an event is a run of consecutive
    samples whose flux exceeds the baseline by more than `threshold` times the series' robust
    spread (1.4826 x the median absolute deviation from the baseline).  Its size is the
    excess flux integrated over the event (grain-time units).  Returns (count, sizes,
    [(start time, end time), ...])."""
    time, flux = np.asarray(time, float), np.asarray(flux, float)
    baseline = ndimage.median_filter(flux, size=window, mode="nearest")
    excess = flux - baseline
    spread = 1.4826 * np.median(np.abs(excess))
    events, count = ndimage.label(excess > threshold * max(spread, 1e-12))
    dt = np.gradient(time) if len(time) > 1 else np.ones_like(time)
    sizes, spans = [], []
    for where in ndimage.find_objects(events):
        sizes.append(float(np.sum(excess[where] * dt[where])))
        spans.append((float(time[where][0]), float(time[where][-1])))
    return count, sizes, spans


def spreading_rate(frames, lane=1, grain=1.0, after=0.0):
    """How fast a lane's heap spreads: the slope of its half-width (heap_shape) against time,
    fitted over the frames {time: frame} with time >= `after`.  Returns (rate, times,
    half-widths).  With a lanes dump written every dump_every steps, time = step * dt."""
    times, half = [], []
    for time in sorted(frames):
        if time < after:
            continue
        frame = frames[time]
        members = lane_of(frame["type"]) == lane
        if members.sum() < 2:
            continue
        times.append(time)
        half.append(0.5 * heap_shape(frame["x"][members], frame["y"][members], grain=grain)["width"])
    rate = float(np.polyfit(times, half, 1)[0]) if len(times) >= 2 else float("nan")
    return rate, np.array(times), np.array(half)


def hexatic_order(x, y, De, reach=1.2):
    """Crystalline order of a 2d packing: the mean over grains of |psi6|, psi6 = the average of
    exp(6 i theta) over the neighbours within reach x De (theta: the bond angle).  1 for a
    perfect triangular packing, about 0.2 to 0.4 for a disordered one; grains with fewer than
    two neighbours are left out.  Crystalline sub-piles separated by straight shear lines, the
    look of an ordered granular heap, give a high value; fluids and creams a low one."""
    points = np.column_stack([np.asarray(x, float), np.asarray(y, float)])
    pairs = cKDTree(points).query_pairs(reach * De, output_type="ndarray")
    pairs = pairs[np.linalg.norm(points[pairs[:, 0]] - points[pairs[:, 1]], axis=1) > 0]
    d = points[pairs[:, 1]] - points[pairs[:, 0]]
    bond = np.exp(6j * np.arctan2(d[:, 1], d[:, 0]))   # the same from either end (6 theta)
    psi = np.zeros(len(points), complex)
    np.add.at(psi, pairs[:, 0], bond)
    np.add.at(psi, pairs[:, 1], bond)
    counts = np.bincount(pairs.ravel(), minlength=len(points))
    keep = counts >= 2
    return float(np.mean(np.abs(psi[keep] / counts[keep]))) if keep.any() else 0.0


# ---------------------------------------------------------------------------
# Flows in a periodic 2d box (examples/kelvin-helmholtz).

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


def growth_rate(times, amplitudes):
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


def blocks(path, header_words):
    """[(timestep, rows)] of every block of a LAMMPS output of blocks: fix ave/chunk (a header
    line of 3 words: timestep, chunks, count), fix ave/time in vector mode or fix ave/correlate
    (2: timestep, rows), each header followed by its rows, which have more words."""
    lines = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    starts = [k for k, words in enumerate(lines) if len(words) == header_words]
    return [(int(lines[k][0]), np.array([[float(w) for w in words]
                                         for words in lines[k + 1:end]]))
            for k, end in zip(starts, starts[1:] + [len(lines)])]


def last_block(path, header_words):
    """The rows of the last block of a LAMMPS output of blocks (see `blocks`)."""
    return blocks(path, header_words)[-1][1]


def read_chunk_profile(path):
    """The last block of a `fix ave/chunk` file of 1d bins with one value: (coordinate, count,
    value) arrays, one entry per bin."""
    rows = last_block(path, 3)
    return rows[:, 1], rows[:, 2], rows[:, 3]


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


def rigid_clusters(before, after, radius, moving=0.05, together=0.02, reach=1.05):
    """Sub-piles: groups of grains that move as one block between two frames.

    `before` and `after` are positions of the same grains (rows alike), `radius` their radii.
    A grain moves if it goes further than `moving`; two moving grains within reach x (R_i + R_j)
    of each other move together if their separation vector changes by less than `together`
    (both in grain diameters).  The blocks are the connected components of that graph
    (scipy.sparse.csgraph).  Returns the block sizes, largest first, and the moving count."""
    before, after = np.asarray(before, float), np.asarray(after, float)
    radius = np.asarray(radius, float)
    move = np.linalg.norm(after - before, axis=1) > moving
    index = np.flatnonzero(move)
    if len(index) == 0:
        return np.zeros(0, int), 0
    tree = cKDTree(before[index])
    pairs = tree.query_pairs(2.0 * reach * radius.max(), output_type="ndarray")
    a, b = index[pairs[:, 0]], index[pairs[:, 1]]
    near = np.linalg.norm(before[a] - before[b], axis=1) < reach * (radius[a] + radius[b])
    rigid = np.linalg.norm((after[a] - after[b]) - (before[a] - before[b]), axis=1) < together
    keep = near & rigid
    graph = sparse.coo_matrix((np.ones(keep.sum()), (pairs[keep, 0], pairs[keep, 1])),
                              shape=(len(index), len(index)))
    _, labels = csgraph.connected_components(graph, directed=False)
    return np.sort(np.bincount(labels))[::-1], int(len(index))


def fragments(ids, bonds):
    """The pieces a bonded solid is in: the connected components of the graph whose nodes are
    the atom IDs `ids` and whose edges are the ID pairs `bonds` (read_local_dump of a
    batom1 batom2 dump).  Returns {atom ID: fragment label} and the fragment sizes, largest
    first."""
    ids = np.asarray(ids, dtype=int)
    index = {int(i): k for k, i in enumerate(ids)}
    edges = np.array([(index[a], index[b]) for a, b in np.asarray(bonds, dtype=int).reshape(-1, 2)],
                     dtype=int).reshape(-1, 2)
    graph = sparse.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])),
                              shape=(len(ids), len(ids)))
    _, labels = csgraph.connected_components(graph, directed=False)
    _, sizes = np.unique(labels, return_counts=True)
    return {int(i): int(l) for i, l in zip(ids, labels)}, np.sort(sizes)[::-1]
