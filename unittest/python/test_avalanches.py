# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Avalanches on a slowly fed heap (examples/avalanches, issue 17), on short seeded runs: 150
grains, 30 fed.  The study (python/meso_luciani/studies/avalanches.py, doc/gallery.md) measured where the
surface flows in bursts and where it flows most of the time; these assert both facts."""

import numpy as np
import pytest

from conftest import ROOT, measurement, run_lmp_meso

from meso_luciani.studies import avalanches as study

SEEDS = (4767, 5113)


def fed_heap(tmp_path, seed, **change):
    params = dict(study.BASE, feed_time=300, seed=seed, **change)
    args = ["-var", "scenes", str(ROOT / "examples"), "-var", "out", "."]
    for name, value in params.items():
        args += ["-var", name, str(value)]
    work = tmp_path / f"{seed}-{'-'.join(f'{k}{v}' for k, v in change.items())}"
    result = run_lmp_meso(f"include {ROOT / 'examples' / 'avalanches' / 'in.avalanches'}\n",
                          work, args=args)
    assert result.returncode == 0, result.stdout[-2000:]
    series = np.loadtxt(work / "avalanches.flux")
    assert series[0, 1] >= study.feed_start(params) - 1.0   # the series covers the feed only
    return study.events(series, study.feed_start(params))


@pytest.mark.parametrize("seed", SEEDS)
@measurement
def test_viscous_links_make_the_surface_flow_in_bursts(tmp_path, seed):
    quiet, sizes, _ = fed_heap(tmp_path, seed, Rs=1.2)
    assert quiet > 0.9          # quiet almost all the time ...
    assert len(sizes) >= 5      # ... between avalanches


@pytest.mark.parametrize("seed", SEEDS)
@measurement
def test_a_monodisperse_heap_in_a_viscous_medium_flows_most_of_the_time(tmp_path, seed):
    quiet, sizes, _ = fed_heap(tmp_path, seed, dispersity=0.0, ambient=2.0)
    assert quiet < 0.6
    assert len(sizes) >= 1
