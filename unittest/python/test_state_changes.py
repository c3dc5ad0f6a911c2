# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The state-change scenes with bonds (issue 9), in short mode: a solid bounces or breaks,
a solid melts through heap and puddle into paste, a heated puddle evaporates.  Every
observable comes from meso_luciani.granular and clusters on the scene's own output files."""

import numpy as np

from meso_luciani.clusters import fragments
from meso_luciani.granular import heap_shape
from meso_luciani.readers import read_dump, read_local_frames
from test_scene_trends import run_example
from conftest import version_independent

pytestmark = version_independent


def test_solid_impact_elastic_block_bounces_whole_brittle_block_fractures(tmp_path):
    log = run_example("solid-impact", tmp_path)
    frames = read_dump(tmp_path / "solid-impact.dump")
    bonds = read_local_frames(tmp_path / "solid-impact.bonds")
    assert sorted(frames) == sorted(bonds)
    last_step = max(frames)
    last, links = frames[last_step], bonds[last_step]
    pieces = {}
    for kind in (1, 2):
        ids = last["id"][last["type"] == kind]
        _, sizes = fragments(ids, links[np.isin(links[:, 0], ids)])
        assert sizes.sum() == len(ids)
        pieces[kind] = sizes
    assert len(pieces[1]) == 1                     # the elastic block holds together
    assert len(pieces[2]) >= 3                     # the brittle one breaks into pieces
    assert pieces[2][0] < 0.8 * pieces[1][0]
    series = np.loadtxt(tmp_path / "solid-impact.thermo")
    _, time, left, broken, elastic_y, brittle_y = series.T
    # the bonds left plus the bonds broken are the bonds made, and the broken ones are the
    # brittle block's: every bond of the elastic block is still in the last frame
    assert np.all(left + broken == left[0] + broken[0]) and broken[-1] > 0
    assert left[-1] == len(links)
    # it bounces: after the impact its centre of mass rises well above its lowest point
    lowest = int(np.argmin(elastic_y))
    assert elastic_y[lowest:].max() > elastic_y[lowest] + 2.0
    assert "ERROR" not in log


def test_melting_goes_from_solid_through_heap_and_puddle_to_paste(tmp_path):
    log = run_example("melting", tmp_path)
    order = np.loadtxt(tmp_path / "melting.order")
    time, bonded, contacts, links = order[:, 1], order[:, 2], order[:, 3], order[:, 4]
    phase = 8.0                                   # short mode: 8 time units per phase
    frames = read_dump(tmp_path / "melting.dump")
    dt = 0.002
    shape = {round(step * dt, 3): heap_shape(f["x"], f["y"]) for step, f in frames.items()}
    times = np.array(sorted(shape))
    aspect = np.array([shape[t]["aspect"] for t in times])
    width = np.array([shape[t]["width"] for t in times])

    def at(t):
        return aspect[np.argmin(np.abs(times - t))]

    def during(values, t0, t1, source=time):
        return values[(source > t0 + 1e-9) & (source <= t1 + 1e-9)]

    # solid: every link holds and the block keeps its shape
    assert np.all(during(bonded, 0, phase) == 1.0)
    assert abs(at(phase) - at(0)) < 0.05 * at(0)
    # melt: the links go, the block slumps into a heap
    assert during(bonded, phase, 2 * phase)[-1] < 0.6
    assert at(2 * phase) < 0.5 * at(phase)
    # fluid: the heap spreads into a puddle
    assert at(3 * phase) < 0.6 * at(2 * phase)
    # paste: the viscous links multiply and the spreading slows down
    assert during(links, 3 * phase, 4 * phase)[-1] > 2 * during(links, 2 * phase, 3 * phase)[-1]
    fluid_rate = np.polyfit(during(times, 2 * phase, 3 * phase, times),
                            during(width, 2 * phase, 3 * phase, times), 1)[0]
    paste_rate = np.polyfit(during(times, 3 * phase, 4 * phase, times),
                            during(width, 3 * phase, 4 * phase, times), 1)[0]
    assert paste_rate < 0.5 * fluid_rate, (paste_rate, fluid_rate)
    assert "phase paste" in log


def test_heated_puddle_evaporates_and_the_unheated_one_does_not(tmp_path):
    results = {}
    for key, variables in (("heated", {}), ("control", {"T_hot": 0.01})):
        run_example("evaporation", tmp_path / key, **variables)
        order = np.loadtxt(tmp_path / key / "evaporation.order")
        late = order[order[:, 1] > 0.75 * order[-1, 1]]
        results[key] = late[:, 2].mean(), late[:, 4].mean(), late[:, 5].mean()
    gas, links, temperature = results["heated"]
    control_gas, control_links, control_temperature = results["control"]
    assert gas > 0.1 and gas > 5 * max(control_gas, 0.01), results
    assert links < 0.7 * control_links, results
    assert temperature > 10 * control_temperature, results
