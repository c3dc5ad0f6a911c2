# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/silo-3d in short mode (150 grains of each size), meso and gran/hooke/history:
the orifice made by a region holds the grains until it opens, the flow through it is steady
(the drained volume grows linearly), and no grain is lost.  The rates of the two models are
compared in the full scene, over seeds (python/meso_luciani/studies/silo_3d.py, doc/gallery.md): a bed
of 300 grains is too shallow for that comparison."""


import numpy as np
import pytest

from conftest import ROOT, run_lmp_meso, version_independent

from meso_luciani.studies import silo_3d as analyse

pytestmark = version_independent

SCENE = (ROOT / "examples" / "silo-3d" / "in.silo-3d").read_text()


def silo(tmp_path, style):
    work = tmp_path / style
    result = run_lmp_meso(SCENE, work, args=["-var", "style", style, *analyse.SHORT])
    log = (work / "log.lammps").read_text()
    assert result.returncode == 0, log[-3000:]
    return np.loadtxt(work / f"discharge.{style}.txt"), analyse.read_dump(work / f"silo.{style}.dump"), log


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("silo")
    return {style: silo(tmp, style) for style in ("meso", "gran")}


@pytest.mark.parametrize("style", ["meso", "gran"])
def test_the_silo_holds_then_drains_steadily(runs, style):
    curve, frames, log = runs[style]
    first, last = (frames[k] for k in sorted(frames))
    grains = lambda f: int(np.sum(f["type"] <= 2))
    assert grains(first) == grains(last) == 300, "grains were lost"
    volume = curve[:, 1:3] @ analyse.GRAIN_VOLUME
    assert volume[0] <= analyse.GRAIN_VOLUME[1] + 1e-12, "grains passed the closed orifice"
    steady = curve[:, 0] >= 0.25 * curve[-1, 0]
    fit = np.polyfit(curve[steady, 0], volume[steady], 1)
    residual = volume[steady] - np.polyval(fit, curve[steady, 0])
    r2 = 1 - residual.var() / volume[steady].var()
    assert fit[0] > 0 and r2 > 0.95, (fit, r2)
    assert "Lost atoms" not in log


def test_the_orifice_advice_names_each_floor(runs):
    """Two meso/ground floors in one scene: each advice line says which fix speaks."""
    log = runs["meso"][2]
    for floor in ("plate", "basin"):
        assert f"fix meso/ground {floor} (step 1): critical velocity-Verlet" in log, floor
