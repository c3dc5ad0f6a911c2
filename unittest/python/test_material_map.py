# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The behaviour map remeasured at a fixed damping ratio (examples/material-map, issue 17), on
cells of the map itself (K 30 and 1554; two of its seeds each, a few seconds a pile).  The study found granular cells
at Rs 1 for every K, creamy ones (creeping, holding a tilt) at high Rs and high K, and no fluid
cell down to K = 30: the paper's "fluid at low K" does not appear over the paper's K range at a
fixed damping ratio.  These assert the three facts."""

import pytest

from conftest import ROOT, measurement, open_lammps, run_lmp_meso, version_independent

pytestmark = version_independent

from meso_luciani.studies import material_map as study

SEEDS = study.SEEDS[:2]


def cell(K, Rs, seed):
    return study.one_cell((K, Rs, seed), open_lammps=lambda args: open_lammps(args=args))


@pytest.mark.parametrize("seed", SEEDS)
def test_a_stiff_dry_cell_is_granular(seed):
    row = cell(1554.0, 1.0, seed)
    assert row["at_rest"] and row["yield_tilt"] > study.THRESHOLDS["YIELD_MIN"]
    assert study.classify(row) == "A3"


@pytest.mark.parametrize("seed", SEEDS)
@measurement
def test_a_stiff_cell_with_long_viscous_links_creeps_and_holds_a_tilt(seed):
    row = cell(1554.0, 1.6, seed)
    assert not row["at_rest"]                     # still creeping after 150 time units ...
    assert abs(row["creep_rate"]) < study.THRESHOLDS["CREEP"]   # ... slowly
    assert row["yield_tilt"] > 5.0                # and it stands a tilt: a paste
    assert study.classify(row) == "B2"


@pytest.mark.parametrize("seed", SEEDS)
@measurement
def test_the_softest_cell_is_not_a_fluid(seed):
    """K = 30 (K d / m g = 30) at the same damping ratio comes to rest and holds a tilt."""
    row = cell(30.0, 1.0, seed)
    assert row["at_rest"] and row["yield_tilt"] > study.THRESHOLDS["YIELD_MIN"]
    assert row["squeeze"] > 10 * cell(1554.0, 1.0, seed)["squeeze"]   # but soft


def test_the_bulk_modulus_grows_as_K(tmp_path):
    """Linear contact springs: a hundredfold K makes a hundredfold bulk modulus (within the
    packing's scatter), which is why the soft cells are the squeezed ones."""
    moduli = []
    for K in (30, 3000):
        result = run_lmp_meso((ROOT / "examples" / "material-map" / "in.compression").read_text(),
                              tmp_path / str(K), args=["-var", "K", str(K)])
        assert result.returncode == 0, result.stdout[-2000:]
        moduli.append(study.parse_bulk_modulus(result.stdout))
    assert moduli[0] > 5.0
    assert 60.0 < moduli[1] / moduli[0] < 160.0
