# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Pile and granular measures: surface slopes and the angle of repose, heap shape and the
lanes' observables, contact forces, a paste's folds and threads, compression and crystalline
order, avalanches, and the behaviour classification of examples/behaviour-map."""

import math

import numpy as np
from scipy import ndimage
from scipy import stats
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


def fold_turns(ids, x, amplitude=2.0):
    """The turning points of an extruded thread: the x of each reversal of its horizontal
    direction along the centreline, which is the particles in ID order (the order they left
    the nozzle).

    A reversal counts once the thread has come back by more than `amplitude` (distance units)
    from its last turning point, so the jitter of neighbouring particles does not count."""
    order = np.argsort(np.asarray(ids))
    x = np.asarray(x, float)[order]
    turns = []
    if len(x) == 0:
        return np.array(turns)
    direction, high, low, extreme = 0, x[0], x[0], x[0]
    for value in x[1:]:
        if direction == 0:             # until the thread first moves by `amplitude`
            high, low = max(high, value), min(low, value)
            if high - low > amplitude:
                direction, extreme = (1 if value == high else -1), value
        elif direction * (value - extreme) > 0:
            extreme = value
        elif direction * (extreme - value) > amplitude:
            turns.append(extreme)
            direction, extreme = -direction, value
    return np.array(turns)


def fold_count(ids, x, amplitude=2.0):
    """Folds of an extruded thread: its reversals (fold_turns)."""
    return len(fold_turns(ids, x, amplitude))


def fold_span(ids, x, amplitude=2.0):
    """The folds' horizontal size: the median distance between consecutive turning points of
    the thread (fold_turns); NaN with fewer than two."""
    turns = fold_turns(ids, x, amplitude)
    return float(np.median(np.abs(np.diff(turns)))) if len(turns) > 1 else float("nan")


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
