# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The measurements (meso_luciani.readers, granular, flow, clusters, uncertainty, timestep and
fluid.effective_viscosity) on inputs whose answers are known in closed form."""

import numpy as np
import pytest

from meso_luciani.granular import contact_force_statistics, heap_shape, lane_of, pile_slope
from conftest import version_independent

pytestmark = version_independent


def triangle(height, half_width, spacing=0.25):
    """Grains filling a symmetric 2d triangle of the given height and base half-width."""
    xs, ys = [], []
    for x in np.arange(-half_width, half_width + 1e-9, spacing):
        top = height * (1 - abs(x) / half_width)
        for y in np.arange(0.0, top + 1e-9, spacing):
            xs.append(x)
            ys.append(y)
    return np.array(xs), np.array(ys)


def test_heap_shape_and_slope_of_a_triangle():
    x, y = triangle(height=6.0, half_width=12.0)
    shape = heap_shape(x, y, grain=0.25)
    assert shape["height"] == pytest.approx(6.0 + 0.125, abs=0.3)
    # the percentile cut trims a triangle's thin edges: a little narrower than its base
    assert 0.9 * 24.0 < shape["width"] < 24.0 + 0.25
    assert shape["aspect"] == pytest.approx(6.0 / 24.0, rel=0.12)
    assert shape["centre"] == pytest.approx(0.0, abs=0.2)
    slope, top, _ = pile_slope(x, y, bin_width=0.5)
    assert slope == pytest.approx(0.5, rel=0.05)


def test_heap_shape_ignores_a_few_thrown_grains():
    x, y = triangle(height=4.0, half_width=8.0)
    x_out, y_out = np.append(x, [60.0, -70.0]), np.append(y, [0.0, 0.0])
    assert heap_shape(x_out, y_out, grain=0.25)["width"] == pytest.approx(
        heap_shape(x, y, grain=0.25)["width"], rel=0.05)


def test_lanes_own_two_types_each():
    assert list(lane_of([1, 2, 3, 4, 7, 8])) == [1, 1, 2, 2, 4, 4]


def test_contact_force_statistics_tell_exponential_from_narrow():
    rng = np.random.default_rng(3)
    exponential = contact_force_statistics(rng.exponential(2.5, 20000))
    assert exponential["width"] == pytest.approx(1.0, abs=0.05)
    assert exponential["tail_decay"] == pytest.approx(1.0, abs=0.1)
    assert exponential["tail_r2"] > 0.99
    narrow = contact_force_statistics(np.abs(rng.normal(5.0, 1.0, 20000)))
    assert narrow["width"] == pytest.approx(0.2, abs=0.02)
    assert narrow["tail_decay"] > 4
    uniform = contact_force_statistics(np.full(100, 3.0))
    assert uniform["width"] == pytest.approx(0.0, abs=1e-12)
    # tensile (negative) and zero entries are not contacts
    mixed = contact_force_statistics(np.concatenate([np.full(50, 2.0), -np.ones(30), np.zeros(20)]))
    assert mixed["contacts"] == 50


def test_fold_count_counts_reversals_beyond_the_amplitude():
    from meso_luciani.granular import fold_count, thread_gaps
    t = np.linspace(0, 6 * np.pi, 600)
    assert fold_count(np.arange(600), 5 * np.sin(t)) == 6          # 3 periods: 6 turning points
    assert fold_count(np.arange(600)[::-1], 5 * np.sin(t)[::-1]) == 6   # ID order, not file order
    rng = np.random.default_rng(0)
    assert fold_count(np.arange(600), 0.2 * rng.normal(size=600)) == 0
    assert fold_count(np.arange(10), np.arange(10.0)) == 0
    gaps = thread_gaps([3, 1, 2], [2.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(gaps, [1.0, 1.0])


def test_fold_span_is_the_distance_between_turning_points():
    """A thread folded back and forth over 5 (a sine of amplitude 2.5, turning points at
    +-2.5) then over 3 has spans 5 and 3: their median, whatever the jitter below the
    amplitude."""
    from meso_luciani.granular import fold_span, fold_turns
    t = np.linspace(0, 6 * np.pi, 600)
    np.testing.assert_allclose(fold_span(np.arange(600), 2.5 * np.sin(t)), 5.0, atol=1e-3)
    wide_then_narrow = np.concatenate([5 * np.sin(t[:300]), 1.5 * np.sin(t[300:])])
    turns = fold_turns(np.arange(600), wide_then_narrow)
    assert np.abs(np.diff(turns)).min() == pytest.approx(3.0, abs=0.2)
    assert np.isnan(fold_span(np.arange(10), np.arange(10.0)))


def test_avalanches_finds_bursts_over_a_noisy_baseline():
    from meso_luciani.granular import avalanches
    rng = np.random.default_rng(5)
    t = np.arange(2000) * 0.5
    flux = 20 + 0.1 * t / 10 + rng.normal(0, 1.0, t.size)      # slow drift and noise
    bursts = [(300, 8, 30.0), (900, 5, 15.0), (1500, 12, 50.0)]  # start, length, height
    for start, length, height in bursts:
        flux[start:start + length] += height
    count, sizes, spans = avalanches(t, flux)
    assert count == 3
    for (start, length, height), size, (t0, t1) in zip(bursts, sizes, spans):
        assert t0 == pytest.approx(t[start]) and t1 == pytest.approx(t[start + length - 1])
        assert size == pytest.approx(height * length * 0.5, rel=0.1)
    assert avalanches(t, 20 + rng.normal(0, 1.0, t.size))[0] == 0      # noise alone: none


def test_spreading_rate_of_a_widening_layer():
    from meso_luciani.granular import spreading_rate
    frames = {}
    for t in (0.0, 1.0, 2.0, 3.0):
        half = 5.0 + 1.5 * t                       # half-width grows at 1.5 per unit time
        x = np.arange(-half, half + 1e-9, 0.25)
        frames[t] = {"type": np.ones(2 * len(x)), "x": np.concatenate([x, x]),
                     "y": np.concatenate([np.zeros_like(x), 0.25 * np.ones_like(x)])}
    rate, times, halves = spreading_rate(frames, grain=0.25)
    assert rate == pytest.approx(1.5, rel=0.05)
    assert list(times) == [0.0, 1.0, 2.0, 3.0]


def test_hexatic_order_of_a_triangular_and_a_random_packing():
    from meso_luciani.granular import hexatic_order
    rows = [(i + 0.5 * (j % 2), j * np.sqrt(3) / 2) for i in range(20) for j in range(20)]
    x, y = np.array(rows).T
    assert hexatic_order(x, y, 1.0) > 0.95
    rng = np.random.default_rng(2)
    gas = rng.uniform(0, 20, size=(400, 2))
    assert hexatic_order(gas[:, 0], gas[:, 1], 1.0) < 0.6
    square = np.array([(i, j) for i in range(20) for j in range(20)], float)
    assert hexatic_order(square[:, 0], square[:, 1], 1.0, reach=1.1) < 0.2   # 4-fold: cancels


def test_flow_fields_of_known_flows():
    from meso_luciani.flow import (count_eddies, exponential_growth_rate, interface_height,
                                   marker_mixing, mode_amplitude, velocity_field, vorticity)
    Lx, Ly = 40.0, 20.0
    gx, gy = np.meshgrid(np.arange(0, Lx, 0.25) + 0.125, np.arange(0, Ly, 0.25) + 0.125)
    x, y = gx.ravel(), gy.ravel()
    # a solid-body shear u = s y (periodic jump aside): vorticity -s inside
    u, v, counts = velocity_field(x, y, 0.3 * y, 0 * y, Lx, Ly, cell=2.0)
    assert counts.min() == 64
    omega = vorticity(u, v, Lx, Ly)
    np.testing.assert_allclose(omega[2:-2], -0.3, rtol=1e-9)
    band = ((y > Ly / 4) & (y < 3 * Ly / 4))
    # mode amplitude of v = 0.2 sin(2 pi 3 x / Lx)
    _, wave, _ = velocity_field(x, y, 0 * x, 0.2 * np.sin(2 * np.pi * 3 * x / Lx), Lx, Ly, cell=1.0)
    assert mode_amplitude(wave, 3) == pytest.approx(0.2, rel=0.02)
    assert mode_amplitude(wave, 2) < 0.01
    assert exponential_growth_rate([0, 1, 2, 3], 0.1 * np.exp(0.4 * np.arange(4))) == pytest.approx(0.4)
    # a marker band: no mixing while sharp; a wavy interface of amplitude 2 at mode 2
    types = np.where(band, 2, 1)
    assert marker_mixing(types, y, Ly) == pytest.approx(0.0, abs=1e-12)
    assert marker_mixing(np.where(np.random.default_rng(1).random(x.size) < 0.5, 2, 1), y, Ly) == \
        pytest.approx(Ly / 2, rel=0.05)            # fully mixed: 4 c (1 - c) = 1 everywhere
    wavy = np.where((y > Ly / 4 + 2 * np.sin(2 * np.pi * 2 * x / Lx)) & (y < 3 * Ly / 4), 2, 1)
    h = interface_height(wavy, x, y, Lx, Ly, columns=16)
    assert mode_amplitude(h, 2) == pytest.approx(2.0, rel=0.15)
    assert mode_amplitude(h + 7.0, 2) == pytest.approx(mode_amplitude(h, 2))   # mean-free
    # eddies: two separated vortices in a quiet field
    field = np.zeros((20, 40))
    field[5, 10], field[15, 30] = 1.0, -0.8
    assert count_eddies(field, 0.5, 3) == 2


def test_channel_measures_of_known_flows(tmp_path):
    from meso_luciani.flow import jet_front, rotational_area, shear_layer_fluctuation
    from meso_luciani.readers import read_chunk_profile
    # a jet whose centreline speed falls linearly from 3 at x = 0 to 0 at x = 60 (of 100):
    # it keeps a third of its speed up to x = 40, 30 beyond an inlet at 10
    x = (np.arange(25) + 0.5) * 4.0
    centreline = np.clip(3.0 * (1 - x / 60.0), 0, None)
    assert jet_front(centreline, 100.0, 10.0, 1.0) == pytest.approx(30.0, abs=4.0)
    assert jet_front(np.full(25, 3.0), 100.0, 10.0, 1.0) == pytest.approx(90.0)
    # rotational area: 3 cells of 16 beyond 3 x noise
    omega = np.zeros((10, 10))
    omega[2, 3], omega[5, 5], omega[7, 1] = 0.5, -0.4, 0.31
    omega[0, 0] = 0.29
    assert rotational_area(omega, 0.1, 16.0) == pytest.approx(48.0)
    # a shear layer at y = 20 whose particles wave with vy = 0.2 sin(kx) within 2 of it and
    # stand still elsewhere: the coarse rms there is 0.2/sqrt(2) diluted over the 8-wide band
    gx, gy = np.meshgrid(np.arange(0, 80, 0.25) + 0.125, np.arange(0, 40, 0.25) + 0.125)
    xs, ys = gx.ravel(), gy.ravel()
    vy = np.where(np.abs(ys - 20) < 2, 0.2 * np.sin(2 * np.pi * xs / 40), 0.0)
    frames = {s: {"x": xs, "y": ys - 0.5, "vx": 0 * xs, "vy": vy} for s in range(4)}
    layer, bulk = shear_layer_fluctuation(frames, 80.0, 40.0, 20.0)
    assert layer == pytest.approx(0.2 / np.sqrt(2) * np.sqrt(0.5), rel=0.05)
    assert bulk == pytest.approx(0.0, abs=1e-12)
    # a fix ave/chunk file with two blocks: the last one is read
    path = tmp_path / "profile"
    path.write_text("# Chunk-averaged data\n# Timestep Number-of-chunks Total-count\n"
                    "# Chunk Coord1 Ncount vx\n100 2 10\n1 0.5 5 9.0\n2 1.5 5 9.0\n"
                    "200 2 10\n1 0.5 4 -1.0\n2 1.5 6 1.0\n")
    y, count, vx = read_chunk_profile(path)
    np.testing.assert_allclose(y, [0.5, 1.5])
    np.testing.assert_allclose(count, [4, 6])
    np.testing.assert_allclose(vx, [-1.0, 1.0])


def test_size_law_tells_a_power_law_from_an_exponential():
    """Sizes drawn from a discrete power law (scipy.stats.zipf, alpha 2.5, kept from 2 up) and
    from a geometric law: the fit gives alpha back within 0.1, favours the power law for the
    first and the exponential for the second (p < 1e-3 both), and says how many decades each
    spans.  Fails if the zeta normalisation or the sign of the ratio is wrong."""
    from scipy import stats
    from meso_luciani.clusters import size_law
    drawn = stats.zipf.rvs(2.5, size=20000, random_state=1)
    power = size_law(drawn[drawn >= 2][:2000], smallest=2)
    assert power["alpha"] == pytest.approx(2.5, abs=0.1)
    assert power["ratio"] > 0 and power["p"] < 1e-3 and power["decades"] > 1.5
    rng = np.random.default_rng(1)
    geometric = size_law(1 + rng.geometric(0.4, size=2000), smallest=2)
    assert geometric["q"] == pytest.approx(0.6, abs=0.03)
    assert geometric["ratio"] < 0 and geometric["p"] < 1e-3
    assert np.isnan(size_law([2, 3, 2], smallest=2)["alpha"])     # too few to say


def test_rigid_clusters_find_a_sliding_block_among_scattered_grains():
    from meso_luciani.clusters import rigid_clusters
    block = [[i, 0.0] for i in range(10)] + [[i + 0.5, 0.87] for i in range(9)]
    scattered = [[20.0 + 1.0 * i, 0.0] for i in range(6)]
    before = np.array(block + scattered)
    after = before.copy()
    after[:19] += [0.3, -0.05]                              # the block slides as one
    after[19:, 1] += 0.1 * (1 + np.arange(6))               # its neighbours each differently
    sizes, moving = rigid_clusters(before, after, np.full(len(before), 0.5))
    assert moving == 25
    assert sizes[0] == 19 and set(sizes[1:]) == {1}
    still = rigid_clusters(before, before, np.full(len(before), 0.5))
    assert still[1] == 0 and len(still[0]) == 0


def test_confidence_interval_is_students_t():
    from meso_luciani.uncertainty import confidence_interval
    mean, half = confidence_interval([1.0, 2.0, 3.0, float("nan")])
    assert mean == pytest.approx(2.0)
    assert half == pytest.approx(4.302653 / np.sqrt(3.0), rel=1e-6)   # t(0.975, 2) sem
