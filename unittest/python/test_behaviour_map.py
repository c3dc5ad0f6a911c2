# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The behaviour map (python/meso_luciani/studies/behaviour_map.py): the study runs in short mode
and classifies every cell; and six cells of the paper's plane at its medium viscosity (Z = 3,
K 30 to 30000, Rs 1 and 1.6) classified by what a poured pile does, as the material map does
(meso_luciani.studies.material_map: at rest or not, the yield tilt, the squeeze), two seeds a
cell.  The geometric zones of the map (aspect ratio, links per contact) were not a test: at
Rs = 1 the links equal the contacts by definition, so "no creamy cell at Rs 1" could not fail."""

import csv
import math
import os
import subprocess
import sys

import pytest

from conftest import debian_only, measurement, open_lammps
from meso_luciani import repose
from meso_luciani.granular import ZONES
from meso_luciani.studies import material_map

SEEDS = (4767, 5113)
Z = 3.0    # the paper's medium viscosity, as examples/behaviour-map holds it


@debian_only      # the map drives build/lmp-meso itself
def test_short_map_runs_and_classifies_every_cell(tmp_path):
    result = subprocess.run([sys.executable, "-m", "meso_luciani.studies", "behaviour-map",
                             "--short", "--out", str(tmp_path), "--gallery", ""],
                            capture_output=True, text=True, env=dict(os.environ), timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "6/6 rows done" in result.stdout
    rows = list(csv.DictReader(open(tmp_path / "behaviour-map.csv")))
    assert len(rows) == 36 and {r["zone"] for r in rows} <= set(ZONES)
    assert (tmp_path / "behaviour-map.png").read_bytes()[:4] == b"\x89PNG"


def pile(K, Rs, seed):
    """A poured pile of the material map's cell at (K, Rs) with Z = 3 (its damping ratio then
    falls from 0.39 at K 30 to 0.012 at K 30000), settled and tilted."""
    tilt = {}

    def probe(lmp, result):
        tilt["yield"] = repose.tilt_yield(lmp)

    zeta = Z / (2.0 * math.sqrt(K * 0.5))
    result = repose.run_pile(dict(material_map.CELL, K=K, Rs=Rs, seed=seed, zeta=zeta),
                             max_settle=material_map.MAX_SETTLE, probe=probe,
                             open_lammps=lambda args: open_lammps(args=args))
    row = {"at_rest": int(result["at_rest"]), "ke_per_grain": result["ke_per_grain"],
           "max_move": result["max_move"], "angle": result["angle"],
           "creep_rate": result["creep_rate"], "yield_tilt": tilt["yield"],
           "squeeze": material_map.squeeze(result["x"], result["radius"])}
    return dict(row, zone=material_map.classify(row))


@measurement
@pytest.mark.parametrize("seed", SEEDS)
def test_the_papers_plane_at_its_medium_viscosity_by_behaviour(seed):
    """Measured (2 seeds, 29Aug2024): the softest grains (K 30) are a soft pile at rest that
    holds a tilt (granular, squeeze 0.03: not the paper's compressible fluid); the stiffest
    dry grains (K 30000, damping ratio 0.012) are still bouncing after 150 time units, a
    granular gas (kinetic energy 0.2 - 0.3 m g d a grain); viscous links out to 1.6 (R_i + R_j)
    bring those to rest in a pile (14 degrees), and at K 1000 they raise the pile from flat
    (0.05 - 0.08 degrees) to 13 - 15.  Fails for a model with the damping ratio held fixed
    instead of Z (the stiff dry cell then comes to rest: the material map), for viscous links
    that did not act beyond contact (the Rs 1.6 cells would behave as Rs 1), or for K that did
    not set the grains' softness (the squeeze)."""
    soft, soft_linked = pile(30.0, 1.0, seed), pile(30.0, 1.6, seed)
    mid, mid_linked = pile(1000.0, 1.0, seed), pile(1000.0, 1.6, seed)
    stiff, stiff_linked = pile(30000.0, 1.0, seed), pile(30000.0, 1.6, seed)
    # the softest cells: piles at rest that hold a tilt, pressed into each other
    for cell in (soft, soft_linked):
        assert cell["zone"] == "A3" and cell["yield_tilt"] > 5.0, cell
    assert soft["squeeze"] > 10 * mid["squeeze"], (soft, mid)
    # the stiffest dry cell: a granular gas, not sand
    assert not stiff["at_rest"] and stiff["ke_per_grain"] > 0.05, stiff
    # viscous links beyond contact bring it to rest, standing
    assert stiff_linked["zone"] == "A3" and stiff_linked["angle"] > 8.0, stiff_linked
    # and raise the pile where the dry grains spread flat
    assert mid["at_rest"] and mid["angle"] < 2.0, mid
    assert mid_linked["at_rest"] and mid_linked["angle"] > mid["angle"] + 8.0, mid_linked
