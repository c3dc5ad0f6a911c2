# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/silo-3d in short mode (a bed of 10 lattice layers, about 2250 grains, through an
orifice of 8 mean grain diameters), in the four models of the silo study: the orifice holds
the grains until it opens, the flow through it is steady, no grain is lost, and the study's
two findings hold on fresh runs.  The rates over orifices and seeds, and Beverloo's
fit, are the study's (python/meso_luciani/studies/silo_3d.py, doc/gallery.md)."""


import re

import numpy as np
import pytest

from conftest import ROOT, run_lmp_meso, version_independent

from meso_luciani.studies import silo_3d as analyse

pytestmark = version_independent

SCENE = (ROOT / "examples" / "silo-3d" / "in.silo-3d").read_text()
SHORT = ["-var", "layers", "10", "-var", "settle", "6000",
         "-var", "orifice", str(8 * analyse.MEAN_DIAMETER)]


def silo(tmp_path, model, *extra):
    """One short run of a model of the study: (discharge curve, frames, log, grains)."""
    _, style, plate = analyse.MODELS[model]
    work = tmp_path / model
    result = run_lmp_meso(SCENE, work, args=["-var", "style", style, "-var", "plate_kind", plate,
                                             *SHORT, *extra])
    log = (work / "log.lammps").read_text()
    assert result.returncode == 0, log[-3000:]
    grains = int(analyse.SILO_LINE.search(log).group(1))
    return (np.loadtxt(work / f"discharge.{style}.txt"),
            analyse.read_dump(work / f"silo.{style}.dump"), log, grains)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("silo")
    return {model: silo(tmp, model) for model in analyse.MODELS}


@pytest.mark.parametrize("model", list(analyse.MODELS))
def test_the_silo_holds_then_drains_steadily(runs, model):
    curve, frames, log, grains = runs[model]
    first, last = (frames[k] for k in sorted(frames))
    count = lambda f: int(np.sum(f["type"] <= 2))
    assert count(first) == count(last) == grains, "grains were lost"
    assert curve[0, 1:3].sum() <= 1, "grains passed the closed orifice"
    assert curve[-1, 1:3].sum() >= 0.4 * grains, "the run stopped before 40% had drained"
    volume = curve[:, 1:3] @ analyse.GRAIN_VOLUME
    steady = curve[:, 1:3].sum(axis=1) >= analyse.START * grains
    fit = np.polyfit(curve[steady, 0], volume[steady], 1)
    residual = volume[steady] - np.polyval(fit, curve[steady, 0])
    r2 = 1 - residual.var() / volume[steady].var()
    assert fit[0] > 0 and r2 > 0.98, (fit, r2)
    assert "Lost atoms" not in log


def rates(runs):
    return {model: analyse.discharge_rate(curve, grains)
            for model, (curve, _, _, grains) in runs.items()}


def test_normal_only_gran_drains_like_meso_and_friction_slows_it(runs):
    """The study's finding on fresh runs: on the same plate of frozen grains, gran/hooke with
    no friction (the meso model's normal force alone) drains within 5% of the meso model's
    rate, and friction 0.5 (gran/hooke/history) drains at most 0.8 of it.  (The study, 3 seeds
    an orifice: 1.00 within 1% at every orifice; friction 0.60 - 0.67.)  Fails when the meso
    law adds to the normal force: its pair_coeff with Dv 1.3 De (viscous links beyond
    contact, a moist silo) drains at 0.17 of the rate (measured), while ten times its Z
    changes it by 5%."""
    rate = rates(runs)
    assert rate["gran_normal"] / rate["meso_grains"] == pytest.approx(1.0, abs=0.05), rate
    assert rate["gran"] / rate["meso_grains"] < 0.8, rate


def test_the_orifice_advice_names_each_floor(runs):
    """Two meso/ground floors in one scene: each advice line says which fix speaks."""
    log = runs["meso"][2]
    for floor in ("plate", "floor"):
        assert re.search(rf"fix meso/ground {floor}( \(step \d+\))?: critical velocity-Verlet",
                         log), floor


def test_beverloo_fit_recovers_the_law_it_is_given():
    """The analysis (no model run): rates made by Beverloo's law with C = 0.6, k = 1.4 and
    1% noise over three orifices and three seeds give C and k back within their intervals,
    and the intervals are narrow.  Fails when the fit's exponent or d is wrong."""
    rng = np.random.default_rng(3)
    rows = [{"model": "meso", "orifice": n, "phi": 0.6,
             "rate": float(analyse.beverloo(n * analyse.MEAN_DIAMETER, 0.6, 1.4, 0.6)
                           * (1 + 0.01 * rng.normal()))}
            for n in analyse.ORIFICES for _ in range(3)]
    C, C_half, k, k_half, phi = analyse.beverloo_fit(rows, "meso")
    assert abs(C - 0.6) <= C_half < 0.05 and abs(k - 1.4) <= k_half < 0.2, (C, C_half, k, k_half)
